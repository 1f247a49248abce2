// The gas phase inside a run: stages, one-way settling against Eq. 1, and two-way coupling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "engine/particle_forces.hpp"
#include "engine/run_recorder.hpp"
#include "engine/simulation.hpp"
#include <fmt/format.h>

#include "bed_balance.hpp"
#include "engine/scene_loader.hpp"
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
  for (const char* stage : {"void_fraction", "gas_solve", "gas_forces", "drag_update", "external_forces", "free_flight"}) {
    bool found = false;
    for (const auto& name : sim.profile().names()) found = found || name == stage;
    EXPECT_TRUE(found) << stage;
  }
  // One-way coupling: no reaction to return.
  for (const auto& name : sim.profile().names()) EXPECT_NE(name, "gas_sources");
}

// The momentum of the gas on its u faces and of the particles along x, in a periodic box
// (no walls to take any): kg m/s.
std::pair<double, double> momenta_x(const Simulation& sim) {
  double particles = 0.0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) particles += sim.particles().mass[i] * sim.particles().vx[i];
  const GasSolver& gas = *sim.gas();
  const double depth = sim.scene().particles.diameter_m;
  double gas_momentum = 0.0;
  for (int j = 0; j < gas.grid().ny; ++j)
    for (int i = 0; i < gas.grid().nx; ++i)
      gas_momentum += 0.5 * (gas.void_fraction()(i - 1, j) * gas.density()(i - 1, j) +
                             gas.void_fraction()(i, j) * gas.density()(i, j)) *
                      gas.u()(i, j) * gas.dx() * gas.dy() * depth;
  return {particles, gas_momentum};
}

// A periodic box of 2 x 2 gas cells, each `columns` lattice columns by `rows` rows of a
// triangular packing at the given area fraction, every cell holding the same particles in
// the same places, all moving sideways at 1 m/s through still gas: gas and particles stay
// uniform (no pressure gradient, no collision), so their slip obeys the two-phase
// relaxation ds/dt = -k(s) (1/m + n/(eps rho)) s exactly, n the particles per unit volume of
// the slab (MODEL.md 1), and the two momenta add up to a constant.
Scene lattice_scene(double dt, double area_fraction, int columns, int rows) {
  const double d = 5e-4, r = 0.5 * d;
  const double a = r * std::sqrt(2.0 * std::numbers::pi / (std::sqrt(3.0) * area_fraction));  // spacing
  const double row = a * std::sqrt(3.0) / 2.0;
  const int cells = 2;
  Scene s = test::periodic_box(cells * columns * a, cells * rows * row);
  for (int j = 0; j < cells * rows; ++j)
    for (int i = 0; i < cells * columns; ++i)
      s.particles.list.push_back({(i + 0.5 * (j % 2) + 0.25) * a, (j + 0.5) * row, 1.0, 0.0, 0.0});
  s.dt_s = dt;
  s.gas.enabled = true;
  s.gas.cells_x = s.gas.cells_y = cells;
  return s;
}

TEST(GasCoupling, TwoWayCouplingHandsTheParticlesMomentumToTheGasExactly) {
  // Drag slows the particles and the gas picks up exactly what they lose, every step: the
  // drag is implicit in both new velocities, with nothing left pending between steps.
  Simulation sim(lattice_scene(1e-4, 0.05, 3, 4));
  const auto [p0, g0] = momenta_x(sim);
  for (int k = 0; k < 200; ++k) {
    sim.step();
    const auto [p, g] = momenta_x(sim);
    // Round-off of sums over a hundred particles and a few faces, step after step.
    ASSERT_NEAR(p + g, p0 + g0, 1e-12 * std::abs(p0)) << "step " << k;
  }
  const auto [p1, g1] = momenta_x(sim);
  EXPECT_LT(p1, 0.99 * p0);  // the particles slowed down
  EXPECT_GT(g1, 0.01 * p0);  // the gas sped up
}

