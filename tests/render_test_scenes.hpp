#pragma once
// Synthetic snapshots with a known picture: a riser strip with a dense band near the wall.
#include <cmath>

#include "engine/snapshot.hpp"

namespace riser::test {

inline Snapshot synthetic_riser(int particles = 2000, int nx = 16, int ny = 400) {
  Snapshot s;
  s.title = "synthetic riser";
  s.time_s = 1.25;
  s.width_m = 0.08;
  s.height_m = 2.0;
  s.parameters.particle = {0.94, 0.28, 0.0};
  s.parameters.wall = {0.94, 0.28, 0.0};
  s.parameters.gas_velocity_m_s = 5.0;
  // Particles on a deterministic lattice-like spiral; a falling cluster near the left wall
  // around y = 0.5 m.
  for (int k = 0; k < particles; ++k) {
    const bool cluster = k % 4 == 0;
    const double fx = std::fmod(0.6180339887 * k, 1.0), fy = std::fmod(0.7548776662 * k, 1.0);
    const double x = cluster ? 0.001 + 0.012 * fx : 0.001 + 0.078 * fx;
    const double y = cluster ? 0.45 + 0.1 * fy : 0.001 + 1.998 * fy;
    s.x.push_back(x);
    s.y.push_back(y);
    s.vx.push_back(0.1 * (fx - 0.5));
    s.vy.push_back(cluster ? -1.0 : 3.0 * fy);
    s.omega.push_back(100.0 * (fy - 0.5));
    s.radius.push_back(2.5e-4);
    s.id.push_back(static_cast<std::uint64_t>(k));
  }
  s.has_gas = true;
  SnapshotGas& g = s.gas;
  g.nx = nx;
  g.ny = ny;
  g.dx = s.width_m / nx;
  g.dy = s.height_m / ny;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = (i + 0.5) * g.dx, y = (j + 0.5) * g.dy;
      const double wall = std::exp(-x / 0.01) + std::exp(-(s.width_m - x) / 0.01);
      g.solids_fraction.push_back(0.01 + 0.05 * wall * std::exp(-std::pow((y - 0.5) / 0.05, 2)));
      g.u.push_back(0.2 * std::sin(10 * y));
      g.v.push_back(5.0 * (1.0 - 0.8 * wall));
      g.pressure.push_back(300.0 * (2.0 - y));
      g.vorticity.push_back(50.0 * std::cos(6.28 * x / s.width_m));
    }
  return s;
}

}  // namespace riser::test
