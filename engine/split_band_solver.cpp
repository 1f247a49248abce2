#include "engine/split_band_solver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace riser {

SplitBandSolver::SplitBandSolver(int nx, int ny) {
  if (nx <= 0 || ny < 3) throw std::invalid_argument("SplitBandSolver: needs at least one column and three rows");
  ns_ = nx;
  n_ = nx * ny;
  // The separator in the middle row: halves of equal work for the two threads.
  const int middle = ny / 2;
  n1_ = middle * nx;
  n2_ = n_ - n1_ - ns_;
  lower_ = BandedSpdSolver(n1_, nx);
  upper_ = BandedSpdSolver(n2_, nx);
  c1_.assign(static_cast<std::size_t>(ns_) * ns_, 0.0);
  c2_ = c1_;
  schur_ = c1_;
  x1_.resize(n1_);
  x2_.resize(n2_);
  xs_.resize(ns_);
}

void SplitBandSolver::clear() {
  lower_.clear();
  upper_.clear();
  std::fill(c1_.begin(), c1_.end(), 0.0);
  std::fill(c2_.begin(), c2_.end(), 0.0);
  std::fill(schur_.begin(), schur_.end(), 0.0);
}

void SplitBandSolver::add_lower(int row, int col, double value) {
  const Part pr = part(row), pc = part(col);
  if (pr == Part::lower) {  // then col <= row is in the lower half too
    lower_.add_lower(row, col, value);
  } else if (pr == Part::separator && pc == Part::separator) {
    schur_[static_cast<std::size_t>(row - n1_) * ns_ + (col - n1_)] += value;
    if (row != col) schur_[static_cast<std::size_t>(col - n1_) * ns_ + (row - n1_)] += value;
  } else if (pr == Part::separator) {  // col in the lower half's last ns rows
    c1_[static_cast<std::size_t>(col - (n1_ - ns_)) * ns_ + (row - n1_)] += value;
  } else if (pc == Part::separator) {  // row in the upper half's last ns rows (top-down)
    c2_[static_cast<std::size_t>(upper_index(row) - (n2_ - ns_)) * ns_ + (col - n1_)] += value;
  } else if (pc == Part::upper) {
    // Reversed numbering turns the lower triangle into the upper one: store its transpose.
    upper_.add_lower(upper_index(col), upper_index(row), value);
  } else {
    throw std::invalid_argument("SplitBandSolver: an entry couples the two halves across the separator");
  }
}

void SplitBandSolver::tail_forward(const BandedSpdSolver& half, std::vector<double>& coupling, int ns) {
  // L_tail w = c, column by column of the separator; rows of the half's tail t = 0..ns-1.
  const int base = half.size() - ns;
  for (int t = 0; t < ns; ++t) {
    for (int s = 0; s < ns; ++s) {
      double v = coupling[static_cast<std::size_t>(t) * ns + s];
      for (int k = 0; k < t; ++k) v -= half.factor_entry(base + t, base + k) * coupling[static_cast<std::size_t>(k) * ns + s];
      coupling[static_cast<std::size_t>(t) * ns + s] = v / half.factor_entry(base + t, base + t);
    }
  }
}

