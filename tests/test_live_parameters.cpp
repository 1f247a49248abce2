// Simulation::set_live_parameters, judged by what the engine then does (the app's controls
// and the LiveRunner only carry these values): the collisions take the new e and mu, the
// gas inlet the new velocity and the feed the velocity that follows from it, and the gas
// forces switch the lift and torque terms.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "engine/particle_forces.hpp"
#include "engine/scene_loader.hpp"
#include "engine/simulation.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

// Equal beads of 0.5 mm in a 1 cm box without gravity: each pair below meets once.
Scene two_beads(std::vector<InitialParticle> list) {
  Scene s = test::walled_box(0.01, 0.01);
  s.particles.list = std::move(list);
  s.particle_collision = s.wall_collision = {1.0, 0.0, 0.0};
  return s;
}

TEST(LiveParameters, AHeadOnPairTakesTheNewRestitution) {
  // Closing at 0.2 m/s, 0.5 mm apart: they meet at 2.5 ms and leave at e x 0.1 m/s each.
  Simulation sim(two_beads({{0.0045, 0.005, 0.1, 0.0, 0.0}, {0.0055, 0.005, -0.1, 0.0, 0.0}}));
  Simulation::LiveParameters p = sim.live_parameters();
  p.particle.e = 0.5;
  sim.set_live_parameters(p);
  for (int k = 0; k < 5; ++k) sim.step();
  ASSERT_EQ(sim.event_counters().collisions_pp, 1u);
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_NEAR(sim.particles().vx[i], (sim.particles().id[i] == 0 ? -1.0 : 1.0) * 0.05, 1e-12);
}

