#include "engine/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/cell_grid.hpp"

namespace riser {

EnergyMomentum measure_energy_momentum(const ParticleArrays& p) {
  EnergyMomentum r;
  const std::size_t n = p.size();
  Vec2 v_sum;
  for (std::size_t i = 0; i < n; ++i) {
    const double m = p.mass[i];
    r.translational_j += 0.5 * m * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
    r.rotational_j += 0.5 * p.inertia[i] * p.omega[i] * p.omega[i];
    r.momentum += Vec2{m * p.vx[i], m * p.vy[i]};
    r.mass_kg += m;
    v_sum += Vec2{p.vx[i], p.vy[i]};
  }
  if (n > 0) {
    const Vec2 mean = v_sum / static_cast<double>(n);
    double sq = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = p.vx[i] - mean.x, dy = p.vy[i] - mean.y;
      sq += dx * dx + dy * dy;
    }
    r.temperature_m2_s2 = 0.5 * sq / static_cast<double>(n);
  }
  return r;
}

double potential_energy(const ParticleArrays& p, Vec2 gravity) {
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e -= p.mass[i] * (gravity.x * p.x[i] + gravity.y * p.y[i]);
  return e;
}

FallReading read_fall(const ParticleArrays& p, Vec2 gravity, const Domain& domain) {
  FallReading r;
  const double g = std::hypot(gravity.x, gravity.y);
  if (p.size() == 0 || !(g > 0.0)) return r;
  const Vec2 up{-gravity.x / g, -gravity.y / g};
  // The lowest corner: the box's extent below the origin along the up direction.
  const double lowest = std::min(0.0, up.x * domain.width) + std::min(0.0, up.y * domain.height);
  const EnergyMomentum em = measure_energy_momentum(p);
  double mass_height = 0.0, potential = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double h = up.x * p.x[i] + up.y * p.y[i] - lowest;
    mass_height += p.mass[i] * h;
    potential += p.mass[i] * g * (h - p.radius[i]);
  }
  r.height_m = mass_height / em.mass_kg;
  r.energy_above_floor_j = em.total_j() + potential;
  return r;
}

OverlapReport measure_overlap(const ParticleArrays& p, const Domain& domain) {
  OverlapReport rep;
  const int n = static_cast<int>(p.size());
  if (n == 0) return rep;
  const double dmax = 2.0 * *std::max_element(p.radius.begin(), p.radius.end());
  CellGrid grid;
  grid.configure(domain, std::max(dmax, 1e-300));
  grid.reset(n);
  std::vector<double> x(p.x), y(p.y);
  for (int i = 0; i < n; ++i) {
    if (domain.periodic_x()) x[i] -= domain.width * std::floor(x[i] / domain.width);
    if (domain.periodic_y()) y[i] -= domain.height * std::floor(y[i] / domain.height);
    grid.insert(i, grid.index(grid.column_of(x[i]), grid.row_of(y[i])));
  }
  for (int i = 0; i < n; ++i) {
    grid.for_each_neighbour_cell(grid.cell_of(i), [&](int cell) {
      for (int j = grid.first(cell); j >= 0; j = grid.next(j)) {
        if (j <= i) continue;
        const Vec2 r = domain.minimum_image(x[i] - x[j], y[i] - y[j]);
        const double depth = p.radius[i] + p.radius[j] - norm(r);
        if (depth > rep.max_depth_m) {
          rep.max_depth_m = depth;
          rep.pair_a = i;
          rep.pair_b = j;
          rep.wall_particle = -1;
        }
      }
    });
    const double r = p.radius[i];
    double wall_depth = 0.0;
    if (domain.reflects(Side::left)) wall_depth = std::max(wall_depth, r - x[i]);
    if (domain.reflects(Side::right)) wall_depth = std::max(wall_depth, x[i] + r - domain.width);
    if (domain.reflects(Side::bottom)) wall_depth = std::max(wall_depth, r - y[i]);
    if (domain.reflects(Side::top)) wall_depth = std::max(wall_depth, y[i] + r - domain.height);
    if (wall_depth > rep.max_depth_m) {
      rep.max_depth_m = wall_depth;
      rep.wall_particle = i;
      rep.pair_a = rep.pair_b = -1;
    }
  }
  return rep;
}

std::int64_t count_outside(const ParticleArrays& p, const Domain& domain, double tolerance_m) {
  std::int64_t count = 0;
  auto out = [&](Side s, double beyond) {
    return domain.side(s) != BoundaryKind::outflow && beyond > tolerance_m;
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (out(Side::left, -p.x[i]) || out(Side::right, p.x[i] - domain.width) ||
        out(Side::bottom, -p.y[i]) || out(Side::top, p.y[i] - domain.height))
      ++count;
  }
  return count;
}

}  // namespace riser
