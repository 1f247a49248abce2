// The gas phase (MODEL.md 5) against analytic and published solutions, and its mass
// conservation (MODEL.md 9).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <numbers>
#include <cstring>
#include <random>
#include <string>
#include <vector>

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

// Ghia, Ghia and Shin (1982), Re = 100: u on the vertical centreline, v on the horizontal.
constexpr double kGhiaY[] = {1.0000, 0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5000,
                             0.4531, 0.2813, 0.1719, 0.1016, 0.0703, 0.0625, 0.0547, 0.0000};
constexpr double kGhiaU[] = {1.00000, 0.84123, 0.78871, 0.73722, 0.68717, 0.23151, 0.00332, -0.13641, -0.20581,
                             -0.21090, -0.15662, -0.10150, -0.06434, -0.04775, -0.04192, -0.03717, 0.00000};
constexpr double kGhiaX[] = {1.0000, 0.9688, 0.9609, 0.9531, 0.9453, 0.9063, 0.8594, 0.8047, 0.5000,
                             0.2344, 0.2266, 0.1563, 0.0938, 0.0781, 0.0703, 0.0625, 0.0000};
constexpr double kGhiaV[] = {0.00000, -0.05906, -0.07391, -0.10313, -0.08864, -0.16914, -0.22445, -0.24533, 0.05454,
                             0.17527, 0.17507, 0.16077, 0.12317, 0.10890, 0.10091, 0.09233, 0.00000};

TEST(GasSolver, LidDrivenCavityAtRe100MatchesGhia) {
  GasGridSpec grid;
  grid.nx = grid.ny = 64;
  grid.width_m = grid.height_m = 0.01;
  GasProperties air;
  const double nu = air.viscosity_pa_s / air.density();
  const double lid = 100.0 * nu / grid.width_m;  // Re = U L / nu = 100
  grid.sides = {GasSide{K::no_slip}, GasSide{K::no_slip}, GasSide{K::no_slip}, GasSide{K::no_slip, lid}};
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
    ASSERT_LE(gas.continuity_residual(dt), 1e-6) << step;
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
  // What the walls add to the head (4.7 Pa) is small and bounded: a laminar boundary
  // layer over 0.4 m at Re_L = 1.3e5 (Blasius) takes 0.5 Pa in shear and 1.4 Pa in the
  // core's acceleration by its displacement thickness (1.9 mm a wall), 2 Pa together; the
  // 10 mm cells resolve less of the layer, so the solver's excess must lie within that.
  const double excess = p_bottom - air.pressure_pa - head;
  EXPECT_GT(excess, 0.0) << "friction adds to the head";
  EXPECT_LT(excess, 2.0) << "at most a resolved laminar boundary layer's loss";
}

TEST(GasSolver, FreeSlipChannelKeepsThePlugFlowAndNoSlipDoesNot) {
  auto profile = [](GasBoundaryKind walls) {
    GasGridSpec grid;
    grid.nx = 8;
    grid.ny = 40;
    grid.width_m = 0.02;
    grid.height_m = 0.2;
    grid.sides = {GasSide{walls}, GasSide{walls}, GasSide{K::inflow, 1.0}, GasSide{K::outflow}};
    GasSolver gas(grid, GasProperties{}, GasSolverSettings{});
    const double dt = 0.5 * gas.stable_dt();
    for (double t = 0.0; t < 0.4; t += dt) gas.step(dt, {0.0, 0.0});
    std::vector<double> v;
    for (int i = 0; i < grid.nx; ++i) v.push_back(gas.v()(i, 30));
    return v;
  };
  for (double v : profile(K::free_slip)) EXPECT_NEAR(v, 1.0, 1e-6);
  const auto ns = profile(K::no_slip);
  EXPECT_GT(ns[4], 1.02);  // the core speeds up as the boundary layers grow
  EXPECT_LT(ns[0], 0.98);  // and the flow next to the wall slows down
}

}  // namespace
}  // namespace riser

