// The gas phase inside a run: stages, one-way settling against Eq. 1, and two-way coupling.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/particle_forces.hpp"
#include "engine/run_recorder.hpp"
#include "engine/simulation.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

Scene settling_scene(bool two_way) {
  // A tall closed box of still air; one 0.5 mm glass bead released at rest near the top.
  Scene s = test::walled_box(0.02, 10.0);
  s.particles.list.push_back({0.01, 9.9, 0.0, 0.0, 0.0});
  s.gravity_m_s2 = {0.0, -9.81};
  s.dt_s = 1e-4;
  s.gas.enabled = true;
  s.gas.cells_x = 2;
  s.gas.cells_y = 100;
  s.forces.two_way = two_way;
  return s;
}

TEST(GasCoupling, SceneWithoutGasHasNoGasStages) {
  Scene s = test::walled_box(0.01, 0.01);
  test::random_gas(s, 0.1, 0.1);
  Simulation sim(s);
  EXPECT_EQ(sim.gas(), nullptr);
  for (const auto& name : sim.profile().names()) {
    EXPECT_NE(name, "gas_solve");
    EXPECT_NE(name, "void_fraction");
  }
}

TEST(GasCoupling, SettlingParticleReachesTerminalVelocityAndFollowsEq1) {
  Simulation sim(settling_scene(false));
  ASSERT_NE(sim.gas(), nullptr);
  const GasState air{sim.scene().gas.properties.density(), sim.scene().gas.properties.viscosity_pa_s};
  const double d = 5e-4, rho_p = 2620.0, g = 9.81;
  const double m = rho_p * std::numbers::pi * d * d * d / 6.0;
  const double vt = terminal_velocity(d, rho_p, g, air);
  // Eq. 1 in still gas, m dv/dt = -m g + F_drag(-v), by RK4 with a fine step.
  auto accel = [&](double v) { return -g + drag_force({0.0, -v}, 1.0, d, air).y / m; };
  double v_ode = 0.0;
  const double h = 1e-5;
  double t_ode = 0.0;
  double worst = 0.0;
  while (sim.time() < 2.5) {
    sim.step();
    while (t_ode < sim.time() - 1e-12) {
      const double k1 = accel(v_ode), k2 = accel(v_ode + 0.5 * h * k1), k3 = accel(v_ode + 0.5 * h * k2),
                   k4 = accel(v_ode + h * k3);
      v_ode += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      t_ode += h;
    }
    worst = std::max(worst, std::abs(sim.particles().vy[0] - v_ode));
  }
  // The explicit force step is first order: its error is about g dt, far below 0.5 % of v_t.
  EXPECT_LT(worst, 2.0 * g * sim.scene().dt_s + 1e-3 * vt);
  EXPECT_NEAR(-sim.particles().vy[0], vt, 0.005 * vt);
  EXPECT_NEAR(vt, 3.58, 0.02);
  for (const char* stage : {"void_fraction", "gas_solve", "gas_forces", "external_forces", "free_flight"}) {
    bool found = false;
    for (const auto& name : sim.profile().names()) found = found || name == stage;
    EXPECT_TRUE(found) << stage;
  }
  // One-way coupling: no reaction to return.
  for (const auto& name : sim.profile().names()) EXPECT_NE(name, "gas_sources");
}

TEST(GasCoupling, TwoWayCouplingHandsTheParticlesMomentumToTheGas) {
  // Without gravity, a cloud of particles moving sideways through still gas in a periodic
  // box: drag slows them and the gas picks up what they lose.
  Scene s = test::periodic_box(0.02, 0.02);
  RandomPlacement rp;
  rp.area_fraction = 0.05;
  rp.mean_velocity = {1.0, 0.0};
  s.particles.random = rp;
  s.dt_s = 1e-4;
  s.gas.enabled = true;
  s.gas.cells_x = 4;
  s.gas.cells_y = 4;
  Simulation sim(s);
  const double depth = s.particles.diameter_m;
  auto momenta = [&] {
    double particles = 0.0;
    for (std::size_t i = 0; i < sim.particles().size(); ++i) particles += sim.particles().mass[i] * sim.particles().vx[i];
    const GasSolver& gas = *sim.gas();
    double gas_momentum = 0.0;
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i)
        gas_momentum += 0.5 * (gas.void_fraction()(i - 1, j) * gas.density()(i - 1, j) +
                               gas.void_fraction()(i, j) * gas.density()(i, j)) *
                        gas.u()(i, j) * gas.dx() * gas.dy() * depth;
    return std::pair{particles, gas_momentum};
  };
  const auto [p0, g0] = momenta();
  for (int k = 0; k < 200; ++k) sim.step();
  const auto [p1, g1] = momenta();
  EXPECT_LT(p1, p0);                        // the particles slowed down
  EXPECT_GT(g1, g0);                        // the gas sped up
  // Collisions conserve momentum and the periodic gas loses none to walls: the total is kept
  // up to the one-step lag of the explicit coupling (the last step's reaction is pending).
  const double lag = std::abs(p1 - p0) / 200.0 * 2.0;
  EXPECT_NEAR(p1 + g1, p0 + g0, lag + 1e-3 * std::abs(p1 - p0));
}

TEST(GasCoupling, HydrostaticColumnReadsRhoGDeltaH) {
  // A closed box of air at rest under gravity: the section reading is the hydrostatic head.
  Scene s = test::walled_box(0.02, 0.2);
  s.gravity_m_s2 = {0.0, -9.81};
  s.particles.list.push_back({0.01, 0.19, 0.0, 0.0, 0.0});
  s.dt_s = 1e-4;
  s.gas.enabled = true;
  s.gas.cells_x = 4;
  s.gas.cells_y = 40;
  s.forces.two_way = false;
  Simulation sim(s);
  for (int k = 0; k < 200; ++k) sim.step();
  const SectionReading r = read_section(*sim.gas(), 0.05, 0.15);
  const double rho = s.gas.properties.density();
  EXPECT_NEAR(r.pressure_drop_pa, rho * 9.81 * 0.1, 0.01 * rho * 9.81 * 0.1);
  EXPECT_NEAR(r.solids_fraction, 0.0, 1e-15);  // the bead is above the section
}