TEST(GasCoupling, APackedCellRelaxesToTheCommonVelocityAtTheAnalyticRateWithoutOvershoot) {
  for (const double dt : {5e-8, 1e-5, 1e-4, 1e-3}) {
    SCOPED_TRACE(dt);
    Simulation sim(lattice_scene(dt, 0.8, 10, 12));
    const Scene& s = sim.scene();
    const GasSolver& gas = *sim.gas();
    const double eps = gas.void_fraction()(0, 0);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)  // area fraction 0.8 in every cell
        ASSERT_NEAR(gas.void_fraction()(i, j), void_fraction_3d(0.2, PorosityModel::hoomans3d), 1e-12);
    const double d = s.particles.diameter_m, m = sim.particles().mass[0];
    const GasState air{s.gas.properties.density(), s.gas.properties.viscosity_pa_s};
    const double n = static_cast<double>(sim.particles().size()) / (s.domain.width * s.domain.height * d);
    const double rho_eps = air.density_kg_m3 * eps;
    auto rate = [&](double slip) {  // ds/dt / s
      const double k = slip > 0.0 ? drag_per_slip(slip, eps, voidage_function(eps), d, air)
                                  : stokes_drag_per_slip(eps, voidage_function(eps), d, air);
      return k * (1.0 / m + n / rho_eps);
    };
    const double v0 = 1.0, common = n * m * v0 / (n * m + rho_eps);  // momentum shared
    auto mean_slip = [&] {
      double v = 0.0;
      for (double vx : sim.particles().vx) v += vx;
      v /= static_cast<double>(sim.particles().size());
      double u = 0.0;
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) u += 0.25 * gas.u()(i, j);
      return std::pair{v - u, u};
    };
    const auto [p0, g0] = momenta_x(sim);
    // The analytic slip, ds/dt = -rate(s) s, by RK4 in steps far below 1 / rate.
    double exact = v0;
    const double h = 0.01 / rate(v0);
    double t_exact = 0.0;
    double slip = v0;
    const double resolved = dt * rate(v0);  // the step over the relaxation time
    const bool follows = resolved < 0.05;
    // A resolved run for five relaxation times; an unresolved one until the slowest rate,
    // Stokes's at zero slip, has brought the slip below 1e-7 of its start.
    const int steps = follows ? static_cast<int>(std::ceil(5.0 / resolved))
                              : static_cast<int>(std::ceil(16.0 / std::log1p(dt * rate(0.0))));
    for (int k = 0; k < steps; ++k) {
      sim.step();
      while (t_exact < sim.time() - 1e-15) {
        const double step = std::min(h, sim.time() - t_exact);
        auto f = [&](double x) { return -rate(x) * x; };
        const double k1 = f(exact), k2 = f(exact + 0.5 * step * k1), k3 = f(exact + 0.5 * step * k2),
                     k4 = f(exact + step * k3);
        exact += step / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
        t_exact += step;
      }
      const auto [now, gas_u] = mean_slip();
      const auto [p, g] = momenta_x(sim);
      ASSERT_NEAR(p + g, p0 + g0, 1e-12 * std::abs(p0)) << "step " << k;
      // Never past the common velocity, never back: the slip keeps its sign and shrinks.
      ASSERT_GE(now, -1e-12) << "overshoot at step " << k;
      ASSERT_LE(now, slip + 1e-12) << "the slip grew at step " << k;
      slip = now;
      if (follows) {
        // A resolved relaxation follows the analytic one to first order in dt: the
        // implicit step's error is at most about half the step over the relaxation time.
        ASSERT_NEAR(now, exact, 0.5 * resolved * v0) << "step " << k;
      } else {
        // An unresolved one is at least as far along as one implicit step per step at the
        // slowest rate the drag can have, Stokes's at zero slip.
        ASSERT_LE(now, v0 * std::pow(1.0 + dt * rate(0.0), -(k + 1)) + 1e-12) << "step " << k;
      }
    }
    // At the end both move at the velocity the momentum they share gives them.
    if (!follows) {
      const auto [final_slip, gas_u] = mean_slip();
      EXPECT_NEAR(final_slip, 0.0, 1e-6 * v0);
      EXPECT_NEAR(gas_u, common, 1e-6 * v0);
    }
  }
}

