// A ball dropped on a wall: successive bounce heights shrink by e^2 (MODEL.md 9).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/diagnostics.hpp"
#include "engine/simulation.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

std::vector<double> apex_heights(double e, double dt) {
  Scene s = test::walled_box(0.01, 0.2);
  s.particles.list.push_back({0.005, 0.1, 0.0, 0.0, 0.0});
  s.gravity_m_s2 = {0.0, -9.81};
  s.wall_collision = {e, 0.0, 0.0};
  s.dt_s = dt;
  Simulation sim(s);
  std::vector<double> apex;
  double prev_vy = 0.0, best = 0.0;
  const double r = 0.5 * s.particles.diameter_m;
  while (sim.time() < 1.2 && apex.size() < 6) {
    sim.step();
    const double vy = sim.particles().vy[0], y = sim.particles().y[0] - r;
    if (prev_vy < 0.0 && vy > 0.0) best = 0.0;  // bounced: a new flight starts
    best = std::max(best, y);
    if (prev_vy > 0.0 && vy <= 0.0) apex.push_back(best);
    prev_vy = vy;
  }
  return apex;
}

TEST(BouncingBall, HeightsFallByRestitutionSquared) {
  const double dt = 1e-5, h0 = 0.1 - 2.5e-4;
  for (double e : {0.5, 0.8, 0.9}) {
    const auto apex = apex_heights(e, dt);
    ASSERT_GE(apex.size(), 3u) << e;
    // The explicit force step shifts each apex by at most about v dt (v <= sqrt(2 g h0)),
    // plus the apex sampling at step ends, another v_apex dt ~ g dt^2.
    const double tol = 3.0 * std::sqrt(2 * 9.81 * h0) * dt;
    double expected = h0;
    for (std::size_t k = 0; k < apex.size(); ++k) {
      expected *= e * e;
      EXPECT_NEAR(apex[k], expected, tol) << "e = " << e << ", bounce " << k + 1;
    }
  }
}

TEST(BouncingBall, TheFallReadingMeasuresFromTheFloorAlongGravity) {
  // By hand: a 0.5 mm glass bead (m = 2620 pi d^3 / 6 = 1.7148e-7 kg) at x = 3 mm,
  // y = 50 mm, moving at (1, -2) m/s with no spin: 1/2 m v^2 = 4.2870e-7 J, and
  // m g (h - r) = m 9.81 (0.05 - 0.00025) = 8.3691e-8 J.
  ParticleArrays p;
  p.add(0, 0.003, 0.05, 1.0, -2.0, 0.0, 5e-4, 2620.0);
  const Domain box = test::walled_box(0.01, 0.2).domain;
  const double m = 2620.0 * 3.14159265358979 * 1.25e-10 / 6.0;
  FallReading down = read_fall(p, {0.0, -9.81}, box);
  EXPECT_NEAR(down.height_m, 0.05, 1e-15);
  EXPECT_NEAR(down.energy_above_floor_j, 0.5 * m * 5.0 + m * 9.81 * (0.05 - 2.5e-4), 1e-18);
  EXPECT_NEAR(down.energy_above_floor_j, 4.2870e-7 + 8.3691e-8, 1e-11);
  // Gravity towards +x: the floor is the right side, 7 mm away.
  const FallReading right = read_fall(p, {9.81, 0.0}, box);
  EXPECT_NEAR(right.height_m, 0.007, 1e-15);
  EXPECT_NEAR(right.energy_above_floor_j, 0.5 * m * 5.0 + m * 9.81 * (0.007 - 2.5e-4), 1e-18);
  // At rest on the floor nothing is left to lose; without gravity nothing is read.
  p.y[0] = 2.5e-4;
  p.vx[0] = p.vy[0] = 0.0;
  EXPECT_NEAR(read_fall(p, {0.0, -9.81}, box).energy_above_floor_j, 0.0, 1e-22);
  EXPECT_EQ(read_fall(p, {0.0, 0.0}, box).energy_above_floor_j, 0.0);
}

TEST(BouncingBall, ErrorShrinksWithTheStep) {
  // First-order in dt: ten times smaller dt, about ten times smaller error.
  const double h0 = 0.1 - 2.5e-4, e = 0.8;
  auto error = [&](double dt) {
    const auto apex = apex_heights(e, dt);
    return std::abs(apex.at(1) - h0 * std::pow(e, 4));
  };
  const double coarse = error(1e-4), fine = error(1e-5);
  EXPECT_LT(fine, coarse / 4.0);
}

}  // namespace
}  // namespace riser
