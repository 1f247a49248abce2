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
    EXPECT_GT(sheared, 500);  // points folded onto a wall's nodes have none
  }
}

TEST(Coupling, InterpolationIsExactForALinearField) {
  // u = a + b x + c y on u nodes, v likewise: bilinear interpolation reproduces it away
  // from the folded half-cells at the walls.
  GasSolver gas(riser_grid(), GasProperties{}, GasSolverSettings{});
  auto& u = gas.u_mutable();
  auto& v = gas.v_mutable();
  const double dx = gas.dx(), dy = gas.dy();
  for (int j = -1; j <= 40; ++j)
    for (int i = -1; i <= 17; ++i) u(i, j) = 1.0 + 20.0 * i * dx - 3.0 * (j + 0.5) * dy;
  for (int j = -1; j <= 41; ++j)
    for (int i = -1; i <= 16; ++i) v(i, j) = -2.0 + 7.0 * (i + 0.5) * dx + 11.0 * j * dy;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> ux(dx, 0.08 - dx), uy(dy, 0.2 - dy);
  for (int k = 0; k < 200; ++k) {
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
