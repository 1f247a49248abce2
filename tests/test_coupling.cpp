// Particle-gas coupling (MODEL.md 6): interpolation, exact momentum exchange and the void
// fraction from particles.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "engine/coupling.hpp"
#include "engine/floor_to_int.hpp"

namespace riser {
namespace {

GasGridSpec riser_grid() {
  GasGridSpec g;
  g.nx = 16;
  g.ny = 40;
  g.width_m = 0.08;
  g.height_m = 0.2;
  using K = GasBoundaryKind;
  g.sides = {GasSide{K::no_slip}, GasSide{K::no_slip}, GasSide{K::inflow, 5.0}, GasSide{K::outflow}};
  return g;
}

TEST(Coupling, WeightsSumToOne) {
  const GasGridSpec g = riser_grid();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(0.0, g.width_m), uy(0.0, g.height_m);
  for (int k = 0; k < 1000; ++k) {
    const double x = ux(rng), y = uy(rng);
    for (const NodeWeights& w : {u_node_weights(g, x, y), v_node_weights(g, x, y)}) {
      double sum = 0.0;
      for (int m = 0; m < 4; ++m) {
        EXPECT_GE(w.w[m], 0.0);
        sum += w.w[m];
      }
      EXPECT_NEAR(sum, 1.0, 1e-14);
    }
  }
}

TEST(Coupling, StencilsAddressTheNodesOfTheWeights) {
  // The force loop's flat stencils must name the very nodes and weights of NodeWeights, on
  // walled and periodic grids alike, including points beyond the grid that fold or wrap.
  for (const bool periodic : {false, true}) {
    GasGridSpec g = riser_grid();
    if (periodic) g.sides[0] = g.sides[1] = GasSide{GasBoundaryKind::periodic};
    GasSolver gas(g, GasProperties{}, GasSolverSettings{});
    const GasNodeLattices lattices(g);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> ux(-0.01, g.width_m + 0.01), uy(-0.01, g.height_m + 0.01);
    for (int k = 0; k < 1000; ++k) {
      const double x = ux(rng), y = uy(rng);
      for (const bool on_u : {true, false}) {
        const NodeLattice& lattice = on_u ? lattices.u : lattices.v;
        Field2D field = on_u ? gas.u() : gas.v();
        const NodeWeights w = lattice.weights(x, y);
        const NodeStencil st = lattice.stencil(lattice.cell(x, y));
        for (int m = 0; m < 4; ++m) {
          EXPECT_EQ(st.w[m], w.w[m]);
          field(w.i[m], w.j[m]) = 1.0 + m;  // mark the node, then find it by the offset
          EXPECT_EQ(field.values()[st.at[m]], 1.0 + m) << (on_u ? "u" : "v") << " node " << m << " at " << x << ", " << y;
          field(w.i[m], w.j[m]) = 0.0;
        }
      }
    }
  }
}

TEST(Coupling, GradientsFromStencilsAreThoseFromWeights) {
  // The force loop takes the lift's and the torque's gradients from its stencils: the same
  // bits as from NodeWeights, on walled and periodic grids, beyond the grid too.
  for (const bool periodic : {false, true}) {
    GasGridSpec g = riser_grid();
    if (periodic) g.sides[0] = g.sides[1] = GasSide{GasBoundaryKind::periodic};
    GasSolver gas(g, GasProperties{}, GasSolverSettings{});
    std::mt19937_64 rng(6);
    std::uniform_real_distribution<double> speed(-3.0, 3.0);
    for (double& u : gas.u_mutable().values()) u = speed(rng);
    for (double& v : gas.v_mutable().values()) v = speed(rng);
    const GasNodeLattices lattices(g);
    std::uniform_real_distribution<double> ux(-0.01, g.width_m + 0.01), uy(-0.01, g.height_m + 0.01);
    int sheared = 0;
    for (int k = 0; k < 1000; ++k) {
      const double x = ux(rng), y = uy(rng);
      const GasGradients a = gas_gradients(gas, gas_node_weights(lattices, x, y));
      const GasGradients b =
          gas_gradients(gas.u().values().data(), lattices.u.stencil(lattices.u.cell(x, y)), gas.v().values().data(),
                        lattices.v.stencil(lattices.v.cell(x, y)), gas.dx(), gas.dy());
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.dvdx), std::bit_cast<std::uint64_t>(b.dvdx)) << x << ", " << y;
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.vorticity), std::bit_cast<std::uint64_t>(b.vorticity)) << x << ", " << y;
      sheared += a.dvdx != 0.0;
    }
    EXPECT_GT(sheared, 900);  // random velocities: nearly every point is sheared
  }
}

