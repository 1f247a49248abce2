#include "engine/banded_spd_solver.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <type_traits>

#include <Eigen/Core>

// LAPACK's Fortran interface (liblapack-dev); the trailing size_t is the hidden length of
// the character argument that gfortran passes.
extern "C" {
void dpbtrf_(const char* uplo, const int* n, const int* kd, double* ab, const int* ldab, int* info,
             std::size_t uplo_len);
}

namespace riser {

BandedSpdSolver::BandedSpdSolver(int n, int half_bandwidth)
    : n_(n), kd_(std::max(0, std::min(half_bandwidth, n - 1))) {
  if (n <= 0) throw std::invalid_argument("BandedSpdSolver: the size must be positive");
  a_.assign(static_cast<std::size_t>(n_) * (kd_ + 1), 0.0);
}

void BandedSpdSolver::clear() { std::fill(a_.begin(), a_.end(), 0.0); }

bool BandedSpdSolver::factorize() {
  factor_ = a_;
  const int ldab = kd_ + 1;
  int info = 0;
  dpbtrf_("L", &n_, &kd_, factor_.data(), &ldab, &info, 1);
  if (info != 0) return false;
  // Reciprocals of the diagonal: a division's latency would otherwise sit on the critical
  // path of every column of the triangular solves.
  inv_diag_.resize(n_);
  for (int j = 0; j < n_; ++j) inv_diag_[j] = 1.0 / factor_[static_cast<std::size_t>(j) * ldab];
  return true;
}

namespace {

// L y = b, then L^T x = y, on the band factor dpbtrf leaves (column j holds L(j..j+kd, j)).
// Written out rather than calling dpbtrs: at kd = 16 the reference BLAS's dtbsv is bound by
// the latency of a division per column and by loop bookkeeping, while these contiguous
// columns vectorise and multiply by reciprocals (measured: docs/performance.md). K > 0
// fixes the half-bandwidth at compile time (the riser's 8, 16 or 32 cells across); K = 0
// handles any, one column at a time.
template <int K>
void band_forward(const double* factor, const double* inv_diag, int n, int kd, double* x) {
  using Dynamic = Eigen::Map<const Eigen::VectorXd>;
  const int ld = kd + 1;
  auto column = [&](int j) { return factor + static_cast<std::size_t>(j) * ld; };
  // Forward, L y = b. Where four consecutive columns have their whole band inside the
  // matrix they are taken together: the block's unknowns follow one from another in
  // registers, and one pass updates the rows below all four, which quarters the chain of
  // dependent loads and stores that bounds this loop.
  int j = 0;
  if constexpr (K > 3) {
    for (; j + 3 + K <= n - 1; j += 4) {
      const double* c0 = column(j);
      const double* c1 = c0 + ld;
      const double* c2 = c1 + ld;
      const double* c3 = c2 + ld;
      const double x0 = x[j] * inv_diag[j];
      const double x1 = (x[j + 1] - c0[1] * x0) * inv_diag[j + 1];
      const double x2 = (x[j + 2] - c0[2] * x0 - c1[1] * x1) * inv_diag[j + 2];
      const double x3 = (x[j + 3] - c0[3] * x0 - c1[2] * x1 - c2[1] * x2) * inv_diag[j + 3];
      x[j] = x0;
      x[j + 1] = x1;
      x[j + 2] = x2;
      x[j + 3] = x3;
      double* below = x + j + 4;
      for (int t = 0; t <= K - 4; ++t) below[t] -= x0 * c0[4 + t] + x1 * c1[3 + t] + x2 * c2[2 + t] + x3 * c3[1 + t];
      below[K - 3] -= x1 * c1[K] + x2 * c2[K - 1] + x3 * c3[K - 2];
      below[K - 2] -= x2 * c2[K] + x3 * c3[K - 1];
      below[K - 1] -= x3 * c3[K];
    }
  }
  for (; j < n; ++j) {
    const double* col = column(j);
    x[j] *= inv_diag[j];
    const int len = std::min(kd, n - 1 - j);
    Eigen::Map<Eigen::VectorXd>(x + j + 1, len) -= x[j] * Dynamic(col + 1, len);
  }
}

template <int K>
void band_backward(const double* factor, const double* inv_diag, int n, int kd, double* x) {
  using Dynamic = Eigen::Map<const Eigen::VectorXd>;
  const int ld = kd + 1;
  auto column = [&](int j) { return factor + static_cast<std::size_t>(j) * ld; };
  // Backward, L^T x = y: the last columns one by one (their bands are cut by the end of
  // the matrix), then blocks of four.
  int j = n - 1;
  for (; j >= 0 && (K <= 3 || j + K > n - 1); --j) {
    const double* col = column(j);
    const int len = std::min(kd, n - 1 - j);
    x[j] = (x[j] - Dynamic(col + 1, len).dot(Dynamic(x + j + 1, len))) * inv_diag[j];
  }
  if constexpr (K > 3) {
    // Four columns at a time: the sums over the unknowns already found first (they do not
    // wait on one another), then the block's four in registers.
    for (; j >= 3; j -= 4) {
      const double* c3 = column(j);
      const double* c2 = c3 - ld;
      const double* c1 = c2 - ld;
      const double* c0 = c1 - ld;
      double s3 = 0.0, s2 = 0.0, s1 = 0.0, s0 = 0.0;
      for (int t = 1; t <= K; ++t) s3 += c3[t] * x[j + t];
      for (int t = 2; t <= K; ++t) s2 += c2[t] * x[j - 1 + t];
      for (int t = 3; t <= K; ++t) s1 += c1[t] * x[j - 2 + t];
      for (int t = 4; t <= K; ++t) s0 += c0[t] * x[j - 3 + t];
      const double x3 = (x[j] - s3) * inv_diag[j];
      const double x2 = (x[j - 1] - s2 - c2[1] * x3) * inv_diag[j - 1];
      const double x1 = (x[j - 2] - s1 - c1[1] * x2 - c1[2] * x3) * inv_diag[j - 2];
      const double x0 = (x[j - 3] - s0 - c0[1] * x1 - c0[2] * x2 - c0[3] * x3) * inv_diag[j - 3];
      x[j] = x3;
      x[j - 1] = x2;
      x[j - 2] = x1;
      x[j - 3] = x0;
    }
    for (; j >= 0; --j) {
      const double* col = column(j);
      const int len = std::min(kd, n - 1 - j);
      x[j] = (x[j] - Dynamic(col + 1, len).dot(Dynamic(x + j + 1, len))) * inv_diag[j];
    }
  }
}

// Calls body(std::integral_constant<int, K>) with the width fixed at compile time for the
// riser's grids, 8, 16 or 32 cells across, and K = 0 (any width) otherwise.
template <class Body>
void with_fixed_width(int kd, Body&& body) {
  switch (kd) {
    case 8: body(std::integral_constant<int, 8>{}); break;
    case 16: body(std::integral_constant<int, 16>{}); break;
    case 32: body(std::integral_constant<int, 32>{}); break;
    default: body(std::integral_constant<int, 0>{}); break;
  }
}

}  // namespace

void BandedSpdSolver::forward_in_place(std::span<double> b) const {
  with_fixed_width(kd_, [&](auto k) { band_forward<k()>(factor_.data(), inv_diag_.data(), n_, kd_, b.data()); });
}

void BandedSpdSolver::backward_in_place(std::span<double> b) const {
  with_fixed_width(kd_, [&](auto k) { band_backward<k()>(factor_.data(), inv_diag_.data(), n_, kd_, b.data()); });
}

void BandedSpdSolver::solve_in_place(std::span<double> b) const {
  forward_in_place(b);
  backward_in_place(b);
}

void BandedSpdSolver::multiply(std::span<const double> x, std::span<double> y) const {
  std::fill(y.begin(), y.end(), 0.0);
  for (int j = 0; j < n_; ++j) {
    const double* col = &a_[index(j, j)];
    y[j] += col[0] * x[j];
    const int last = std::min(n_ - 1, j + kd_);
    for (int i = j + 1; i <= last; ++i) {
      const double aij = col[i - j];
      y[i] += aij * x[j];
      y[j] += aij * x[i];
    }
  }
}

}  // namespace riser
