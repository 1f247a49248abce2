// The long physics validations (ctest label `long`, `make test-long`): the same claims as
// the fast suite at sizes where statistics are tight and rare events have time to happen.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>

#include "engine/diagnostics.hpp"
#include "engine/gas_solver.hpp"
#include "engine/simulation.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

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

// Ghia, Ghia and Shin (1982), Re = 100: u on the vertical centreline, v on the horizontal.
constexpr double kGhiaY[] = {1.0000, 0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5000,
                             0.4531, 0.2813, 0.1719, 0.1016, 0.0703, 0.0625, 0.0547, 0.0000};
constexpr double kGhiaU[] = {1.00000, 0.84123, 0.78871, 0.73722, 0.68717, 0.23151, 0.00332, -0.13641, -0.20581,
                             -0.21090, -0.15662, -0.10150, -0.06434, -0.04775, -0.04192, -0.03717, 0.00000};
constexpr double kGhiaX[] = {1.0000, 0.9688, 0.9609, 0.9531, 0.9453, 0.9063, 0.8594, 0.8047, 0.5000,
                             0.2344, 0.2266, 0.1563, 0.0938, 0.0781, 0.0703, 0.0625, 0.0000};
constexpr double kGhiaV[] = {0.00000, -0.05906, -0.07391, -0.10313, -0.08864, -0.16914, -0.22445, -0.24533, 0.05454,
                             0.17527, 0.17507, 0.16077, 0.12317, 0.10890, 0.10091, 0.09233, 0.00000};

TEST(Long, LidDrivenCavityAtRe100MatchesGhia) {
  GasGridSpec grid;
  grid.nx = grid.ny = 64;
  grid.width_m = grid.height_m = 0.01;
  GasProperties air;
  const double nu = air.viscosity_pa_s / air.density();
  const double lid = 100.0 * nu / grid.width_m;  // Re = U L / nu = 100
  grid.sides = {GasSide{GasBoundaryKind::no_slip}, GasSide{GasBoundaryKind::no_slip}, GasSide{GasBoundaryKind::no_slip}, GasSide{GasBoundaryKind::no_slip, lid}};
  GasSolver gas(grid, air, GasSolverSettings{});
  // stable_dt() at the steady state's speeds: the lid sets them.
  const double nu_dt = 1.0 / (2.0 * nu * 2.0 / (gas.dx() * gas.dx()) + 2.0 * lid / gas.dx());
  const double dt = 0.8 * nu_dt;
  const double t_end = 20.0 * grid.width_m / lid;  // 20 convective times: steady
  for (double t = 0.0; t < t_end; t += dt) gas.step(dt, {0.0, 0.0});
  const int mid = grid.nx / 2;
  for (std::size_t k = 0; k < std::size(kGhiaY); ++k) {
    // u on x = L/2 (a column of u faces), interpolated in y between face centres.
    const double y = kGhiaY[k] * grid.height_m;
    const double s = y / gas.dy() - 0.5;
    const int j = std::clamp(static_cast<int>(std::floor(s)), -1, grid.ny - 1);
    const double f = s - j;
    const double u = (1 - f) * gas.u()(mid, j) + f * gas.u()(mid, j + 1);
    EXPECT_NEAR(u / lid, kGhiaU[k], 0.02) << "y = " << kGhiaY[k];
  }
  for (std::size_t k = 0; k < std::size(kGhiaX); ++k) {
    const double x = kGhiaX[k] * grid.width_m;
    const double s = x / gas.dx() - 0.5;
    const int i = std::clamp(static_cast<int>(std::floor(s)), -1, grid.nx - 1);
    const double f = s - i;
    const double v = (1 - f) * gas.v()(i, mid) + f * gas.v()(i + 1, mid);
    EXPECT_NEAR(v / lid, kGhiaV[k], 0.02) << "x = " << kGhiaX[k];
  }
}

}  // namespace
}  // namespace riser