TEST(Coupling, InterpolationIsExactForALinearField) {
  // u = a + b x + c y on every node, ghosts included (a field with no boundary to honour):
  // bilinear interpolation reproduces it everywhere, the half-cells at the sides too.
  GasSolver gas(riser_grid(), GasProperties{}, GasSolverSettings{});
  auto& u = gas.u_mutable();
  auto& v = gas.v_mutable();
  const double dx = gas.dx(), dy = gas.dy();
  for (int j = -1; j <= 40; ++j)
    for (int i = -1; i <= 17; ++i) u(i, j) = 1.0 + 20.0 * i * dx - 3.0 * (j + 0.5) * dy;
  for (int j = -1; j <= 41; ++j)
    for (int i = -1; i <= 16; ++i) v(i, j) = -2.0 + 7.0 * (i + 0.5) * dx + 11.0 * j * dy;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> ux(0.0, 0.08), uy(0.0, 0.2);
  for (int k = 0; k < 400; ++k) {
    const double x = ux(rng), y = uy(rng);
    const Vec2 w = interpolate_gas_velocity(gas, x, y);
    EXPECT_NEAR(w.x, 1.0 + 20.0 * x - 3.0 * y, 1e-12);
    EXPECT_NEAR(w.y, -2.0 + 7.0 * x + 11.0 * y, 1e-12);
    // d u_y/dx = 7 and curl u = d u_y/dx - d u_x/dy = 7 + 3, exactly.
    const GasGradients grad = gas_gradients(gas, x, y);
    EXPECT_NEAR(grad.dvdx, 7.0, 1e-9);
    EXPECT_NEAR(grad.vorticity, 10.0, 1e-9);
  }
}

// The riser's gas in plug flow (U up every v face, a lateral 1 m/s on every u face) with
// the boundary values the solver keeps.
GasSolver plug_flow(double up, double across) {
  GasSolver gas(riser_grid(), GasProperties{}, GasSolverSettings{});
  for (int j = 0; j <= 40; ++j)
    for (int i = 0; i < 16; ++i) gas.v_mutable()(i, j) = up;
  for (int j = 0; j < 40; ++j)
    for (int i = 1; i < 16; ++i) gas.u_mutable()(i, j) = across;
  gas.impose_velocity_boundaries();
  return gas;
}

