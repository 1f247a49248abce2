#include "engine/clusters.hpp"

#include <algorithm>
#include <cmath>

namespace riser {

std::vector<Cluster> find_clusters(const Field2D& solids, double dx, double dy, double threshold,
                                   const ParticleArrays& p) {
  const int nx = solids.nx(), ny = solids.ny();
  // Mass and vertical momentum of the particles, per cell of their centre.
  std::vector<double> mass(static_cast<std::size_t>(nx) * ny, 0.0), momentum(mass.size(), 0.0);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const int i = static_cast<int>(std::floor(p.x[k] / dx)), j = static_cast<int>(std::floor(p.y[k] / dy));
    if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
    mass[j * nx + i] += p.mass[k];
    momentum[j * nx + i] += p.mass[k] * p.vy[k];
  }
  std::vector<int> label(mass.size(), -1);
  std::vector<Cluster> out;
  std::vector<int> stack;
  for (int j0 = 0; j0 < ny; ++j0) {
    for (int i0 = 0; i0 < nx; ++i0) {
      if (label[j0 * nx + i0] >= 0 || !(solids(i0, j0) > threshold)) continue;
      // Flood fill over face neighbours.
      Cluster c;
      double weight = 0.0, momentum_sum = 0.0;
      const int id = static_cast<int>(out.size());
      label[j0 * nx + i0] = id;
      stack.assign(1, j0 * nx + i0);
      while (!stack.empty()) {
        const int cell = stack.back();
        stack.pop_back();
        const int i = cell % nx, j = cell / nx;
        const double phi = solids(i, j);
        ++c.cells;
        c.x_m += phi * (i + 0.5) * dx;
        c.y_m += phi * (j + 0.5) * dy;
        weight += phi;
        c.solids_mass_kg += mass[cell];
        momentum_sum += momentum[cell];
        c.at_wall = c.at_wall || i == 0 || i == nx - 1;
        const int nb[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
        for (const auto& q : nb) {
          if (q[0] < 0 || q[1] < 0 || q[0] >= nx || q[1] >= ny) continue;
          const int n = q[1] * nx + q[0];
          if (label[n] >= 0 || !(solids(q[0], q[1]) > threshold)) continue;
          label[n] = id;
          stack.push_back(n);
        }
      }
      c.area_m2 = c.cells * dx * dy;
      c.x_m /= weight;
      c.y_m /= weight;
      c.vertical_velocity_m_s = c.solids_mass_kg > 0.0 ? momentum_sum / c.solids_mass_kg : 0.0;
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace riser
