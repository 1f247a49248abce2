// The pressure-correction solve: the band factor and the preconditioned iterations against
// a dense reference solve of the same operator, on every combination of periodic sides.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <random>

#include "engine/banded_spd_solver.hpp"
#include "engine/pressure_correction.hpp"
#include "engine/split_band_solver.hpp"
#include "engine/worker_pool.hpp"

namespace {

using riser::PressureCorrection;

// The dense operator the stencil stands for, built independently of the solver.
Eigen::MatrixXd dense_operator(int nx, int ny, const std::vector<double>& diag, const std::vector<double>& west,
                               const std::vector<double>& south) {
  const int n = nx * ny;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int r = j * nx + i;
      a(r, r) += diag[r];
      const int w = j * nx + (i + nx - 1) % nx, s = ((j + ny - 1) % ny) * nx + i;
      a(r, w) -= west[r];
      a(w, r) -= west[r];
      a(r, s) -= south[r];
      a(s, r) -= south[r];
    }
  return a;
}

// A riser-like stencil: couplings from a void fraction in [0.9, 1] (scaled by `shift` to
// move the operator a little), diagonally dominant through a positive shift.
void fill(PressureCorrection& pc, int nx, int ny, bool px, bool py, std::mt19937& rng, double change) {
  std::uniform_real_distribution<double> eps(0.9, 1.0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int r = j * nx + i;
      const double scale = 1.0 + change * (eps(rng) - 0.95);
      pc.west()[r] = (i > 0 || px) ? 4.0 * scale * eps(rng) : 0.0;
      pc.south()[r] = (j > 0 || py) ? 4.0 * scale * eps(rng) : 0.0;
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int r = j * nx + i;
      const double e = pc.west()[j * nx + (i + 1) % nx] * ((i + 1 < nx) || px);
      const double n = pc.south()[((j + 1) % ny) * nx + i] * ((j + 1 < ny) || py);
      pc.diag()[r] = 0.01 + pc.west()[r] + pc.south()[r] + e + n + (j == ny - 1 && !py ? 8.0 : 0.0);
    }
}

Eigen::VectorXd random_rhs(int n, std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::VectorXd b(n);
  for (int k = 0; k < n; ++k) b[k] = g(rng);
  return b;
}

class BandedSpdSolverWidths : public ::testing::TestWithParam<int> {};

// kd = 7 runs the general loops; 8, 16 and 32 the fixed-width paired ones (with n odd and
// even, so that the unpaired ends are exercised).
TEST_P(BandedSpdSolverWidths, SolvesABandedSystemLikeADenseCholesky) {
  const int kd = GetParam(), n = 150 + kd;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  riser::BandedSpdSolver band(n, kd);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = j + 1; i <= std::min(n - 1, j + kd); ++i) {
      const double v = u(rng);
      band.add_lower(i, j, v);
      a(i, j) = a(j, i) = v;
    }
  for (int j = 0; j < n; ++j) {
    band.add_lower(j, j, 2.0 * kd + 1.0);  // diagonally dominant: positive definite
    a(j, j) = 2.0 * kd + 1.0;
  }
  ASSERT_TRUE(band.factorize());
  Eigen::VectorXd b = random_rhs(n, rng), x = b;
  band.solve_in_place({x.data(), static_cast<std::size_t>(n)});
  const Eigen::VectorXd ref = a.ldlt().solve(b);
  EXPECT_LT((x - ref).norm() / ref.norm(), 1e-13);
  Eigen::VectorXd y(n);
  band.multiply({ref.data(), static_cast<std::size_t>(n)}, {y.data(), static_cast<std::size_t>(n)});
  EXPECT_LT((y - a * ref).norm() / b.norm(), 1e-13);
}

INSTANTIATE_TEST_SUITE_P(Widths, BandedSpdSolverWidths, ::testing::Values(7, 8, 16, 32));

TEST(BandedSpdSolver, ReportsAMatrixThatIsNotPositiveDefinite) {
  riser::BandedSpdSolver band(3, 1);
  band.add_lower(0, 0, 1.0);
  band.add_lower(1, 0, 2.0);  // [[1, 2], [2, 1]] has a negative eigenvalue
  band.add_lower(1, 1, 1.0);
  band.add_lower(2, 2, 1.0);
  EXPECT_FALSE(band.factorize());
}

// The five-point operator of an nx x ny grid, numbered row by row, with random positive
// face couplings, in the split solver and in a dense reference.
struct SplitCase {
  int nx, ny;
  bool threaded;
};
class SplitBandSolverGrids : public ::testing::TestWithParam<SplitCase> {};

