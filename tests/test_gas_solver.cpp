// The gas phase (MODEL.md 5) against analytic solutions, and its mass conservation
// (MODEL.md 9). The lid-driven cavity against Ghia et al. is in long_validations.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/gas_solver.hpp"

namespace riser {
namespace {

using K = GasBoundaryKind;

TEST(GasSolver, AirDensityAtTheRiserConditions) {
  // rho = p M / (R T): 1.2 bar, 293 K, air: 1.426 kg/m^3 (MODEL.md 5).
  EXPECT_NEAR(GasProperties{}.density(), 1.426, 0.002);
}

TEST(GasSolver, PlanePoiseuilleWithin1PercentOn20Cells) {
  // Walls at x = 0 and W, periodic in y, driven by a body force G = rho g:
  // v(x) = G x (W - x) / (2 mu).
  GasGridSpec grid;
  grid.nx = 20;
  grid.ny = 4;
  grid.width_m = 0.01;
  grid.height_m = 0.002;
  grid.sides = {GasSide{K::no_slip}, GasSide{K::no_slip}, GasSide{K::periodic}, GasSide{K::periodic}};
  GasProperties air;
  GasSolver gas(grid, air, GasSolverSettings{});
  const double g = 0.1;  // m/s^2: v_max about 0.1 m/s
  const double rho = air.density(), mu = air.viscosity_pa_s, w = grid.width_m;
  const double dt = 0.5 * gas.stable_dt();
  // Five e-folding times of the slowest mode, exp(-pi^2 nu t / W^2): far below 1 %.
  const double t_end = 5.0 * w * w / (std::numbers::pi * std::numbers::pi * mu / rho);
  for (double t = 0.0; t < t_end; t += dt) gas.step(dt, {0.0, g});
  const double vmax = rho * g * w * w / (8.0 * mu);
  for (int i = 0; i < grid.nx; ++i) {
    const double x = (i + 0.5) * gas.dx();
    const double exact = rho * g * x * (w - x) / (2.0 * mu);
    for (int j = 0; j < grid.ny; ++j) EXPECT_NEAR(gas.v()(i, j), exact, 0.01 * vmax) << i;
  }
}

TEST(GasSolver, ClosedBoxKeepsItsGasMassWhileTheVoidFractionMoves) {
  GasGridSpec grid;
  grid.nx = 16;
  grid.ny = 40;
  grid.width_m = 0.08;
  grid.height_m = 0.2;
  GasProperties air;
  GasSolverSettings settings;
  settings.tolerance = 1e-10;
  GasSolver gas(grid, air, settings);
  const double m0 = gas.mass_per_depth();
  const double dt = 1e-4;
  for (int step = 1; step <= 200; ++step) {
    // A dense blob of "particles" moving up through the box displaces gas.
    const double yc = 0.05 + 0.5 * step * dt;
    Field2D& eps = gas.void_fraction_next();
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i) {
        const double x = (i + 0.5) * gas.dx(), y = (j + 0.5) * gas.dy();
        eps(i, j) = 1.0 - 0.3 * std::exp(-((x - 0.04) * (x - 0.04) + (y - yc) * (y - yc)) / 2e-4);
      }
    const GasStepReport rep = gas.step(dt, {0.0, -9.81});
    ASSERT_LE(rep.solver_residual, settings.tolerance);
    ASSERT_LE(rep.continuity_residual, 1e-6) << step;
    // The mass in the box changes only by the solver's residual.
    ASSERT_NEAR(gas.mass_per_depth() / m0, 1.0, 1e-9) << step;
  }
  // The displaced gas moved: the blob drove a flow.
  double vmax = 0.0;
  for (int j = 0; j <= grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) vmax = std::max(vmax, std::abs(gas.v()(i, j)));
  EXPECT_GT(vmax, 1e-3);
}

TEST(GasSolver, RiserInflowLeavesThroughThePressureOutlet) {
  // Uniform inflow at the bottom and a prescribed pressure at the top: in steady state the
  // mass flux is the same through every row, and the pressure drop is the hydrostatic
  // head plus wall friction.
  GasGridSpec grid;
  grid.nx = 8;
  grid.ny = 40;
  grid.width_m = 0.08;
  grid.height_m = 0.4;
  grid.sides = {GasSide{K::no_slip}, GasSide{K::no_slip}, GasSide{K::inflow, 5.0}, GasSide{K::outflow}};
  GasProperties air;
  GasSolver gas(grid, air, GasSolverSettings{});
  const double dt = 0.5 * gas.stable_dt();
  // Ten flow-through times.
  for (double t = 0.0; t < 10.0 * grid.height_m / 5.0; t += dt) gas.step(dt, {0.0, -9.81});
  const double rho = air.density();
  for (int j = 0; j <= grid.ny; j += 10) {
    double flux = 0.0;
    for (int i = 0; i < grid.nx; ++i) flux += rho * gas.v()(i, j) * gas.dx();
    EXPECT_NEAR(flux, rho * 5.0 * grid.width_m, 1e-3 * rho * 5.0 * grid.width_m) << "row " << j;
  }
  double p_bottom = 0.0;
  for (int i = 0; i < grid.nx; ++i) p_bottom += gas.pressure()(i, 0) / grid.nx;
  const double head = rho * 9.81 * (grid.height_m - 0.5 * gas.dy());
  EXPECT_GT(p_bottom - air.pressure_pa, head);          // friction adds to the head
  EXPECT_LT(p_bottom - air.pressure_pa, head + 20.0);   // but little at this length
}

}  // namespace
}  // namespace riser
