// Haff's law for a freely cooling 2-D granular gas (MODEL.md 9): T(t) = T0/(1 + t/t0)^2,
// 1/t0 = (1 - e^2) omega0 / 4, omega0 = 2 d n g2 sqrt(pi T0/m), g2 = (1 - 7 nu/16)/(1 - nu)^2.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/diagnostics.hpp"
#include "engine/simulation.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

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
    const double nu_actual = n_density * std::numbers::pi * d * d / 4.0;
    const double g2 = (1.0 - 7.0 * nu_actual / 16.0) / std::pow(1.0 - nu_actual, 2);
    const double t_ke0 = measure_energy_momentum(p).translational_j / static_cast<double>(p.size());
    const double omega0 = 2.0 * d * n_density * g2 * std::sqrt(std::numbers::pi * t_ke0 / m);
    const double t0 = 4.0 / ((1.0 - e * e) * omega0);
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
