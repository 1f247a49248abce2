#pragma once
// Two-way coupling between particles and gas (MODEL.md 6): the void fraction from the
// particle positions, the gas velocity interpolated to a particle from the staggered
// nodes, and the particle's reaction force returned to the same nodes with the same
// weights, so that the momentum given to the gas equals the momentum taken from the
// particles to round-off.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "engine/gas_solver.hpp"
#include "engine/floor_to_int.hpp"
#include "engine/particles.hpp"
#include "engine/vec2.hpp"
#include "engine/void_fraction.hpp"
#include "engine/worker_pool.hpp"

namespace riser {

// Bilinear weights of the four staggered nodes around a point. Weights that would fall on
// a ghost row or column, or on a face whose velocity the solver prescribes (a wall or an
// inflow, normal to it), are folded onto the nearest node the solver updates, in
// interpolation and in reaction alike: then the whole reaction reaches the gas.
struct NodeWeights {
  std::array<int, 4> i{}, j{};
  std::array<double, 4> w{};
};

// The four nodes of NodeWeights as offsets into the values of a field on the lattice
// (Field2D::values(), row by row with its ghosts), for loops over many particles that
// would otherwise repeat Field2D's index arithmetic at every node.
struct NodeStencil {
  std::array<std::uint32_t, 4> at{};
  std::array<double, 4> w{};
};

// sum_k w_k f[at_k] and f[at_k] -= w_k value, node by node in order: the arithmetic of
// interpolate_gas_velocity and add_reaction, bit for bit.
inline double interpolate(const double* field, const NodeStencil& s) {
  double v = 0.0;
  for (int k = 0; k < 4; ++k) v += s.w[k] * field[s.at[k]];
  return v;
}
inline void subtract_weighted(double* field, const NodeStencil& s, double value) {
  for (int k = 0; k < 4; ++k) field[s.at[k]] -= s.w[k] * value;
}

// A lattice of nodes at (x0 + a hx, y0 + b hy), a in [a_lo, a_hi], b in [b_lo, b_hi],
// wrapped with period wrap_a (wrap_b) where the axis is periodic (0: not).
struct NodeLattice {
  double x0, y0, inv_hx, inv_hy;
  int a_lo, a_hi, b_lo, b_hi, wrap_a, wrap_b;
  int stride;  // the row length of a field on the lattice, ghosts included
  // The lattice cell (a, b) holding (x, y) before folding, the folded columns and rows of its
  // corners and the fractions across it.
  struct Cell {
    int a, b, a0, a1, b0, b1;
    double fs, ft;
    // The bilinear weights of the corners (a0, b0), (a1, b0), (a0, b1), (a1, b1).
    std::array<double, 4> weights() const { return {(1 - fs) * (1 - ft), fs * (1 - ft), (1 - fs) * ft, fs * ft}; }
  };
  Cell cell(double x, double y) const;
  NodeWeights weights(double x, double y) const;
  NodeStencil stencil(const Cell& c) const;
};

inline NodeLattice::Cell NodeLattice::cell(double x, double y) const {
  // Bilinear weights on the lattice; indices beyond its range are folded onto its ends, or
  // wrapped on a periodic axis.
  const double s = (x - x0) * inv_hx, t = (y - y0) * inv_hy;
  const int a = floor_to_int(s), b = floor_to_int(t);
  auto fold = [](int k, int lo, int hi, int wrap) {
    if (wrap > 0) return ((k % wrap) + wrap) % wrap;
    return std::clamp(k, lo, hi);
  };
  // Two columns and two rows, folded once each, make the four nodes.
  return {a,
          b,
          fold(a, a_lo, a_hi, wrap_a),
          fold(a + 1, a_lo, a_hi, wrap_a),
          fold(b, b_lo, b_hi, wrap_b),
          fold(b + 1, b_lo, b_hi, wrap_b),
          std::clamp(s - a, 0.0, 1.0),
          std::clamp(t - b, 0.0, 1.0)};
}

inline NodeWeights NodeLattice::weights(double x, double y) const {
  const Cell c = cell(x, y);
  NodeWeights nw;
  nw.i = {c.a0, c.a1, c.a0, c.a1};
  nw.j = {c.b0, c.b0, c.b1, c.b1};
  nw.w = c.weights();
  return nw;
}

inline NodeStencil NodeLattice::stencil(const Cell& c) const {
  // Field2D's offset of (i, j): (j + 1) (nx + 2) + i + 1.
  const auto row0 = static_cast<std::uint32_t>((c.b0 + 1) * stride + 1);
  const auto row1 = static_cast<std::uint32_t>((c.b1 + 1) * stride + 1);
  const auto a0 = static_cast<std::uint32_t>(c.a0), a1 = static_cast<std::uint32_t>(c.a1);
  NodeStencil st;
  st.at = {row0 + a0, row0 + a1, row1 + a0, row1 + a1};
  st.w = c.weights();
  return st;
}

// The two staggered lattices of a grid: u nodes at (i dx, (j + 1/2) dy), v nodes at
// ((i + 1/2) dx, j dy). Built once for a loop over particles: their constants cost
// divisions and boundary lookups that one particle's weights need not repeat.
struct GasNodeLattices {
  explicit GasNodeLattices(const GasGridSpec& grid);
  NodeLattice u, v;
};

NodeWeights u_node_weights(const GasGridSpec& grid, double x, double y);
NodeWeights v_node_weights(const GasGridSpec& grid, double x, double y);

// Both lattices' weights at a point: computed once per particle and step, they serve the
// interpolation, the gradients and the reaction alike.
struct GasNodeWeights {
  NodeWeights u, v;
};
inline GasNodeWeights gas_node_weights(const GasNodeLattices& lattices, double x, double y) {
  return {lattices.u.weights(x, y), lattices.v.weights(x, y)};
}
GasNodeWeights gas_node_weights(const GasGridSpec& grid, double x, double y);

// The gas velocity at (x, y).
Vec2 interpolate_gas_velocity(const GasSolver& gas, double x, double y);
Vec2 interpolate_gas_velocity(const GasSolver& gas, const GasNodeWeights& w);

// The velocity gradients the lift forces and the torque need at (x, y), from the
// derivatives of the same bilinear interpolation: d u_y / dx (the shear of Eq. 5) and the
// vorticity (curl u)_z = d u_y/dx - d u_x/dy (Eq. 7).
struct GasGradients {
  double dvdx = 0.0;
  double vorticity = 0.0;
};
GasGradients gas_gradients(const GasSolver& gas, double x, double y);
GasGradients gas_gradients(const GasSolver& gas, const GasNodeWeights& w);
// The same from the velocity nodes of the two lattices in NodeWeights' order and their
// weights (the arithmetic both forms share).
inline GasGradients gas_gradients(const std::array<double, 4>& u_nodes, const std::array<double, 4>& wu,
                                  const std::array<double, 4>& v_nodes, const std::array<double, 4>& wv, double dx,
                                  double dy) {
  // d/dx of the bilinear v interpolation and d/dy of the bilinear u interpolation: the
  // weights (1 - fs)(1 - ft), fs (1 - ft), (1 - fs) ft, fs ft differentiate to
  // (-(1 - ft), (1 - ft), -ft, ft) / dx (and likewise in y). The fractions come back from
  // the weights: w1 + w3 = fs, w2 + w3 = ft.
  const double ft_v = wv[2] + wv[3];
  const double fs_u = wu[1] + wu[3];
  const double dvdx = ((1 - ft_v) * (v_nodes[1] - v_nodes[0]) + ft_v * (v_nodes[3] - v_nodes[2])) / dx;
  const double dudy = ((1 - fs_u) * (u_nodes[2] - u_nodes[0]) + fs_u * (u_nodes[3] - u_nodes[1])) / dy;
  return {dvdx, dvdx - dudy};
}
// The same from the force loop's flat stencils into the fields' values: bit for bit the
// gradients of the weights of the same point.
inline GasGradients gas_gradients(const double* u, const NodeStencil& su, const double* v, const NodeStencil& sv,
                                  double dx, double dy) {
  return gas_gradients({u[su.at[0]], u[su.at[1]], u[su.at[2]], u[su.at[3]]}, su.w,
                       {v[sv.at[0]], v[sv.at[1]], v[sv.at[2]], v[sv.at[3]]}, sv.w, dx, dy);
}

// Adds the reaction of a force F (N) exerted by the gas on a particle at (x, y) to the gas
// momentum source: -F w / (dx dy D) on each node, D the slab depth (MODEL.md 1).
void add_reaction(GasSolver& gas, double x, double y, Vec2 force_n, double slab_depth_m);
void add_reaction(GasSolver& gas, const GasNodeWeights& w, Vec2 force_n, double slab_depth_m);

// Fills the void fraction at the new time level from the particles (exact disk-cell areas,
// then the porosity model). Parts of particles outside the grid are ignored. A disk inside
// one cell, most of them when cells are ten diameters wide, adds pi r^2 without the
// closed-form overlap.
void compute_void_fraction(const ParticleArrays& p, PorosityModel model, GasSolver& gas,
                           WorkerPool* pool = nullptr);

}  // namespace riser
