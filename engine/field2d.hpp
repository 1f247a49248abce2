#pragma once
// A 2-D array with one layer of ghost entries on every side, indexed (i, j) with
// i in [-1, nx], j in [-1, ny]. Ghosts carry boundary conditions on the staggered grid.
#include <cstddef>
#include <vector>

namespace riser {

class Field2D {
 public:
  Field2D() = default;
  Field2D(int nx, int ny, double value = 0.0)
      : nx_(nx), ny_(ny), data_(static_cast<std::size_t>(nx + 2) * (ny + 2), value) {}
  double& operator()(int i, int j) { return data_[offset(i, j)]; }
  double operator()(int i, int j) const { return data_[offset(i, j)]; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  void fill(double v) { std::fill(data_.begin(), data_.end(), v); }
  // Row j's interior entries, i in [0, nx), contiguous.
  const double* row(int j) const { return &data_[offset(0, j)]; }
  // Every entry, ghosts included, row by row (checkpoints).
  const std::vector<double>& values() const { return data_; }
  std::vector<double>& values() { return data_; }

 private:
  std::size_t offset(int i, int j) const {
    return static_cast<std::size_t>(j + 1) * (nx_ + 2) + static_cast<std::size_t>(i + 1);
  }
  int nx_ = 0, ny_ = 0;
  std::vector<double> data_;
};

}  // namespace riser
