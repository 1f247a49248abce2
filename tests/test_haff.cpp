// Haff's law for a freely cooling 2-D granular gas (MODEL.md 9): T(t) = T0/(1 + t/t0)^2,
// 1/t0 = (1 - e^2) omega0 / 4, omega0 = 2 d n g2 sqrt(pi T0/m), g2 = (1 - 7 nu/16)/(1 - nu)^2.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/diagnostics.hpp"
#include "engine/haff.hpp"
#include "engine/simulation.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

TEST(Haff, TimeConstantOfTheGranularGasPreset) {
  // 1,999 disks of 0.5 mm in the preset's 0.0886 m box (nu = 0.0500006) at T0 = 0.5 m^2/s^2,
  // e = 0.9: omega0 = 345.9018 1/s, t0 = 60.863 ms (worked out by hand from MODEL.md 9).
  const double n = 1999.0 / (0.0886 * 0.0886);
  EXPECT_NEAR(haff_time_s(5e-4, n, 0.9, 0.5), 0.06086302290336005, 1e-15);
  EXPECT_NEAR(haff_temperature(0.5, 0.1, 0.06086302290336005), 0.07157553299320162, 1e-15);
  EXPECT_TRUE(std::isinf(haff_time_s(5e-4, n, 1.0, 0.5)));  // elastic: no cooling
  EXPECT_EQ(haff_temperature(0.5, 3.0, haff_time_s(5e-4, n, 1.0, 0.5)), 0.5);
}

TEST(Haff, HomogeneousCoolingFollowsHaffsLawTo3t0) {
  const double d = 5e-4, nu = 0.05, e = 0.9, theta0 = 0.5;
  const int n_target = 2000;
  const double side = std::sqrt(n_target * std::numbers::pi * d * d / 4.0 / nu);
  const double checkpoints[] = {0.5, 1.0, 2.0, 3.0};  // t / t0
  double mean_ratio[4] = {0, 0, 0, 0};
  const int seeds = 3;  // averaging keeps sampling noise (~1/sqrt(N) per run) below 1.5%
  for (int seed = 1; seed <= seeds; ++seed) {
    Scene s = test::periodic_box(side, side);
    test::random_gas(s, nu, theta0);
    s.particle_collision = {e, 0.0, 0.0};
    s.seed = static_cast<std::uint64_t>(seed);
    Simulation sim(s);
    const auto& p = sim.particles();
    const double m = p.mass[0];
    const double n_density = static_cast<double>(p.size()) / (side * side);
    const double t_ke0 = measure_energy_momentum(p).translational_j / static_cast<double>(p.size());
    const double t0 = haff_time_s(d, n_density, e, t_ke0 / m);
    s.dt_s = t0 / 100.0;
    Simulation run(s);
    for (int k = 0; k < 4; ++k) {
      run.run_until(checkpoints[k] * t0);
      const double t = run.time();
      const double t_ke = measure_energy_momentum(run.particles()).translational_j /
                          static_cast<double>(run.particles().size());
      const double haff = t_ke0 / std::pow(1.0 + t / t0, 2);
      mean_ratio[k] += t_ke / haff / seeds;
    }
  }
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(mean_ratio[k], 1.0, 0.05) << "at t = " << checkpoints[k] << " t0";
}

}  // namespace
}  // namespace riser
