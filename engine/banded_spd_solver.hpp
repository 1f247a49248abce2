#pragma once
// A symmetric positive definite banded matrix, factorised by LAPACK (dpbtrf) and solved
// with the factor. The riser's pressure-correction operator is a five-point stencil on a grid
// numbered row by row, so it is banded with half-bandwidth nx; a dense band Cholesky costs
// n nx^2 / 2 and has no sparse bookkeeping (measured against Eigen's SimplicialLDLT in
// docs/performance.md).
#include <span>
#include <vector>

namespace riser {

class BandedSpdSolver {
 public:
  BandedSpdSolver() = default;
  BandedSpdSolver(int n, int half_bandwidth);

  int size() const { return n_; }
  int half_bandwidth() const { return kd_; }

  // Sets every entry to zero, ready for assembly.
  void clear();
  // Adds to A(row, col) with col <= row <= col + half_bandwidth (the lower triangle).
  void add_lower(int row, int col, double value) { a_[index(row, col)] += value; }

  // Factorises the assembled matrix in place of a copy; false when it is not positive
  // definite.
  bool factorize();
  // Solves A x = b with the factorisation; b is overwritten with x.
  void solve_in_place(std::span<double> b) const;
  // Its two halves: L y = b, then L^T x = y.
  void forward_in_place(std::span<double> b) const;
  void backward_in_place(std::span<double> b) const;
  // L(row, col) of the factor, col <= row <= col + half_bandwidth.
  double factor_entry(int row, int col) const { return factor_[index(row, col)]; }
  // y = A x with the assembled (not the factorised) matrix.
  void multiply(std::span<const double> x, std::span<double> y) const;

 private:
  // LAPACK's lower band storage, column major: A(i, j) at ab[(i - j) + j (kd + 1)].
  std::size_t index(int row, int col) const {
    return static_cast<std::size_t>(row - col) + static_cast<std::size_t>(col) * (kd_ + 1);
  }

  int n_ = 0;
  int kd_ = 0;
  std::vector<double> a_;       // the assembled matrix
  std::vector<double> factor_;  // its Cholesky factor L (A = L L^T)
  std::vector<double> inv_diag_;  // 1 / L(j, j)
};

}  // namespace riser
