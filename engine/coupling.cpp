#include "engine/coupling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace riser {
namespace {

bool periodic_x(const GasGridSpec& g) { return g.sides[0].kind == GasBoundaryKind::periodic; }

// What a side's boundary condition makes of a tangential ghost node (apply_velocity_boundaries):
// mirrored about the wall speed at a no-slip wall and at an inflow, copied at a free-slip
// wall and an outflow.
double tangential_ghost_alpha(GasBoundaryKind k) {
  return k == GasBoundaryKind::no_slip || k == GasBoundaryKind::inflow ? -1.0 : 1.0;
}

// An axis along which the side's tangential velocity lives on nodes offset half a cell from
// the sides: every node 0..n-1 is solved; one ghost beyond each end.
LatticeAxis tangential_axis(double origin, double h, int n, const GasSide& lo, const GasSide& hi) {
  LatticeAxis ax;
  ax.origin = origin;
  ax.inv_h = 1.0 / h;
  ax.stored_lo = -1;
  ax.stored_hi = n;
  ax.solved_lo = 0;
  ax.solved_hi = n - 1;
  if (lo.kind == GasBoundaryKind::periodic) {
    ax.wrap = n;
    return ax;
  }
  ax.alpha_lo = tangential_ghost_alpha(lo.kind);
  ax.alpha_hi = tangential_ghost_alpha(hi.kind);
  return ax;
}

// An axis along which the velocity normal to the sides lives on nodes 0..n at the faces: a
// face on a side is prescribed (a wall, an inflow) or solved (an outflow); one ghost beyond,
// which the solver copies from the face.
LatticeAxis normal_axis(double h, int n, const GasSide& lo, const GasSide& hi) {
  LatticeAxis ax;
  ax.origin = 0.0;
  ax.inv_h = 1.0 / h;
  ax.stored_lo = -1;
  ax.stored_hi = n + 1;
  if (lo.kind == GasBoundaryKind::periodic) {
    ax.wrap = n;
    ax.solved_lo = 0;
    ax.solved_hi = n - 1;
    return ax;
  }
  const bool out_lo = lo.kind == GasBoundaryKind::outflow, out_hi = hi.kind == GasBoundaryKind::outflow;
  ax.solved_lo = out_lo ? 0 : 1;
  ax.solved_hi = out_hi ? n : n - 1;
  ax.alpha_lo = out_lo ? 1.0 : 0.0;
  ax.alpha_hi = out_hi ? 1.0 : 0.0;
  return ax;
}

}  // namespace

