// The long physics validations (ctest label `long`, `make test-long`): the same claims as
// the fast suite at sizes where statistics are tight and rare events have time to happen.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "engine/diagnostics.hpp"
#include "engine/simulation.hpp"
#include "bed_balance.hpp"
#include "engine/scene_loader.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

TEST(Long, ABedBelowMinimumFluidizationRestsFor2sAndThePressureCarriesItsDrag) {
  // The fast suite's resting bed (tests/test_gas_coupling.cpp) for the 2 s of issue 35.
  Simulation sim(load_scene(std::string(RISER_TEST_DATA_DIR) + "/fluidized-bed.toml",
                            {"gas.inflow_velocity=0.05", "particles.random.region=[0.0, 0.0, 0.01, 0.005]"}));
  while (sim.time() < 2.0) ASSERT_NO_THROW(sim.step()) << "t = " << sim.time();
  const test::BedBalance b = test::bed_balance(sim);
  EXPECT_NEAR(b.pressure_carries_pa / b.drag_pa, 1.0, 0.03);
  EXPECT_LT(b.drag_pa, 0.5 * b.weight_pa);
}

TEST(Long, AGentlyFluidizedBedIsCarriedByTheGas) {
  // The fast suite's fluidized bed at 0.6 m/s, three times minimum fluidization: gentle
  // enough that hardly a bead rests on the distributor, so the pressure drop carries the
  // bed's weight (issue 35: within 3 %; measured 0.2 %). About 4 minutes: a bed so near
  // minimum fluidization keeps its beads in contact (docs/stability.md, "Resting beds").
  Simulation sim(load_scene(std::string(RISER_TEST_DATA_DIR) + "/fluidized-bed.toml", {"gas.inflow_velocity=0.6"}));
  double carried = 0.0, weight = 0.0;
  while (sim.time() < 2.0) {
    ASSERT_NO_THROW(sim.step()) << "t = " << sim.time();
    if (sim.time() > 0.5 && sim.steps() % 20 == 0) {
      const test::BedBalance b = test::bed_balance(sim);
      carried += b.pressure_carries_pa;
      weight += b.weight_pa;
    }
  }
  EXPECT_NEAR(carried / weight, 1.0, 0.03);
}

TEST(Long, HaffsLawWith20000Disks) {
  // Sampling noise ~ 1/sqrt(N) = 0.7 %: the 5 % band of MODEL.md 9 is then a sharp test.
  const double d = 5e-4, nu = 0.05, e = 0.9;
  const double side = std::sqrt(20000 * std::numbers::pi * d * d / 4.0 / nu);
  Scene s = test::periodic_box(side, side);
  test::random_gas(s, nu, 0.5);
  s.particle_collision = {e, 0.0, 0.0};
  Simulation probe(s);
  const auto& p0 = probe.particles();
  const double m = p0.mass[0], n_density = static_cast<double>(p0.size()) / (side * side);
  const double g2 = (1.0 - 7.0 * nu / 16.0) / std::pow(1.0 - nu, 2);
  const double t_ke0 = measure_energy_momentum(p0).translational_j / static_cast<double>(p0.size());
  const double t0 = 4.0 / ((1.0 - e * e) * 2.0 * d * n_density * g2 * std::sqrt(std::numbers::pi * t_ke0 / m));
  s.dt_s = t0 / 50.0;
  Simulation sim(s);
  for (int k = 1; k <= 150; ++k) {
    sim.step();
    const double t = sim.time();
    const double ratio = measure_energy_momentum(sim.particles()).translational_j /
                         static_cast<double>(sim.particles().size()) / (t_ke0 / std::pow(1 + t / t0, 2));
    ASSERT_NEAR(ratio, 1.0, 0.05) << "t / t0 = " << t / t0;
  }
}

TEST(Long, ElasticBoxKeepsEnergyOver1e6Collisions) {
  Scene s = test::walled_box(0.03, 0.03);
  test::random_gas(s, 0.3, 0.5);
  s.particle_collision = s.wall_collision = {1.0, 0.0, 0.0};
  s.dt_s = 1e-3;
  Simulation sim(s);
  const double e0 = measure_energy_momentum(sim.particles()).total_j();
  while (sim.event_counters().collisions_pp + sim.event_counters().collisions_pw < 1000000) sim.step();
  EXPECT_NEAR(measure_energy_momentum(sim.particles()).total_j() / e0, 1.0, 1e-12);
}

TEST(Long, LargeDenseBedSettles) {
  Scene s = test::walled_box(0.02, 0.03);
  RandomPlacement rp;
  rp.area_fraction = 0.55;
  rp.temperature_m2_s2 = 0.1;
  rp.region = std::array<double, 4>{0.0, 0.0, 0.02, 0.01};
  s.particles.random = rp;
  s.gravity_m_s2 = {0.0, -9.81};
  s.particle_collision = s.wall_collision = {0.9, 0.28, 0.0};
  s.dt_s = 1e-4;
  Simulation sim(s);
  const double d = s.particles.diameter_m;
  ASSERT_GT(sim.particles().size(), 500u);
  for (int k = 1; k <= 10000; ++k) {
    sim.step();
    if (k % 500 == 0) {
      ASSERT_LE(measure_overlap(sim.particles(), s.domain).max_depth_m, 1e-9 * d) << k;
      ASSERT_EQ(count_outside(sim.particles(), s.domain, 1e-12), 0) << k;
    }
  }
  EXPECT_LT(measure_energy_momentum(sim.particles()).temperature_m2_s2, 1e-4);
}

TEST(Long, HundredThousandParticlesStayApart) {
  Scene s = test::periodic_box(0.2, 0.2);
  RandomPlacement rp;
  rp.count = 100000;
  rp.temperature_m2_s2 = 0.5;
  s.particles.random = rp;
  s.particle_collision = {0.9, 0.28, 0.0};
  s.dt_s = 2e-4;
  Simulation sim(s);
  for (int k = 0; k < 20; ++k) sim.step();
  EXPECT_GT(sim.event_counters().collisions_pp, 200000u);
  EXPECT_LE(measure_overlap(sim.particles(), s.domain).max_depth_m, 1e-9 * s.particles.diameter_m);
}

}  // namespace
}  // namespace riser
