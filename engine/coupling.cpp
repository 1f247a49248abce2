#include "engine/coupling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace riser {
namespace {

bool periodic_x(const GasGridSpec& g) { return g.sides[0].kind == GasBoundaryKind::periodic; }

// Faces normal to a side whose velocity the solver prescribes (walls, inflow) never
// receive a momentum source; a node there is replaced by its interior neighbour, so that
// the whole reaction reaches the gas.
bool prescribed(const GasGridSpec& g, int side) {
  const GasBoundaryKind k = g.sides[side].kind;
  return k != GasBoundaryKind::periodic && k != GasBoundaryKind::outflow;
}

}  // namespace

GasNodeLattices::GasNodeLattices(const GasGridSpec& g) {
  const double dx = g.width_m / g.nx, dy = g.height_m / g.ny;
  const bool periodic_y = g.sides[2].kind == GasBoundaryKind::periodic;
  const int wrap_x = periodic_x(g) ? g.nx : 0, wrap_y = periodic_y ? g.ny : 0;
  // The u field is (nx + 1) x ny, the v field nx x (ny + 1), each with a ghost on every side.
  u = {0.0, 0.5 * dy, 1.0 / dx, 1.0 / dy,
       prescribed(g, 0) && g.nx > 1 ? 1 : 0, prescribed(g, 1) && g.nx > 1 ? g.nx - 1 : g.nx,
       0, g.ny - 1, wrap_x, wrap_y, g.nx + 3};
  v = {0.5 * dx, 0.0, 1.0 / dx, 1.0 / dy,
       0, g.nx - 1,
       prescribed(g, 2) && g.ny > 1 ? 1 : 0, prescribed(g, 3) && g.ny > 1 ? g.ny - 1 : g.ny,
       wrap_x, wrap_y, g.nx + 2};
}

NodeWeights u_node_weights(const GasGridSpec& g, double x, double y) { return GasNodeLattices(g).u.weights(x, y); }

NodeWeights v_node_weights(const GasGridSpec& g, double x, double y) { return GasNodeLattices(g).v.weights(x, y); }

GasNodeWeights gas_node_weights(const GasGridSpec& grid, double x, double y) {
  return gas_node_weights(GasNodeLattices(grid), x, y);
}

Vec2 interpolate_gas_velocity(const GasSolver& gas, const GasNodeWeights& w) {
  Vec2 u;
  for (int k = 0; k < 4; ++k) {
    u.x += w.u.w[k] * gas.u()(w.u.i[k], w.u.j[k]);
    u.y += w.v.w[k] * gas.v()(w.v.i[k], w.v.j[k]);
  }
  return u;
}

Vec2 interpolate_gas_velocity(const GasSolver& gas, double x, double y) {
  return interpolate_gas_velocity(gas, gas_node_weights(gas.grid(), x, y));
}

GasGradients gas_gradients(const GasSolver& gas, const GasNodeWeights& w) {
  const NodeWeights &wu = w.u, &wv = w.v;
  auto nodes = [](const Field2D& f, const NodeWeights& nw) {
    return std::array<double, 4>{f(nw.i[0], nw.j[0]), f(nw.i[1], nw.j[1]), f(nw.i[2], nw.j[2]), f(nw.i[3], nw.j[3])};
  };
  return gas_gradients(nodes(gas.u(), wu), wu.w, nodes(gas.v(), wv), wv.w, gas.dx(), gas.dy());
}

GasGradients gas_gradients(const GasSolver& gas, double x, double y) {
  return gas_gradients(gas, gas_node_weights(gas.grid(), x, y));
}

void add_reaction(GasSolver& gas, const GasNodeWeights& w, Vec2 f, double depth) {
  // Force per unit volume once, not once per node: a division each costs more than the rest.
  const double volume = gas.dx() * gas.dy() * depth;
  const double sx = f.x / volume, sy = f.y / volume;
  Field2D& source_x = gas.source_x();
  Field2D& source_y = gas.source_y();
  for (int k = 0; k < 4; ++k) {
    source_x(w.u.i[k], w.u.j[k]) -= w.u.w[k] * sx;
    source_y(w.v.i[k], w.v.j[k]) -= w.v.w[k] * sy;
  }
}

void add_reaction(GasSolver& gas, double x, double y, Vec2 f, double depth) {
  add_reaction(gas, gas_node_weights(gas.grid(), x, y), f, depth);
}

