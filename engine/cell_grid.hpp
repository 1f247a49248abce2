#pragma once
// Neighbour cells: a uniform grid whose cells are at least one contact distance wide, so a
// particle can only touch particles in its own and the 8 surrounding cells. Each cell keeps
// a doubly linked list of the particles whose centre it holds (O(1) moves).
#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/domain.hpp"
#include "engine/floor_to_int.hpp"

namespace riser {

class CellGrid {
 public:
  // Cells of side >= min_cell_m (at least one per axis; periodic axes need three).
  void configure(const Domain& domain, double min_cell_m);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double cell_width() const { return lx_; }
  double cell_height() const { return ly_; }
  int cell_count() const { return nx_ * ny_; }

  int column_of(double x) const {
    return std::clamp(floor_to_int(x * inv_lx_), 0, nx_ - 1);
  }
  int row_of(double y) const {
    return std::clamp(floor_to_int(y * inv_ly_), 0, ny_ - 1);
  }
  int index(int ix, int iy) const { return iy * nx_ + ix; }
  int column(int cell) const { return cell - row(cell) * nx_; }
  int row(int cell) const { return cell / nx_; }

  // Empties the grid and sizes it for n particles.
  void reset(int n);
  void insert(int i, int cell);
  void remove(int i);
  void move(int i, int cell) {
    remove(i);
    insert(i, cell);
  }
  int cell_of(int i) const { return cell_of_[i]; }
  int first(int cell) const { return head_[cell]; }
  int next(int i) const { return next_[i]; }

  // Column (row) index offset by d, wrapped on periodic axes; -1 when off the grid.
  int shifted_column(int ix, int d) const { return shift(ix, d, nx_, periodic_x_); }
  int shifted_row(int iy, int d) const { return shift(iy, d, ny_, periodic_y_); }

  // Calls f(cell) for the (up to) 9 cells around and including `cell`.
  template <class F>
  void for_each_neighbour_cell(int cell, F&& f) const {
    const int ix = column(cell), iy = row(cell);
    const int cols[3] = {shifted_column(ix, -1), ix, shifted_column(ix, 1)};
    for (int dy = -1; dy <= 1; ++dy) {
      const int jy = shifted_row(iy, dy);
      if (jy < 0) continue;
      const int base = jy * nx_;
      for (int jx : cols)
        if (jx >= 0) f(base + jx);
    }
  }

 private:
  // |d| <= 1 in every use, so one add or subtract wraps (no integer division).
  static int shift(int i, int d, int n, bool periodic) {
    const int j = i + d;
    if (j < 0) return periodic ? j + n : -1;
    if (j >= n) return periodic ? j - n : -1;
    return j;
  }

  int nx_ = 1, ny_ = 1;
  double lx_ = 1.0, ly_ = 1.0, inv_lx_ = 1.0, inv_ly_ = 1.0;
  bool periodic_x_ = false, periodic_y_ = false;
  std::vector<int> head_, next_, prev_, cell_of_;
};

}  // namespace riser