TEST(Coupling, AParticleTouchingANoSlipWallFeelsTheGasFallToZeroAtTheWall) {
  // MODEL.md 6: the tangential velocity goes linearly from the wall's zero to the first
  // node's U at dx/2 through the ghost v = -U, so a particle of radius r touching the wall
  // feels U 2r/dx (a tenth of U in the paper's 5 mm cells); the lateral velocity goes from
  // zero on the wall face to the first interior face's, r/dx of it.
  const double U = 5.0, across = 1.0, r = 2.5e-4;
  GasSolver gas = plug_flow(U, across);
  const double dx = gas.dx();
  for (const double y : {0.0537, 0.1, 0.1712}) {
    const Vec2 left = interpolate_gas_velocity(gas, r, y), right = interpolate_gas_velocity(gas, 0.08 - r, y);
    EXPECT_NEAR(left.y, U * 2.0 * r / dx, 1e-12);
    EXPECT_NEAR(right.y, U * 2.0 * r / dx, 1e-12);
    EXPECT_NEAR(left.x, across * r / dx, 1e-12);
    EXPECT_NEAR(right.x, across * r / dx, 1e-12);
    // On the walls themselves, nothing; the shear there is the ramp's, 2 U / dx.
    EXPECT_NEAR(interpolate_gas_velocity(gas, 0.0, y).y, 0.0, 1e-12);
    EXPECT_NEAR(gas_gradients(gas, r, y).dvdx, 2.0 * U / dx, 1e-9);
    EXPECT_NEAR(gas_gradients(gas, 0.08 - r, y).dvdx, -2.0 * U / dx, 1e-9);
  }
  // Half a cell in, the first node's own velocity; in the core, U.
  EXPECT_NEAR(interpolate_gas_velocity(gas, 0.5 * dx, 0.1).y, U, 1e-12);
  EXPECT_NEAR(interpolate_gas_velocity(gas, 0.04, 0.1).y, U, 1e-12);
  // The inflow face's velocity is the inlet's: a particle on the inlet feels it.
  EXPECT_NEAR(interpolate_gas_velocity(gas, 0.04, r).y, gas.v()(8, 0), 1e-12);
  // The nearest-node treatment (a lever of the study) ignores the wall.
  const GasNodeLattices nearest(gas.grid(), WallInterpolation::nearest_node);
  EXPECT_NEAR(interpolate_gas_velocity(gas, gas_node_weights(nearest, r, 0.1)).y, U, 1e-12);
}

TEST(Coupling, PoiseuilleFlowInterpolatesToSecondOrderUpToTheWall) {
  // The solver's steady plane Poiseuille flow on 8, 16 and 32 cells across, interpolated at
  // 2,000 points of which a quarter lie within half a cell of a wall: the largest error
  // against G x (W - x) / (2 mu) falls four-fold per halving of the cells (second order),
  // in the half-cells too. Taking the nearest node there instead would leave an error of
  // order G W dx / mu: first order.
  auto worst_error = [](int nx) {
    GasGridSpec grid;
    grid.nx = nx;
    grid.ny = 2;
    grid.width_m = 0.01;
    grid.height_m = 0.01 / nx * 2;
    using K = GasBoundaryKind;
    grid.sides = {GasSide{K::no_slip}, GasSide{K::no_slip}, GasSide{K::periodic}, GasSide{K::periodic}};
    GasProperties air;
    GasSolver gas(grid, air, GasSolverSettings{});
    const double g = 0.1, rho = air.density(), mu = air.viscosity_pa_s, w = grid.width_m;
    auto exact = [&](double x) { return rho * g * x * (w - x) / (2.0 * mu); };
    // Start from the parabola and let the solver settle to its own steady state (ten
    // e-folding times of its slowest error mode, exp(-pi^2 nu t / W^2)).
    for (int j = 0; j <= grid.ny; ++j)
      for (int i = 0; i < nx; ++i) gas.v_mutable()(i, j) = exact((i + 0.5) * gas.dx());
    gas.impose_velocity_boundaries();
    const double dt = 0.5 * gas.stable_dt();
    const double t_end = 10.0 * w * w / (std::numbers::pi * std::numbers::pi * mu / rho);
    for (double t = 0.0; t < t_end; t += dt) gas.step(dt, {0.0, g});
    std::mt19937_64 rng(8);
    std::uniform_real_distribution<double> anywhere(0.0, w), near_wall(0.0, 0.5 * w / nx), uy(0.0, grid.height_m);
    double worst = 0.0;
    for (int k = 0; k < 2000; ++k) {
      double x = anywhere(rng);
      if (k % 4 == 0) x = near_wall(rng);
      if (k % 4 == 1) x = w - near_wall(rng);
      worst = std::max(worst, std::abs(interpolate_gas_velocity(gas, x, uy(rng)).y - exact(x)));
    }
    return worst / (rho * g * w * w / (8.0 * mu));  // relative to the peak velocity
  };
  const double e8 = worst_error(8), e16 = worst_error(16), e32 = worst_error(32);
  EXPECT_LT(e8, 0.05);
  // Second order: 4 per halving; 3 allows for the error's leading constant settling.
  EXPECT_GT(e8 / e16, 3.0) << e8 << " " << e16;
  EXPECT_GT(e16 / e32, 3.0) << e16 << " " << e32;
}