bool SplitBandSolver::factorize(WorkerPool* pool) {
  bool lower_ok = false, upper_ok = false;
  auto lower = [&] {
    lower_ok = lower_.factorize();
    if (lower_ok) tail_forward(lower_, c1_, ns_);
  };
  auto upper = [&] {
    upper_ok = upper_.factorize();
    if (upper_ok) tail_forward(upper_, c2_, ns_);
  };
  if (pool) {
    pool->side_by_side(lower, upper);
  } else {
    lower();
    upper();
  }
  if (!lower_ok || !upper_ok) return false;
  // S = As - W1^T W1 - W2^T W2, then its Cholesky factor in place (lower triangle).
  std::vector<double>& s = schur_;
  const int m = ns_;
  for (int a = 0; a < m; ++a)
    for (int b = 0; b <= a; ++b) {
      double v = s[static_cast<std::size_t>(a) * m + b];
      for (int t = 0; t < m; ++t)
        v -= c1_[static_cast<std::size_t>(t) * m + a] * c1_[static_cast<std::size_t>(t) * m + b] +
             c2_[static_cast<std::size_t>(t) * m + a] * c2_[static_cast<std::size_t>(t) * m + b];
      s[static_cast<std::size_t>(a) * m + b] = v;
    }
  for (int j = 0; j < m; ++j) {
    double d = s[static_cast<std::size_t>(j) * m + j];
    for (int k = 0; k < j; ++k) d -= s[static_cast<std::size_t>(j) * m + k] * s[static_cast<std::size_t>(j) * m + k];
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    s[static_cast<std::size_t>(j) * m + j] = d;
    for (int i = j + 1; i < m; ++i) {
      double v = s[static_cast<std::size_t>(i) * m + j];
      for (int k = 0; k < j; ++k) v -= s[static_cast<std::size_t>(i) * m + k] * s[static_cast<std::size_t>(j) * m + k];
      s[static_cast<std::size_t>(i) * m + j] = v / d;
    }
  }
  return true;
}

void SplitBandSolver::solve_in_place(std::span<double> b, WorkerPool* pool) const {
  const int m = ns_;
  auto both = [&](auto&& on_lower, auto&& on_upper) {
    if (pool) {
      pool->side_by_side(on_lower, on_upper);
    } else {
      on_lower();
      on_upper();
    }
  };
  // Forward: each half on its own (the upper one gathered top-down).
  both(
      [&] {
        std::copy(b.begin(), b.begin() + n1_, x1_.begin());
        lower_.forward_in_place(x1_);
      },
      [&] {
        for (int k = 0; k < n2_; ++k) x2_[k] = b[n_ - 1 - k];
        upper_.forward_in_place(x2_);
      });
  // The separator: Ls Ls^T xs = bs - W1^T y1 - W2^T y2, with the halves' last m unknowns.
  const double* y1 = x1_.data() + (n1_ - m);
  const double* y2 = x2_.data() + (n2_ - m);
  for (int s = 0; s < m; ++s) {
    double v = b[n1_ + s];
    for (int t = 0; t < m; ++t)
      v -= c1_[static_cast<std::size_t>(t) * m + s] * y1[t] + c2_[static_cast<std::size_t>(t) * m + s] * y2[t];
    xs_[s] = v;
  }
  for (int i = 0; i < m; ++i) {
    double v = xs_[i];
    for (int k = 0; k < i; ++k) v -= schur_[static_cast<std::size_t>(i) * m + k] * xs_[k];
    xs_[i] = v / schur_[static_cast<std::size_t>(i) * m + i];
  }
  for (int i = m - 1; i >= 0; --i) {
    double v = xs_[i];
    for (int k = i + 1; k < m; ++k) v -= schur_[static_cast<std::size_t>(k) * m + i] * xs_[k];
    xs_[i] = v / schur_[static_cast<std::size_t>(i) * m + i];
  }
  // Backward: y - W xs in each half's last m rows, then L^T on its own, scattered back.
  both(
      [&] {
        double* tail = x1_.data() + (n1_ - m);
        for (int t = 0; t < m; ++t)
          for (int s = 0; s < m; ++s) tail[t] -= c1_[static_cast<std::size_t>(t) * m + s] * xs_[s];
        lower_.backward_in_place(x1_);
        std::copy(x1_.begin(), x1_.end(), b.begin());
      },
      [&] {
        double* tail = x2_.data() + (n2_ - m);
        for (int t = 0; t < m; ++t)
          for (int s = 0; s < m; ++s) tail[t] -= c2_[static_cast<std::size_t>(t) * m + s] * xs_[s];
        upper_.backward_in_place(x2_);
        for (int k = 0; k < n2_; ++k) b[n_ - 1 - k] = x2_[k];
      });
  std::copy(xs_.begin(), xs_.end(), b.begin() + n1_);
}

}  // namespace riser
