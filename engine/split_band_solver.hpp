#pragma once
// The pressure-correction operator of a grid numbered row by row (half-bandwidth nx), split
// by one grid row, the separator, into a lower and an upper half that are factorised and
// solved independently, one per thread, and joined through the separator's dense Schur
// complement: one level of nested dissection (George 1973). The upper half is numbered
// from the top down, so that both halves touch the separator in their last nx unknowns
// and its coupling to them stays an nx x nx block.
//
// With A = [A1 0 C1; 0 A2 C2; C1^T C2^T As] and A1 = L1 L1^T, A2 = L2 L2^T:
//   W = L^-1 C (nonzero in a half's last nx rows only), S = As - W1^T W1 - W2^T W2 = Ls Ls^T,
// and A x = b is L1 y1 = b1, L2 y2 = b2 (side by side), Ls Ls^T xs = bs - W1^T y1 - W2^T y2,
// then L1^T x1 = y1 - W1 xs, L2^T x2 = y2 - W2 xs (side by side).
#include <span>
#include <vector>

#include "engine/banded_spd_solver.hpp"
#include "engine/worker_pool.hpp"

namespace riser {

class SplitBandSolver {
 public:
  SplitBandSolver() = default;
  // nx unknowns per grid row, ny >= 3 rows.
  SplitBandSolver(int nx, int ny);

  int size() const { return n_; }

  void clear();
  // Adds to A(row, col), col <= row <= col + nx, in the row-by-row numbering.
  void add_lower(int row, int col, double value);

  // Factorises the halves side by side on pool (none: one after the other); false when
  // the matrix is not positive definite.
  bool factorize(WorkerPool* pool);
  // Solves A x = b; b is overwritten with x. Not safe to call from two threads at once.
  void solve_in_place(std::span<double> b, WorkerPool* pool) const;

 private:
  enum class Part { lower, separator, upper };
  Part part(int row) const { return row < n1_ ? Part::lower : (row < n1_ + ns_ ? Part::separator : Part::upper); }
  int upper_index(int row) const { return n_ - 1 - row; }  // the upper half from the top down
  // Forward substitution with a half's last ns x ns block of L: coupling -> W, in place.
  static void tail_forward(const BandedSpdSolver& half, std::vector<double>& coupling, int ns);

  int n_ = 0, ns_ = 0, n1_ = 0, n2_ = 0;
  BandedSpdSolver lower_, upper_;
  // A half's coupling to the separator, then W: ns x ns, row-major, [tail row][separator].
  std::vector<double> c1_, c2_;
  std::vector<double> schur_;  // the separator's block, then the lower Cholesky factor of S
  mutable std::vector<double> x1_, x2_, xs_;  // the halves' and the separator's unknowns
};

}  // namespace riser