GasNodeLattices::GasNodeLattices(const GasGridSpec& g, WallInterpolation wall) {
  const double dx = g.width_m / g.nx, dy = g.height_m / g.ny;
  const GasSide &left = g.sides[0], &right = g.sides[1], &bottom = g.sides[2], &top = g.sides[3];
  // The u field is (nx + 1) x ny, the v field nx x (ny + 1), each with a ghost on every side.
  u.x = normal_axis(dx, g.nx, left, right);
  u.y = tangential_axis(0.5 * dy, dy, g.ny, bottom, top);
  u.stride = g.nx + 3;
  v.x = tangential_axis(0.5 * dx, dx, g.nx, left, right);
  v.y = normal_axis(dy, g.ny, bottom, top);
  v.stride = g.nx + 2;
  u.ghosts = v.ghosts = wall == WallInterpolation::ghost_nodes;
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

void add_reaction(GasSolver& gas, double x, double y, Vec2 f, double depth) {
  // Force per unit volume once, not once per node: a division each costs more than the rest.
  const double volume = gas.dx() * gas.dy() * depth;
  const GasNodeLattices lattices(gas.grid());
  const NodeLattice::Cell cu = lattices.u.cell(x, y), cv = lattices.v.cell(x, y);
  subtract_folded(gas.source_x().values().data(), lattices.u.stencil(cu), lattices.u.deposit(cu), f.x / volume);
  subtract_folded(gas.source_y().values().data(), lattices.v.stencil(cv), lattices.v.deposit(cv), f.y / volume);
}

void add_drag_pairs(const std::vector<double*>& parts, Field2D& coefficient, Field2D& source) {
  std::vector<double>& beta = coefficient.values();
  std::vector<double>& b = source.values();
  if (parts.size() == 2) {  // the engine's two fixed parts (kFixedSumParts), in one pass
    double* p0 = parts[0];
    double* p1 = parts[1];
    for (std::size_t k = 0; k < beta.size(); ++k) {
      beta[k] = p0[2 * k] + p1[2 * k];
      b[k] = p0[2 * k + 1] + p1[2 * k + 1];
    }
    std::fill(p0, p0 + 2 * beta.size(), 0.0);
    std::fill(p1, p1 + 2 * beta.size(), 0.0);
    return;
  }
  for (std::size_t k = 0; k < beta.size(); ++k) {
    double sum_beta = 0.0, sum_b = 0.0;
    for (double* part : parts) {
      sum_beta += part[2 * k];
      sum_b += part[2 * k + 1];
      part[2 * k] = part[2 * k + 1] = 0.0;
    }
    beta[k] = sum_beta;
    b[k] = sum_b;
  }
}

void add_implicit_drag(GasSolver& gas, double x, double y, double beta, Vec2 target, double depth) {
  const double per_volume = beta / (gas.dx() * gas.dy() * depth);
  const GasNodeLattices lattices(gas.grid());
  const NodeLattice::Cell cu = lattices.u.cell(x, y), cv = lattices.v.cell(x, y);
  // Through the same interleaved deposit as a run's, added onto what the fields hold.
  for (const bool on_u : {true, false}) {
    Field2D& coefficient = on_u ? gas.drag_coefficient_x() : gas.drag_coefficient_y();
    Field2D& source = on_u ? gas.drag_source_x() : gas.drag_source_y();
    std::vector<double> pairs(2 * coefficient.values().size(), 0.0), held(pairs.size(), 0.0);
    for (std::size_t k = 0; k < coefficient.values().size(); ++k) {
      held[2 * k] = coefficient.values()[k];
      held[2 * k + 1] = source.values()[k];
    }
    const NodeLattice& lattice = on_u ? lattices.u : lattices.v;
    const NodeLattice::Cell& c = on_u ? cu : cv;
    deposit_drag(pairs.data(), (on_u ? gas.u() : gas.v()).values().data(), lattice.stencil(c), lattice.deposit(c),
                 per_volume, on_u ? target.x : target.y);
    add_drag_pairs({held.data(), pairs.data()}, coefficient, source);
  }
}

namespace {

// The cells a disk overlaps, [i0, i1] x [j0, j1] (i may leave the grid; j is clamped
// unless the grid wraps vertically).
struct CellSpan {
  int i0, i1, j0, j1;
};
CellSpan cells_touched(const GasGridSpec& g, double inv_dx, double inv_dy, double cx, double cy, double r,
                       bool wrap_y) {
  const int j0 = floor_to_int((cy - r) * inv_dy), j1 = floor_to_int((cy + r) * inv_dy);
  return {floor_to_int((cx - r) * inv_dx), floor_to_int((cx + r) * inv_dx), wrap_y ? j0 : std::max(0, j0),
          wrap_y ? j1 : std::min(g.ny - 1, j1)};
}

// A column (row) of the grid, wrapped on a periodic side, or -1 beyond a side without one.
int wrapped(int k, int n, bool wrap) {
  if (wrap) return ((k % n) + n) % n;
  return k >= 0 && k < n ? k : -1;
}

// Adds one disk's solid area to the cells it overlaps. A disk no wider than a cell touches
// at most a 2 x 2 block: inside one cell it adds pi r^2, across one grid line its circular
// segment and the rest (one asin); across a corner, and for wider disks, the closed-form
// disk-rectangle overlap of each cell. Parts beyond a side without a wrap are ignored.
void add_solid_area(Field2D& solid, const GasGridSpec& g, double dx, double dy, double inv_dx, double inv_dy,
                    bool wrap_x, bool wrap_y, double cx, double cy, double r) {
  const CellSpan c = cells_touched(g, inv_dx, inv_dy, cx, cy, r, wrap_y);
  // Within one row of cells: the clamped rows must not hide a part below or above the grid.
  const bool one_row = c.j0 == c.j1 && cy - r >= c.j0 * dy && cy + r < (c.j0 + 1) * dy;
  const int row0 = wrapped(c.j0, g.ny, wrap_y);
  if (one_row && c.i0 == c.i1 && c.i0 >= 0 && c.i0 < g.nx && row0 >= 0) {
    solid(c.i0, row0) += std::numbers::pi * r * r;
    return;
  }
  const bool across_column_line = one_row && c.i1 == c.i0 + 1;
  const bool across_row_line = c.i0 == c.i1 && c.j1 == c.j0 + 1 && cy - r >= c.j0 * dy && cy + r < (c.j1 + 1) * dy;
  if (across_column_line || across_row_line) {
    const double whole = std::numbers::pi * r * r;
    const double first =
        across_column_line ? disk_area_below(c.i1 * dx - cx, r) : disk_area_below(c.j1 * dy - cy, r);
    const int columns[2] = {wrapped(c.i0, g.nx, wrap_x), wrapped(c.i1, g.nx, wrap_x)};
    const int rows[2] = {row0, wrapped(c.j1, g.ny, wrap_y)};
    const double areas[2] = {first, whole - first};
    for (int k = 0; k < 2; ++k)
      if (columns[k] >= 0 && rows[k] >= 0) solid(columns[k], rows[k]) += areas[k];
    return;
  }
  for (int i = c.i0; i <= c.i1; ++i) {
    const int ic = wrapped(i, g.nx, wrap_x);
    if (ic < 0) continue;
    for (int j = c.j0; j <= c.j1; ++j) {
      const int jc = wrapped(j, g.ny, wrap_y);
      if (jc < 0) continue;
      solid(ic, jc) += disk_rectangle_overlap(cx, cy, r, i * dx, j * dy, (i + 1) * dx, (j + 1) * dy);
    }
  }
}

}  // namespace

void compute_void_fraction(const ParticleArrays& p, PorosityModel model, GasSolver& gas, WorkerPool* pool) {
  const GasGridSpec& g = gas.grid();
  const double dx = gas.dx(), dy = gas.dy(), cell = dx * dy, inv_dx = 1.0 / dx, inv_dy = 1.0 / dy;
  const bool wrap_x = periodic_x(g), wrap_y = g.sides[2].kind == GasBoundaryKind::periodic;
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
    for (std::size_t n = begin; n < end; ++n) {
      // Most disks lie inside one cell (the riser's cells are ten diameters wide): that
      // case here, without the call.
      const double cx = p.x[n], cy = p.y[n], r = p.radius[n];
      const int i0 = floor_to_int((cx - r) * inv_dx), i1 = floor_to_int((cx + r) * inv_dx);
      const int j0 = floor_to_int((cy - r) * inv_dy), j1 = floor_to_int((cy + r) * inv_dy);
      if (i0 == i1 && j0 == j1 && i0 >= 0 && i0 < g.nx && j0 >= 0 && j0 < g.ny && cy - r >= j0 * dy &&
          cy + r < (j0 + 1) * dy) {
        solid(i0, j0) += std::numbers::pi * r * r;
        continue;
      }
      add_solid_area(solid, g, dx, dy, inv_dx, inv_dy, wrap_x, wrap_y, cx, cy, r);
    }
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
