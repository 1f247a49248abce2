// The pressure-correction solve on the riser grid, piece by piece: a band factorisation,
// one solve with the factor, and a whole PressureCorrection::solve with the operator
// changing a little every step as it does under moving particles.
#include <benchmark/benchmark.h>

#include <cmath>

#include "engine/banded_spd_solver.hpp"
#include "engine/pressure_correction.hpp"
#include "engine/split_band_solver.hpp"
#include "engine/worker_pool.hpp"

namespace {

constexpr int kNx = 16, kNy = 400;

// A five-point operator like the riser's: faces dt eps_f / h^2 and a small diagonal shift
// eps c / dt; `phase` moves the void fraction.
void fill_stencil(riser::PressureCorrection& pc, double phase) {
  const double a = 1e-4 / (0.005 * 0.005);
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i) {
      const int r = j * kNx + i;
      const double eps = 1.0 - 0.01 * (1.0 + std::sin(0.3 * i + 0.05 * j + phase));
      pc.west()[r] = i > 0 ? a * eps : 0.0;
      pc.south()[r] = j > 0 ? a * eps : 0.0;
      pc.diag()[r] = 1.4e-5 * eps / 1e-4 + a * eps * ((i > 0) + (i < kNx - 1) + (j > 0) + (j < kNy - 1) + 2 * (j == kNy - 1));
    }
}

// The riser grid's five-point operator, added entry by entry into a band solver or a split one.
template <class Solver>
Solver riser_operator(Solver solver) {
  const double a = 4.0;
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i) {
      const int r = j * kNx + i;
      solver.add_lower(r, r, 4.0 * a + 0.1);
      if (i > 0) solver.add_lower(r, r - 1, -a);
      if (j > 0) solver.add_lower(r, r - kNx, -a);
    }
  return solver;
}

riser::BandedSpdSolver riser_band() { return riser_operator(riser::BandedSpdSolver(kNx * kNy, kNx)); }

void BM_BandFactorise(benchmark::State& state) {
  riser::BandedSpdSolver band = riser_band();
  for (auto _ : state) benchmark::DoNotOptimize(band.factorize());
}
BENCHMARK(BM_BandFactorise)->Unit(benchmark::kMicrosecond);

void BM_BandSolve(benchmark::State& state) {
  riser::BandedSpdSolver band = riser_band();
  band.factorize();
  std::vector<double> x(kNx * kNy);
  for (auto _ : state) {
    std::fill(x.begin(), x.end(), 1.0);
    band.solve_in_place(x);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_BandSolve)->Unit(benchmark::kMicrosecond);

// The same operator split by its middle row (engine/split_band_solver.hpp), its halves on
// Arg threads; wall time, since the second thread's work is the point.
riser::SplitBandSolver riser_split() { return riser_operator(riser::SplitBandSolver(kNx, kNy)); }

void BM_SplitBandFactorise(benchmark::State& state) {
  riser::WorkerPool pool(static_cast<int>(state.range(0)));
  riser::SplitBandSolver split = riser_split();
  for (auto _ : state) benchmark::DoNotOptimize(split.factorize(&pool));
}
BENCHMARK(BM_SplitBandFactorise)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_SplitBandSolve(benchmark::State& state) {
  riser::WorkerPool pool(static_cast<int>(state.range(0)));
  riser::SplitBandSolver split = riser_split();
  split.factorize(&pool);
  std::vector<double> x(kNx * kNy);
  for (auto _ : state) {
    std::fill(x.begin(), x.end(), 1.0);
    split.solve_in_place(x, &pool);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_SplitBandSolve)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

// Arg: the change of the void-fraction phase per step (0: a fixed operator).
void BM_PressureCorrectionSolve(benchmark::State& state) {
  riser::PressureCorrection pc(kNx, kNy, false, false);
  const double dphase = static_cast<double>(state.range(0)) * 1e-3;
  Eigen::VectorXd b = Eigen::VectorXd::Ones(kNx * kNy), x;
  double phase = 0.0;
  for (auto _ : state) {
    fill_stencil(pc, phase);
    benchmark::DoNotOptimize(pc.solve(b, 1e-8, x));
    phase += dphase;
  }
  state.counters["factorisations_per_solve"] =
      static_cast<double>(pc.factorisations()) / static_cast<double>(pc.solves());
  state.counters["triangular_solves_per_solve"] =
      static_cast<double>(pc.preconditioner_solves()) / static_cast<double>(pc.solves());
}
BENCHMARK(BM_PressureCorrectionSolve)->Arg(0)->Arg(1)->Arg(10)->Unit(benchmark::kMicrosecond);

}  // namespace