namespace {

// The cells a disk overlaps, [i0, i1] x [j0, j1] (i may leave the grid; j is clamped).
struct CellSpan {
  int i0, i1, j0, j1;
};
CellSpan cells_touched(const GasGridSpec& g, double inv_dx, double inv_dy, double cx, double cy, double r) {
  return {floor_to_int((cx - r) * inv_dx), floor_to_int((cx + r) * inv_dx),
          std::max(0, floor_to_int((cy - r) * inv_dy)), std::min(g.ny - 1, floor_to_int((cy + r) * inv_dy))};
}

int wrapped_column(const GasGridSpec& g, int i, bool wrap) {
  if (wrap) return ((i % g.nx) + g.nx) % g.nx;
  return i >= 0 && i < g.nx ? i : -1;
}

// Adds one disk's solid area to the cells it overlaps. A disk no wider than a cell touches
// at most a 2 x 2 block: inside one cell it adds pi r^2, across one grid line its circular
// segment and the rest (one asin); across a corner, and for wider disks, the closed-form
// disk-rectangle overlap of each cell.
void add_solid_area(Field2D& solid, const GasGridSpec& g, double dx, double dy, double inv_dx, double inv_dy,
                    bool wrap, double cx, double cy, double r) {
  const CellSpan c = cells_touched(g, inv_dx, inv_dy, cx, cy, r);
  // Within one row of cells: the clamped rows must not hide a part below or above the grid.
  const bool one_row = c.j0 == c.j1 && cy - r >= c.j0 * dy && cy + r < (c.j0 + 1) * dy;
  if (one_row && c.i0 == c.i1 && c.i0 >= 0 && c.i0 < g.nx) {
    solid(c.i0, c.j0) += std::numbers::pi * r * r;
    return;
  }
  const bool across_column_line = one_row && c.i1 == c.i0 + 1;
  const bool across_row_line = c.i0 == c.i1 && c.j1 == c.j0 + 1 && cy - r >= c.j0 * dy && cy + r < (c.j1 + 1) * dy;
  if (across_column_line || across_row_line) {
    const double whole = std::numbers::pi * r * r;
    const double first =
        across_column_line ? disk_area_below(c.i1 * dx - cx, r) : disk_area_below(c.j1 * dy - cy, r);
    const int columns[2] = {wrapped_column(g, c.i0, wrap), wrapped_column(g, c.i1, wrap)};
    const int rows[2] = {c.j0, c.j1};
    const double areas[2] = {first, whole - first};
    for (int k = 0; k < 2; ++k)
      if (columns[k] >= 0) solid(columns[k], rows[k]) += areas[k];  // none beyond a side without a wrap
    return;
  }
  for (int i = c.i0; i <= c.i1; ++i) {
    const int ic = wrapped_column(g, i, wrap);
    if (ic < 0) continue;
    for (int j = c.j0; j <= c.j1; ++j)
      solid(ic, j) += disk_rectangle_overlap(cx, cy, r, i * dx, j * dy, (i + 1) * dx, (j + 1) * dy);
  }
}

}  // namespace

void compute_void_fraction(const ParticleArrays& p, PorosityModel model, GasSolver& gas, WorkerPool* pool) {
  const GasGridSpec& g = gas.grid();
  const double dx = gas.dx(), dy = gas.dy(), cell = dx * dy, inv_dx = 1.0 / dx, inv_dy = 1.0 / dy;
  const bool wrap = periodic_x(g);
  // The solid area summed per fixed part of the particles, each by the thread that computes
  // its shares (the closed-form areas are the cost), then the parts added cell by cell in
  // part order: the field does not depend on the number of threads, and no particle's
  // share crosses between the cores. The caller's fields, named through a reference: a
  // thread_local used by name inside the lambda would be each worker's own.
  thread_local std::array<Field2D, kFixedSumParts> part_fields;
  std::array<Field2D, kFixedSumParts>& solid_parts = part_fields;
  auto sum_part = [&](std::size_t part, std::size_t begin, std::size_t end) {
    Field2D& solid = solid_parts[part];
    if (solid.nx() != g.nx || solid.ny() != g.ny) solid = Field2D(g.nx, g.ny);
    solid.fill(0.0);
    for (std::size_t n = begin; n < end; ++n)
      add_solid_area(solid, g, dx, dy, inv_dx, inv_dy, wrap, p.x[n], p.y[n], p.radius[n]);
  };
  if (pool) {
    pool->for_each_fixed_part(p.size(), kFixedSumParts, sum_part);
  } else {
    for (std::size_t part = 0; part < kFixedSumParts; ++part)
      sum_part(part, p.size() * part / kFixedSumParts, p.size() * (part + 1) / kFixedSumParts);
  }

  // The parts added and converted, rows shared among the threads.
  Field2D& eps = gas.void_fraction_next();
  auto convert = [&](std::size_t row_begin, std::size_t row_end) {
    for (int j = static_cast<int>(row_begin); j < static_cast<int>(row_end); ++j)
      for (int i = 0; i < g.nx; ++i) {
        double solid = solid_parts[0](i, j);
        for (std::size_t part = 1; part < kFixedSumParts; ++part) solid += solid_parts[part](i, j);
        eps(i, j) = void_fraction_3d(std::max(0.0, 1.0 - solid / cell), model);
      }
  };
  const auto rows = static_cast<std::size_t>(g.ny);
  if (pool) pool->for_each_chunk(rows, convert, GasSolver::kMinParallelRows);
  else convert(0, rows);
}

}  // namespace riser