TEST_P(SplitBandSolverGrids, SolvesTheGridOperatorLikeADenseCholesky) {
  const auto [nx, ny, threaded] = GetParam();
  const int n = nx * ny;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coupling(0.1, 1.0);
  riser::SplitBandSolver split(nx, ny);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  auto add = [&](int r, int c, double v) {
    split.add_lower(r, c, v);
    a(r, c) += v;
    if (r != c) a(c, r) += v;
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int r = j * nx + i;
      double d = 0.05;  // a little compressibility, as the gas's c eps / dt
      if (i > 0) {
        const double w = coupling(rng);
        add(r, r - 1, -w);
        d += w;
        a(r - 1, r - 1) += w;
        split.add_lower(r - 1, r - 1, w);
      }
      if (j > 0) {
        const double w = coupling(rng);
        add(r, r - nx, -w);
        d += w;
        a(r - nx, r - nx) += w;
        split.add_lower(r - nx, r - nx, w);
      }
      add(r, r, d);
    }
  riser::WorkerPool pool(threaded ? 2 : 1);
  ASSERT_TRUE(split.factorize(threaded ? &pool : nullptr));
  const Eigen::VectorXd b = random_rhs(n, rng);
  Eigen::VectorXd x = b;
  split.solve_in_place({x.data(), static_cast<std::size_t>(n)}, threaded ? &pool : nullptr);
  const Eigen::VectorXd ref = a.ldlt().solve(b);
  // Both are backward stable; the operator's condition number (about the grid's size
  // squared over the compressibility) bounds how far apart they may be.
  EXPECT_LT((x - ref).norm() / ref.norm(), 1e-11);
  EXPECT_LT((a * x - b).norm() / b.norm(), 1e-13);
}

// Odd and even row counts (the separator in the middle or just above it), the riser's
// 16 across with the paired solves, and the fewest rows a split allows.
INSTANTIATE_TEST_SUITE_P(Grids, SplitBandSolverGrids,
                         ::testing::Values(SplitCase{16, 40, true}, SplitCase{16, 41, false}, SplitCase{7, 30, true},
                                           SplitCase{5, 3, false}, SplitCase{8, 64, true}));

TEST(SplitBandSolver, ReportsAMatrixThatIsNotPositiveDefinite) {
  // Positive definite halves, an indefinite separator: the Schur complement's Cholesky fails.
  riser::SplitBandSolver split(1, 3);
  split.add_lower(0, 0, 1.0);
  split.add_lower(1, 0, 2.0);
  split.add_lower(1, 1, 1.0);
  split.add_lower(2, 2, 1.0);
  EXPECT_FALSE(split.factorize(nullptr));
}

struct Sides {
  bool px, py;
};
class PressureCorrectionSides : public ::testing::TestWithParam<Sides> {};

TEST_P(PressureCorrectionSides, MatchesADenseSolveFreshAndWithAStaleFactor) {
  const auto [px, py] = GetParam();
  const int nx = 6, ny = 9, n = nx * ny;
  std::mt19937 rng(11);
  PressureCorrection pc(nx, ny, px, py);
  const double tol = 1e-10;
  for (int step = 0; step < 6; ++step) {
    // Step 0 factorises; later steps change the operator by a few per cent and are solved
    // with the factor of an earlier one.
    fill(pc, nx, ny, px, py, rng, step == 0 ? 0.0 : 0.05);
    const Eigen::MatrixXd a = dense_operator(nx, ny, pc.diag(), pc.west(), pc.south());
    Eigen::VectorXd ax;
    pc.multiply(Eigen::VectorXd::Ones(n), ax);
    EXPECT_LT((ax - a * Eigen::VectorXd::Ones(n)).norm(), 1e-12 * a.norm()) << "the stencil's product";
    const Eigen::VectorXd b = random_rhs(n, rng);
    Eigen::VectorXd x;
    const riser::PressureSolveReport rep = pc.solve(b, tol, x);
    EXPECT_LE(rep.relative_residual, tol);
    EXPECT_LT((a * x - b).norm() / b.norm(), 2.0 * tol) << "step " << step;
  }
  EXPECT_LT(pc.factorisations(), 6u) << "a stale factor should serve a slightly changed operator";
}

INSTANTIATE_TEST_SUITE_P(AllSides, PressureCorrectionSides,
                         ::testing::Values(Sides{false, false}, Sides{true, false}, Sides{false, true},
                                           Sides{true, true}));

TEST(PressureCorrection, RestoredFromACheckpointSolvesBitForBit) {
  const int nx = 5, ny = 7, n = nx * ny;
  std::mt19937 rng(5);
  PressureCorrection a(nx, ny, false, false), b(nx, ny, false, false);
  fill(a, nx, ny, false, false, rng, 0.0);
  Eigen::VectorXd x;
  a.solve(random_rhs(n, rng), 1e-10, x);  // a now holds a factor of this operator
  riser::ByteWriter w;
  a.save(w);
  riser::ByteReader r(w.bytes());
  b.restore(r);
  // A changed operator: both precondition with the saved factor.
  fill(a, nx, ny, false, false, rng, 0.05);
  b.diag() = a.diag();
  b.west() = a.west();
  b.south() = a.south();
  const Eigen::VectorXd rhs = random_rhs(n, rng);
  Eigen::VectorXd xa, xb;
  a.solve(rhs, 1e-10, xa);
  b.solve(rhs, 1e-10, xb);
  for (int k = 0; k < n; ++k) EXPECT_EQ(xa[k], xb[k]) << k;
}

}  // namespace
