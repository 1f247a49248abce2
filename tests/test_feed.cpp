// Particle feed at the inlet (MODEL.md 7): the rate, the mass balance and the placement.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/diagnostics.hpp"
#include "engine/simulation.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

Scene fed_riser(double mass_flux) {
  Scene s = test::walled_box(0.02, 0.1);
  s.domain.sides[static_cast<int>(Side::bottom)] = BoundaryKind::inflow;
  s.domain.sides[static_cast<int>(Side::top)] = BoundaryKind::outflow;
  s.gravity_m_s2 = {0.0, -9.81};
  s.particle_collision = s.wall_collision = {0.94, 0.28, 0.0};
  s.dt_s = 1e-4;
  s.gas.enabled = true;
  s.gas.inflow_velocity_m_s = 5.0;
  s.gas.cells_x = 4;
  s.gas.cells_y = 20;
  s.feed.mass_flux_kg_m2_s = mass_flux;
  return s;
}

TEST(Feed, RateIsGsWDOverMAndTheRemainderIsCarried) {
  // MODEL.md 7: 25 kg/m^2 s through W = 0.02 m and D = d_p: 1458 particles per second,
  // 0.1458 per step; after n steps exactly floor(0.1458 n) have been fed.
  Simulation sim(fed_riser(25.0));
  const double m = sphere_mass(5e-4, 2620.0);
  const double rate = 25.0 * 0.02 * 5e-4 / m;
  EXPECT_NEAR(sim.feed_rate_per_s(), rate, 1e-9 * rate);
  for (int k = 1; k <= 2000; ++k) {
    sim.step();
    ASSERT_EQ(sim.particles_fed(), static_cast<std::uint64_t>(std::floor(rate * sim.time() + 1e-9))) << k;
  }
}

TEST(Feed, PaperRateAndDefaultVelocity) {
  // MODEL.md 7: W = 0.08 m gives about 5,832 per second; fed particles start at
  // u_gas - u_t = 5 - 3.58 m/s.
  Scene s = fed_riser(25.0);
  s.domain.width = 0.08;
  s.gas.cells_x = 16;
  Simulation sim(s);
  EXPECT_NEAR(sim.feed_rate_per_s(), 5832.0, 1.0);
  for (int k = 0; k < 20; ++k) sim.step();
  ASSERT_GT(sim.particles().size(), 0u);
  // Each fed particle has had at most 20 steps of gravity and drag since.
  EXPECT_NEAR(sim.particles().vy[0], 5.0 - 3.58, 0.05);
}

TEST(Feed, MassBalanceClosesExactlyAndNobodyOverlaps) {
  Simulation sim(fed_riser(200.0));  // dense enough that placements contend for room
  const double d = 5e-4;
  for (int k = 1; k <= 3000; ++k) {
    sim.step();
    ASSERT_EQ(sim.particles().size(), sim.particles_fed() - sim.particles_removed()) << k;
    if (k % 10 == 0) {
      ASSERT_LE(measure_overlap(sim.particles(), sim.scene().domain).max_depth_m, 1e-9 * d) << k;
      ASSERT_EQ(count_outside(sim.particles(), sim.scene().domain, 1e-12), 0) << k;
    }
  }
  EXPECT_GT(sim.particles_fed(), 3000u);
  EXPECT_GT(sim.particles_removed(), 0u);  // the flow carries them out at the top
  // Ids are never reused.
  std::vector<std::uint64_t> ids(sim.particles().id);
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end());
}

}  // namespace
}  // namespace riser
