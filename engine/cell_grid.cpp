#include "engine/cell_grid.hpp"

namespace riser {

void CellGrid::configure(const Domain& domain, double min_cell_m) {
  nx_ = std::max(1, static_cast<int>(std::floor(domain.width / min_cell_m)));
  ny_ = std::max(1, static_cast<int>(std::floor(domain.height / min_cell_m)));
  lx_ = domain.width / nx_;
  ly_ = domain.height / ny_;
  inv_lx_ = 1.0 / lx_;
  inv_ly_ = 1.0 / ly_;
  periodic_x_ = domain.periodic_x();
  periodic_y_ = domain.periodic_y();
  head_.assign(static_cast<std::size_t>(nx_) * ny_, -1);
}

void CellGrid::reset(int n) {
  std::fill(head_.begin(), head_.end(), -1);
  next_.assign(n, -1);
  prev_.assign(n, -1);
  cell_of_.assign(n, -1);
}

void CellGrid::insert(int i, int cell) {
  const int h = head_[cell];
  next_[i] = h;
  prev_[i] = -1;
  if (h >= 0) prev_[h] = i;
  head_[cell] = i;
  cell_of_[i] = cell;
}

void CellGrid::remove(int i) {
  const int p = prev_[i], n = next_[i];
  if (p >= 0) {
    next_[p] = n;
  } else {
    head_[cell_of_[i]] = n;
  }
  if (n >= 0) prev_[n] = p;
  cell_of_[i] = -1;
}

}  // namespace riser
