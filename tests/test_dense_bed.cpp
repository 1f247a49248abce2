// A dense bed settling under gravity onto a bottom wall (e = 0.9): 10^4 steps finish, with
// no overlap and no energy growth beyond what the explicit force step allows.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/diagnostics.hpp"
#include "engine/simulation.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

TEST(DenseBed, SettlesFor1e4StepsWithoutHangOverlapOrEnergyGrowth) {
  Scene s = test::walled_box(0.008, 0.01);
  RandomPlacement rp;
  rp.area_fraction = 0.55;
  rp.temperature_m2_s2 = 0.05;
  rp.region = std::array<double, 4>{0.0, 0.0, 0.008, 0.003};  // a bed about 6 layers deep
  s.particles.random = rp;
  s.gravity_m_s2 = {0.0, -9.81};
  s.particle_collision = {0.9, 0.28, 0.0};
  s.wall_collision = {0.9, 0.28, 0.0};
  s.dt_s = 1e-4;
  Simulation sim(s);
  const auto& p = sim.particles();
  const std::size_t n = p.size();
  ASSERT_GT(n, 60u);
  const double g = 9.81, m = p.mass[0], d = s.particles.diameter_m;
  auto total_energy = [&] {
    return measure_energy_momentum(p).total_j() + potential_energy(p, s.gravity_m_s2);
  };
  // Kick-then-drift can hand a particle resting on a support up to about (e + e^2/2) m g^2 dt^2
  // per step before the next step takes it back; it never accumulates.
  const double allowance = 2.0 * static_cast<double>(n) * m * g * g * s.dt_s * s.dt_s;
  double e_min = total_energy();
  const double e_start = e_min;
  double worst_overlap = 0.0;
  for (int k = 1; k <= 10000; ++k) {
    sim.step();
    if (k % 50 == 0) {
      const double e = total_energy();
      ASSERT_LE(e, e_min + allowance) << "step " << k;
      e_min = std::min(e_min, e);
      worst_overlap = std::max(worst_overlap, measure_overlap(p, s.domain).max_depth_m);
      ASSERT_EQ(count_outside(p, s.domain, 1e-12), 0);
    }
  }
  EXPECT_LE(worst_overlap, 1e-9 * d);
  EXPECT_LT(total_energy(), e_start);
  // Settled: the mean speed is of the order of one step's gravity kick, not of the start.
  EXPECT_LT(measure_energy_momentum(p).temperature_m2_s2, 1e-4);
  EXPECT_GT(sim.event_counters().collapse_remedies, 0u);
}

}  // namespace
}  // namespace riser