// tests/data/fluidized-bed.toml: a bed placed at area fraction 0.6 (0.8 once settled, eps
// 0.4), 2 cm deep, in a 1 cm wide column of free-slip walls. At 1 m/s, above minimum
// fluidization (about 0.2 m/s with Eq. 2 at eps 0.4), the bed lifts and bubbles and the
// gas carries all its weight; at 0.05 m/s it rests on the distributor, which carries the
// part of the weight the drag does not. A resting bed is the hard-sphere engine's costly
// state (docs/stability.md, "Resting beds"): it rests 5 mm (ten layers) deep.
Scene fluidized_bed(double superficial_m_s, double depth_m = 0.02) {
  return load_scene(std::string(RISER_TEST_DATA_DIR) + "/fluidized-bed.toml",
                    {fmt::format("gas.inflow_velocity={}", superficial_m_s),
                     fmt::format("particles.random.region=[0.0, 0.0, 0.01, {}]", depth_m)});
}

TEST(GasCoupling, AFluidizedBedIsCarriedByTheGasWithoutADiagnosticStop) {
  // At 1 m/s, five times minimum fluidization, the bed bubbles for 2 s without a stop.
  // Averaged over 1.5 s the pressure field carries exactly the drag the beads feel (the
  // exchange's momentum balance), and the drag nearly all their weight: the rest, 3 %
  // here, is taken by the beads that the collapsing bubbles drop on the distributor. (At
  // 0.6 m/s the gas carries the weight within 0.2 %, but a bed so near minimum
  // fluidization costs a hundred times the collisions: Long.AGentlyFluidizedBedIsCarried.)
  Simulation sim(fluidized_bed(1.0));
  double carried = 0.0, drag = 0.0, weight = 0.0;
  while (sim.time() < 2.0) {
    ASSERT_NO_THROW(sim.step()) << "t = " << sim.time();
    if (sim.time() > 0.5 && sim.steps() % 20 == 0) {
      const test::BedBalance b = test::bed_balance(sim);
      carried += b.pressure_carries_pa;
      drag += b.drag_pa;
      weight += b.weight_pa;
    }
  }
  ASSERT_EQ(sim.particles_removed(), 0u);  // the bed stayed in the column
  EXPECT_NEAR(carried / drag, 1.0, 0.01);
  EXPECT_GT(carried / weight, 0.95);
  EXPECT_LT(carried / weight, 1.01);
}

TEST(GasCoupling, ABedBelowMinimumFluidizationRestsAndThePressureCarriesItsDrag) {
  Simulation sim(fluidized_bed(0.05, 0.005));
  while (sim.time() < 0.3) ASSERT_NO_THROW(sim.step()) << "t = " << sim.time();
  const test::BedBalance b = test::bed_balance(sim);
  // The pressure field carries exactly the drag the particles feel (to the first order in
  // dt of the implicit step: dt k / m is about 1 % in the bed), a fraction of the weight:
  // 3 % here, where the bed fills three quarters of its row of 5 mm cells (eps 0.6 there).
  EXPECT_NEAR(b.pressure_carries_pa / b.drag_pa, 1.0, 0.03);
  EXPECT_GT(b.drag_pa, 0.01 * b.weight_pa);
  EXPECT_LT(b.drag_pa, 0.5 * b.weight_pa);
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
// with no pressure-gradient force in Eq. 1, makes it weight / eps: under 0.2 % here. The
// gas slips along the walls: with no-slip walls the beads within half a cell of a wall feel
// the slower gas there (MODEL.md 6), sink and lean on the bottom, which then carries part
// of their weight (9 % in this narrow column), and the balance is the gas's alone no more.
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
  s.gas.walls = GasBoundaryKind::free_slip;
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