// A dilute suspension held in the riser gas (MODEL.md 9): inflow just below the terminal
// velocity keeps 150 beads floating in a 0.02 x 0.3 m column. Once steady, the pressure drop
// over the column minus that of the same gas without particles (head and wall friction)
// equals the weight of the solids per unit slab area. The model's -eps grad p in Eq. 10,
// with no pressure-gradient force in Eq. 1, makes it weight / eps: under 0.2 % here.
Scene suspension(std::uint64_t count) {
  Scene s = test::walled_box(0.02, 0.3);
  s.domain.sides[static_cast<int>(Side::bottom)] = BoundaryKind::inflow;
  s.domain.sides[static_cast<int>(Side::top)] = BoundaryKind::outflow;
  RandomPlacement rp;
  rp.count = count;
  rp.temperature_m2_s2 = 0.01;
  s.particles.random = rp;
  s.seed = 3;
  s.gravity_m_s2 = {0.0, -9.81};
  s.particle_collision = s.wall_collision = {0.94, 0.28, 0.0};
  s.dt_s = 1e-4;
  s.gas.enabled = true;
  s.gas.inflow_velocity_m_s = 3.3;
  s.gas.cells_x = 4;
  s.gas.cells_y = 60;
  return s;
}

double mean_column_pressure_drop(Simulation& sim, double& mean_weight_pa) {
  const double area = sim.scene().domain.width * sim.scene().particles.diameter_m;
  double dp = 0.0, weight = 0.0;
  int samples = 0;
  while (sim.time() < 1.5) {
    sim.step();
    if (sim.time() >= 0.5 && sim.steps() % 20 == 0) {
      dp += read_section(*sim.gas(), 0.0, sim.scene().domain.height).pressure_drop_pa;
      for (double m : sim.particles().mass) weight += m * 9.81 / area;
      ++samples;
    }
  }
  mean_weight_pa = weight / samples;
  return dp / samples;
}

TEST(GasCoupling, SuspensionPressureDropEqualsTheWeightOfTheSolids) {
  Simulation with(suspension(150)), without(suspension(1));
  double weight = 0.0, weight_one = 0.0;
  const double dp = mean_column_pressure_drop(with, weight);
  const double dp_gas = mean_column_pressure_drop(without, weight_one);
  ASSERT_EQ(with.particles_removed(), 0u);  // the suspension stayed in the column
  EXPECT_NEAR((dp - dp_gas) / (weight - weight_one), 1.0, 0.03);
}

TEST(GasCoupling, LateralProfileReadsTheCellsAtAHeight) {
  GasGridSpec g;
  g.nx = 4;
  g.ny = 10;
  g.width_m = 0.04;
  g.height_m = 0.1;
  GasSolver gas(g, GasProperties{}, GasSolverSettings{});
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 4; ++i) gas.void_fraction_next()(i, j) = 1.0 - 0.01 * (i + 1) - 0.001 * j;
  gas.initialize({0.0, 0.0});
  // At a row of cell centres (y = 0.035: row 3) exactly that row; halfway to the next, the mean.
  auto at = lateral_profile(gas, 0.035);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(at[i], 0.01 * (i + 1) + 0.003, 1e-14);
  at = lateral_profile(gas, 0.040);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(at[i], 0.01 * (i + 1) + 0.0035, 1e-14);
}

TEST(GasCoupling, SpinningParticleInStillGasSpinsDownAsEq8) {
  // Creeping range (Re_omega = 0.25): omega(t) = omega0 exp(-pi mu d^3 t / I).
  Scene s = test::walled_box(0.02, 0.02);
  s.particles.list.push_back({0.01, 0.01, 0.0, 0.0, 50.0});
  s.dt_s = 1e-3;
  s.gas.enabled = true;
  s.gas.cells_x = s.gas.cells_y = 4;
  s.forces.fluid_torque = true;
  Simulation sim(s);
  EXPECT_TRUE(sim.driver().settings().spin);  // torque makes spins live without friction
  const double d = 5e-4, mu = s.gas.properties.viscosity_pa_s;
  const double inertia = sim.particles().inertia[0];
  const double rate = std::numbers::pi * mu * d * d * d / inertia;
  while (sim.time() < 1.0 / rate) sim.step();
  const double exact = 50.0 * std::exp(-rate * sim.time());
  // Explicit Euler: relative error about rate dt / 2 per e-folding.
  EXPECT_NEAR(sim.particles().omega[0] / exact, 1.0, rate * s.dt_s);
}

TEST(GasCoupling, MagnusLiftPushesAFallingSpinningParticleSideways) {
  // Falling through still air, the slip w = u - v points up; with counter-clockwise spin
  // Eq. 6 pushes along w x omega: +x. Clockwise: -x. Without the toggle: straight down.
  auto drift = [](double omega, bool magnus) {
    Scene s = settling_scene(false);
    s.particles.list[0].omega = omega;
    s.forces.magnus_lift = magnus;
    Simulation sim(s);
    while (sim.time() < 0.2) sim.step();
    return sim.particles().vx[0];
  };
  EXPECT_GT(drift(2000.0, true), 1e-4);
  EXPECT_LT(drift(-2000.0, true), -1e-4);
  EXPECT_LT(std::abs(drift(2000.0, false)), 1e-9);  // round-off of the still gas only
}

}  // namespace
}  // namespace riser