TEST(LiveParameters, FrictionSwitchedOnSpinsAnObliquePair) {
  // An off-centre hit (the centres 0.2 mm apart across the path): without friction neither
  // bead spins; with mu = 0.3 set live both do, and the pair's angular momentum about its
  // contact point stays what it was (MODEL.md 2: the impulses are equal and opposite).
  const std::vector<InitialParticle> beads{{0.0040, 0.0050, 0.2, 0.0, 0.0}, {0.0050, 0.0052, 0.0, 0.0, 0.0}};
  Simulation smooth(two_beads(beads));
  for (int k = 0; k < 5; ++k) smooth.step();
  ASSERT_EQ(smooth.event_counters().collisions_pp, 1u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(smooth.particles().omega[i], 0.0);
  Simulation rough(two_beads(beads));
  Simulation::LiveParameters p = rough.live_parameters();
  p.particle.mu = 0.3;
  rough.set_live_parameters(p);
  for (int k = 0; k < 5; ++k) rough.step();
  ASSERT_EQ(rough.event_counters().collisions_pp, 1u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_GT(std::abs(rough.particles().omega[i]), 1.0) << "bead " << i;
  // Both spin the same way (each is rubbed in the opposite direction on the opposite side).
  EXPECT_GT(rough.particles().omega[0] * rough.particles().omega[1], 0.0);
}

TEST(LiveParameters, AWallTakesItsNewRestitution) {
  // 0.25 mm from the left wall at 0.1 m/s: it bounces at 2.5 ms and leaves at e_wall x 0.1.
  Simulation sim(two_beads({{0.0005, 0.005, -0.1, 0.0, 0.0}}));
  Simulation::LiveParameters p = sim.live_parameters();
  p.wall.e = 0.6;
  sim.set_live_parameters(p);
  for (int k = 0; k < 5; ++k) sim.step();
  ASSERT_EQ(sim.event_counters().collisions_pw, 1u);
  EXPECT_NEAR(sim.particles().vx[0], 0.06, 1e-12);
}

Scene mini_riser() {
  return load_scene(std::filesystem::path(RISER_TEST_DATA_DIR) / "mini-riser.toml", {"feed.mass_flux=25"});
}

TEST(LiveParameters, TheGasInletAndTheFeedFollowTheNewGasVelocity) {
  Simulation sim(mini_riser());
  sim.step();
  Simulation::LiveParameters p = sim.live_parameters();
  p.gas_velocity_m_s = 7.5;
  sim.set_live_parameters(p);
  for (int k = 0; k < 10; ++k) sim.step();
  // The superficial velocity through the inlet face, eps v summed across it.
  const GasSolver& gas = *sim.gas();
  double superficial = 0.0;
  for (int i = 0; i < gas.grid().nx; ++i) superficial += gas.void_fraction()(i, 0) * gas.v()(i, 0) / gas.grid().nx;
  EXPECT_NEAR(superficial, 7.5, 1e-9);
  // Beads fed start at u_gas - u_t of the new gas velocity (MODEL.md 7): seen at the end
  // of the step that feeds them, before any force has acted on them.
  const Scene& s = sim.scene();
  const GasState air{s.gas.properties.density(), s.gas.properties.viscosity_pa_s};
  const double start = 7.5 - terminal_velocity(s.particles.diameter_m, s.particles.density_kg_m3, 9.81, air);
  int fed = 0;
  for (int k = 0; k < 100 && fed == 0; ++k) {
    std::uint64_t next_id = 0;
    for (std::uint64_t id : sim.particles().id) next_id = std::max(next_id, id + 1);
    sim.step();
    const ParticleArrays& q = sim.particles();
    for (std::size_t i = 0; i < q.size(); ++i)
      if (q.id[i] >= next_id) {
        EXPECT_EQ(q.vy[i], start) << "bead " << q.id[i];
        ++fed;
      }
  }
  EXPECT_GT(fed, 0) << "no bead fed in 100 steps";
}

// One step of the mini riser from the same state, with and without a force switched on
// live: the largest change it makes to a particle's velocity and spin.
struct SwitchEffect {
  double velocity_m_s = 0.0, spin_rad_s = 0.0;
};
SwitchEffect effect_of(bool Simulation::LiveParameters::*flag) {
  Scene scene = mini_riser();
  scene.engine.threads = 1;
  Simulation off(scene), on(scene);
  for (int k = 0; k < 20; ++k) {
    off.step();
    on.step();
  }
  if (flag != nullptr) {
    Simulation::LiveParameters p = on.live_parameters();
    EXPECT_FALSE(p.*flag);
    p.*flag = true;
    on.set_live_parameters(p);
    EXPECT_TRUE(on.live_parameters().*flag);
  }
  off.step();
  on.step();
  SwitchEffect e;
  const ParticleArrays &a = off.particles(), &b = on.particles();
  EXPECT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    e.velocity_m_s = std::max(e.velocity_m_s, std::hypot(a.vx[i] - b.vx[i], a.vy[i] - b.vy[i]));
    e.spin_rad_s = std::max(e.spin_rad_s, std::abs(a.omega[i] - b.omega[i]));
  }
  return e;
}

TEST(LiveParameters, LiftAndTorqueSwitchedOnActOnTheNextStep) {
  // Without a switch the two runs are the same bit for bit; each switch changes the step: shear lift and Magnus the velocities, the
  // fluid torque the spins.
  const SwitchEffect none = effect_of(nullptr);
  EXPECT_EQ(none.velocity_m_s, 0.0);
  EXPECT_EQ(none.spin_rad_s, 0.0);
  const SwitchEffect shear = effect_of(&Simulation::LiveParameters::shear_lift);
  EXPECT_GT(shear.velocity_m_s, 1e-9);
  const SwitchEffect magnus = effect_of(&Simulation::LiveParameters::magnus_lift);
  EXPECT_GT(magnus.velocity_m_s, 1e-9);
  const SwitchEffect torque = effect_of(&Simulation::LiveParameters::fluid_torque);
  EXPECT_GT(torque.spin_rad_s, 1e-9);
}

}  // namespace
}  // namespace riser