TEST(Coupling, ImplicitDragGivesTheGasExactlyWhatTheParticlesTake) {
  // 3,000 particles with random drag and velocities, a quarter in the half-cells at the
  // walls, the inlet and the outlet and in the corners, deposit their implicit drag; the
  // gas steps; each particle then takes dt beta (u'_p - v_p) from the new gas at its place.
  // The gas's drag, summed over its faces as the solver applied it (b - beta u'), is
  // minus the particles' sum, to round-off: the ghost nodes' and prescribed faces' parts
  // are accounted for.
  for (const auto wall : {WallInterpolation::ghost_nodes, WallInterpolation::nearest_node}) {
    SCOPED_TRACE(wall == WallInterpolation::ghost_nodes ? "ghost nodes" : "nearest node");
    GasSolver gas(riser_grid(), GasProperties{}, GasSolverSettings{});
    gas.initialize({0.0, 5.0});
    gas.impose_velocity_boundaries();
    const double depth = 5e-4, dt = 1e-4, r = 2.5e-4;
    const GasNodeLattices lattices(gas.grid(), wall);
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> ux(r, 0.08 - r), uy(r, 0.2), edge(r, 0.0025), speed(-3.0, 3.0),
        beta(1e-6, 1e-4);
    struct Particle {
      double x, y, beta;
      Vec2 v;
    };
    std::vector<Particle> particles;
    const double per = 1.0 / (gas.dx() * gas.dy() * depth);
    // The run's own path: interleaved deposits, then summed into the gas's fields.
    std::vector<double> pairs_u(2 * gas.u().values().size(), 0.0), pairs_v(2 * gas.v().values().size(), 0.0);
    for (int k = 0; k < 3000; ++k) {
      Particle p{ux(rng), uy(rng), beta(rng), {speed(rng), speed(rng)}};
      if (k % 8 == 0) p.x = edge(rng);
      if (k % 8 == 1) p.x = 0.08 - edge(rng);
      if (k % 8 == 2) p.y = edge(rng);
      if (k % 8 == 3) p.y = 0.2 - edge(rng);
      if (k % 8 == 4) p = {edge(rng), edge(rng), p.beta, p.v};
      particles.push_back(p);
      const NodeLattice::Cell cu = lattices.u.cell(p.x, p.y), cv = lattices.v.cell(p.x, p.y);
      deposit_drag(pairs_u.data(), gas.u().values().data(), lattices.u.stencil(cu), lattices.u.deposit(cu),
                   p.beta * per, p.v.x);
      deposit_drag(pairs_v.data(), gas.v().values().data(), lattices.v.stencil(cv), lattices.v.deposit(cv),
                   p.beta * per, p.v.y);
    }
    add_drag_pairs({pairs_u.data()}, gas.drag_coefficient_x(), gas.drag_source_x());
    add_drag_pairs({pairs_v.data()}, gas.drag_coefficient_y(), gas.drag_source_y());
    // Nothing on a face the solver does not update.
    for (int j = 0; j < 40; ++j)
      for (const int i : {0, 16}) EXPECT_EQ(gas.drag_coefficient_x()(i, j), 0.0);
    for (int i = 0; i < 16; ++i) EXPECT_EQ(gas.drag_source_y()(i, 0), 0.0);
    gas.step(dt, {0.0, -9.81});
    Vec2 taken, scale;
    for (const Particle& p : particles) {
      const Vec2 u = interpolate_gas_velocity(gas, gas_node_weights(lattices, p.x, p.y));
      taken += p.beta * (u - p.v);
      scale += Vec2{std::abs(p.beta * u.x) + std::abs(p.beta * p.v.x), std::abs(p.beta * u.y) + std::abs(p.beta * p.v.y)};
    }
    Vec2 given;  // the drag on the gas, b - beta u', times the cell volume
    const double volume = gas.dx() * gas.dy() * depth;
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i <= 16; ++i)
        given.x += (gas.drag_source_x()(i, j) - gas.drag_coefficient_x()(i, j) * gas.u()(i, j)) * volume;
    for (int j = 0; j <= 40; ++j)
      for (int i = 0; i < 16; ++i)
        given.y += (gas.drag_source_y()(i, j) - gas.drag_coefficient_y()(i, j) * gas.v()(i, j)) * volume;
    const double eps = std::numeric_limits<double>::epsilon();
    EXPECT_NEAR(given.x, -taken.x, 32.0 * eps * scale.x);
    EXPECT_NEAR(given.y, -taken.y, 32.0 * eps * scale.y);
    EXPECT_GT(std::abs(taken.y), 1e-3 * scale.y);  // a real exchange, not a cancellation
  }
}

