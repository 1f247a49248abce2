#include "engine/count_dispersion.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/scene.hpp"

namespace riser {

CountDispersion count_dispersion(const ParticleArrays& p, const Scene& s) {
  return count_dispersion(p, s.domain.width, s.domain.height, kDispersionCellDiameters * s.particles.diameter_m);
}

CountDispersion count_dispersion(const ParticleArrays& p, double width_m, double height_m, double cell_side_m) {
  const std::vector<double>& x = p.x;
  const std::vector<double>& y = p.y;
  CountDispersion out;
  out.nx = std::max(1, static_cast<int>(std::lround(width_m / cell_side_m)));
  out.ny = std::max(1, static_cast<int>(std::lround(height_m / cell_side_m)));
  std::vector<double> counts(static_cast<std::size_t>(out.nx) * static_cast<std::size_t>(out.ny), 0.0);
  double counted = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] >= 0.0 && x[i] <= width_m && y[i] >= 0.0 && y[i] <= height_m)) continue;
    const int ix = std::min(out.nx - 1, static_cast<int>(x[i] / width_m * out.nx));
    const int iy = std::min(out.ny - 1, static_cast<int>(y[i] / height_m * out.ny));
    counts[static_cast<std::size_t>(iy) * static_cast<std::size_t>(out.nx) + static_cast<std::size_t>(ix)] += 1.0;
    counted += 1.0;
  }
  if (counted == 0.0) return out;
  const double cells = static_cast<double>(counts.size());
  out.mean_count = counted / cells;
  double sum_sq = 0.0;
  for (double c : counts) sum_sq += (c - out.mean_count) * (c - out.mean_count);
  // The population variance over the cells: the cells are the whole domain, not a sample.
  out.index = sum_sq / cells / out.mean_count;
  return out;
}

}  // namespace riser