namespace riser {
namespace {

TEST(GasSolver, ARestoredStateItCannotStepIsRefusedWithTheFieldNamed) {
  // A checkpoint whose gas density is zero somewhere would make a singular pressure
  // operator at the first step; the restore refuses it instead, naming the field.
  GasGridSpec grid;
  grid.nx = 4;
  grid.ny = 6;
  grid.width_m = 0.02;
  grid.height_m = 0.03;
  grid.sides = {GasSide{K::no_slip}, GasSide{K::no_slip}, GasSide{K::no_slip}, GasSide{K::no_slip}};
  const GasProperties air;
  GasSolver saved(grid, air, GasSolverSettings{});
  ByteWriter w;
  saved.save(w);
  const std::string good = w.bytes();
  {
    GasSolver restored(grid, air, GasSolverSettings{});
    ByteReader r(good);
    EXPECT_NO_THROW(restored.restore(r));
  }
  // The density field is the first to hold the air's density (the pressure, before it,
  // holds pascals): overwrite its first value.
  const double rho = air.density(), zero = 0.0;
  std::string bad = good;
  const std::size_t at = bad.find(std::string(reinterpret_cast<const char*>(&rho), sizeof rho));
  ASSERT_NE(at, std::string::npos);
  std::memcpy(bad.data() + at, &zero, sizeof zero);
  GasSolver restored(grid, air, GasSolverSettings{});
  ByteReader r(bad);
  try {
    restored.restore(r);
    FAIL() << "a zero density was restored";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("the gas density: it holds 0, outside (0, inf)"), std::string::npos)
        << e.what();
  }
}

TEST(GasSolver, SelectedUpwindValueEqualsTheBranchingOneBitForBit) {
  // Random fluxes and face neighbourhoods (smooth, extremal, flat), and the special cases:
  // a zero flux, a zero or flat limiter ratio, equal neighbours.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> value(-3.0, 3.0);
  std::uniform_int_distribution<int> pick(0, 4);
  auto sample = [&]() {
    switch (pick(rng)) {
      case 0: return 0.0;
      case 1: return 1.0;
      default: return value(rng);
    }
  };
  int limited = 0;
  for (int k = 0; k < 20000; ++k) {
    const double flux = sample(), m2 = sample(), m1 = sample(), p1 = sample(), p2 = sample();
    for (ConvectionScheme scheme : {ConvectionScheme::upwind, ConvectionScheme::van_leer}) {
      const double branching = upwind_face_value(flux, m2, m1, p1, p2, scheme);
      const double selected = upwind_face_value_selected(flux, m2, m1, p1, p2, scheme);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(selected), std::bit_cast<std::uint64_t>(branching))
          << "flux " << flux << ", values " << m2 << " " << m1 << " | " << p1 << " " << p2;
      // In either lane of a pair, next to another face's values (the mirrored one).
      const FacePair pair = upwind_face_values_selected({flux, -flux}, {m2, p2}, {m1, p1}, {p1, m1}, {p2, m2}, scheme);
      const double mirrored = upwind_face_value_selected(-flux, p2, p1, m1, m2, scheme);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(pair.first), std::bit_cast<std::uint64_t>(branching));
      ASSERT_EQ(std::bit_cast<std::uint64_t>(pair.second), std::bit_cast<std::uint64_t>(mirrored));
      if (scheme == ConvectionScheme::van_leer && branching != (flux >= 0.0 ? m1 : p1)) ++limited;
    }
  }
  EXPECT_GT(limited, 1000);  // the limiter's branch was exercised, not only the plain upwind value
  // Upwind of a positive flux the minus side, of a negative one the plus side.
  EXPECT_EQ(upwind_face_value_selected(1.0, 0.0, 1.0, 2.0, 3.0, ConvectionScheme::upwind), 1.0);
  EXPECT_EQ(upwind_face_value_selected(-1.0, 0.0, 1.0, 2.0, 3.0, ConvectionScheme::upwind), 2.0);
  // A linear profile is carried to the face exactly: 1 + (1 * 1) / 2 = 1.5.
  EXPECT_EQ(upwind_face_value_selected(1.0, 0.0, 1.0, 2.0, 3.0, ConvectionScheme::van_leer), 1.5);
}

}  // namespace
}  // namespace riser