TEST(Coupling, MomentumGivenToTheGasEqualsMomentumTakenFromParticles) {
  GasSolver gas(riser_grid(), GasProperties{}, GasSolverSettings{});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(0.0, 0.08), uy(0.0, 0.2), uf(-1e-5, 1e-5);
  const double depth = 5e-4;
  Vec2 total;
  double magnitude = 0.0;  // the sum of |F|, which bounds the round-off of every sum here
  for (int k = 0; k < 5000; ++k) {
    const Vec2 f{uf(rng), uf(rng)};
    add_reaction(gas, ux(rng), uy(rng), f, depth);
    total += f;
    magnitude += std::abs(f.x) + std::abs(f.y);
  }
  const double volume = gas.dx() * gas.dy() * depth;
  double sx = 0.0, sy = 0.0;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i <= 16; ++i) sx += gas.source_x()(i, j) * volume;
  for (int j = 0; j <= 40; ++j)
    for (int i = 0; i < 16; ++i) sy += gas.source_y()(i, j) * volume;
  // Equal to round-off: a few ulps of the summed magnitudes (the weights, the division by
  // the cell volume and the sums each round once).
  const double round_off = 8.0 * std::numeric_limits<double>::epsilon() * magnitude;
  EXPECT_NEAR(sx, -total.x, round_off);
  EXPECT_NEAR(sy, -total.y, round_off);
  // Nothing lands on faces whose velocity the solver prescribes (side walls, the inlet),
  // where it would be lost to the gas; the outlet face is solved, so it may take a share.
  for (int j = 0; j < 40; ++j) {
    EXPECT_EQ(gas.source_x()(0, j), 0.0);
    EXPECT_EQ(gas.source_x()(16, j), 0.0);
  }
  for (int i = 0; i < 16; ++i) EXPECT_EQ(gas.source_y()(i, 0), 0.0);
}

TEST(Coupling, VoidFractionConservesSolidArea) {
  GasSolver gas(riser_grid(), GasProperties{}, GasSolverSettings{});
  ParticleArrays p;
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> ux(2.5e-4, 0.08 - 2.5e-4), uy(2.5e-4, 0.2 - 2.5e-4);
  for (int k = 0; k < 300; ++k) p.add(k, ux(rng), uy(rng), 0, 0, 0, 5e-4, 2620.0);
  compute_void_fraction(p, PorosityModel::two_d, gas);
  double solid = 0.0;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 16; ++i) solid += (1.0 - gas.void_fraction_next()(i, j)) * gas.dx() * gas.dy();
  // Overlaps between the random disks do not matter: each disk's area is counted once.
  EXPECT_NEAR(solid, 300 * std::numbers::pi * 2.5e-4 * 2.5e-4, 1e-15);
  compute_void_fraction(p, PorosityModel::hoomans3d, gas);
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 16; ++i) EXPECT_LE(gas.void_fraction_next()(i, j), 1.0);
}

