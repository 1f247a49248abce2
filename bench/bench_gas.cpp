// One gas step on the riser grid (issue 3 target: 16 x 400 cells in at most 2 ms).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "engine/gas_solver.hpp"

namespace {

void BM_GasStep(benchmark::State& state) {
  riser::GasGridSpec grid;
  grid.nx = static_cast<int>(state.range(0));
  grid.ny = static_cast<int>(state.range(1));
  grid.width_m = 0.08;
  grid.height_m = 2.0;
  using K = riser::GasBoundaryKind;
  grid.sides = {riser::GasSide{K::no_slip}, riser::GasSide{K::no_slip},
                riser::GasSide{K::inflow, 5.0}, riser::GasSide{K::outflow}};
  riser::GasSolver gas(grid, riser::GasProperties{}, riser::GasSolverSettings{});
  const bool moving_particles = state.range(2) != 0;
  const double dt = 1e-4;
  for (int k = 0; k < 50; ++k) gas.step(dt, {0.0, -9.81});  // develop the flow first
  int step = 0;
  double worst_residual = 0.0;
  for (auto _ : state) {
    if (moving_particles) {
      // A void fraction that changes every step, as particles move: the operator changes.
      riser::Field2D& eps = gas.void_fraction_next();
      for (int j = 0; j < grid.ny; ++j)
        for (int i = 0; i < grid.nx; ++i)
          eps(i, j) = 1.0 - 0.01 * (1.0 + std::sin(0.3 * i + 0.05 * j + 0.01 * step));
    }
    worst_residual = std::max(worst_residual, gas.step(dt, {0.0, -9.81}).solver_residual);
    ++step;
  }
  state.counters["solver_residual"] = worst_residual;
}

// Args: cells across, cells up, void fraction changing every step (0/1).
BENCHMARK(BM_GasStep)->Args({16, 400, 0})->Args({16, 400, 1})->Args({32, 800, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