TEST(Coupling, VoidFractionWrapsAPeriodicGrid) {
  // Disks across the periodic sides, the corners included, give their parts to the cells
  // on the other side: no solid area is lost.
  GasGridSpec g = riser_grid();
  for (GasSide& side : g.sides) side = GasSide{GasBoundaryKind::periodic};
  GasSolver gas(g, GasProperties{}, GasSolverSettings{});
  ParticleArrays p;
  std::mt19937_64 rng(12);
  const double r = 2.5e-4;
  std::uniform_real_distribution<double> ux(0.0, 0.08), uy(0.0, 0.2), edge(-0.9 * r, 0.9 * r);
  for (int k = 0; k < 400; ++k) {
    double x = ux(rng), y = uy(rng);
    if (k % 3 == 0) x = edge(rng) + (k % 2 ? 0.0 : 0.08);
    if (k % 3 == 1) y = edge(rng) + (k % 2 ? 0.0 : 0.2);
    if (k % 5 == 0) y = edge(rng);
    p.add(k, std::fmod(x + 0.08, 0.08), std::fmod(y + 0.2, 0.2), 0, 0, 0, 2 * r, 2620.0);
  }
  compute_void_fraction(p, PorosityModel::two_d, gas);
  double solid = 0.0;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 16; ++i) solid += (1.0 - gas.void_fraction_next()(i, j)) * gas.dx() * gas.dy();
  EXPECT_NEAR(solid, 400 * std::numbers::pi * r * r, 1e-15);
}

TEST(Coupling, FloorToIntIsStdFloor) {
  // Integers, their neighbours in the last bit, halves, signed zeros, across the range the
  // cells and nodes use and beyond.
  std::vector<double> values = {0.0, -0.0, 0.5, -0.5, 1e-300, -1e-300, 2147483647.0, -2147483648.0};
  for (int k = -1000; k <= 1000; ++k) {
    const double v = k;
    values.insert(values.end(), {v, std::nextafter(v, -1e9), std::nextafter(v, 1e9), v + 0.5, v / 7.0});
  }
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> wide(-1e9, 1e9);
  for (int k = 0; k < 10000; ++k) values.push_back(wide(rng));
  for (double v : values) EXPECT_EQ(floor_to_int(v), static_cast<int>(std::floor(v))) << v;
}

TEST(Coupling, VoidFractionIsTheExactOverlapInEveryCell) {
  // Disks inside one cell, across one grid line, on a corner, and against the side walls
  // and the bottom: each cell's solid area against disk_rectangle_overlap summed directly.
  GasSolver gas(riser_grid(), GasProperties{}, GasSolverSettings{});
  const double dx = gas.dx(), dy = gas.dy(), r = 2.5e-4;
  ParticleArrays p;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-r, 0.08 + r), uy(-r, 0.2), near(-1.2 * r, 1.2 * r);
  std::uniform_int_distribution<int> column(0, 16), row(0, 40);
  for (int k = 0; k < 400; ++k) {
    double x = ux(rng), y = uy(rng);
    if (k % 4 == 1) x = column(rng) * dx + near(rng);  // near a vertical line
    if (k % 4 == 2) y = row(rng) * dy + near(rng);     // near a horizontal line
    if (k % 4 == 3) {                                  // near a corner
      x = column(rng) * dx + near(rng);
      y = row(rng) * dy + near(rng);
    }
    p.add(k, x, y, 0, 0, 0, 2 * r, 2620.0);
  }
  compute_void_fraction(p, PorosityModel::two_d, gas);
  const double cell = dx * dy;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 16; ++i) {
      double solid = 0.0;
      for (std::size_t n = 0; n < p.size(); ++n)
        solid += disk_rectangle_overlap(p.x[n], p.y[n], r, i * dx, j * dy, (i + 1) * dx, (j + 1) * dy);
      // Round-off of a few disk areas in a cell's sum.
      EXPECT_NEAR(1.0 - gas.void_fraction_next()(i, j), solid / cell, 1e-13) << "cell " << i << ", " << j;
    }
}

}  // namespace
}  // namespace riser
