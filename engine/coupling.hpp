#pragma once
// Two-way coupling between particles and gas (MODEL.md 6): the void fraction from the
// particle positions, the gas velocity interpolated to a particle from the staggered
// nodes, and the particle's reaction returned to the nodes the solver updates, so that
// the momentum given to the gas equals the momentum taken from the particles to round-off.
//
// What a particle feels honours the gas boundary conditions (docs/model.md, "Coupling"):
// the interpolation reads the ghost nodes and prescribed faces as the solver keeps them
// (v_ghost = -v_first at a no-slip wall, zero normal velocity on a wall face, the inlet's
// velocity on the inflow face), so the tangential velocity falls to zero at a wall and the
// gradients are right in the half-cells next to it. The reaction of a ghost or prescribed
// node is folded onto the solved node it is made from.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <emmintrin.h>

#include "engine/floor_to_int.hpp"
#include "engine/gas_solver.hpp"
#include "engine/particles.hpp"
#include "engine/vec2.hpp"
#include "engine/void_fraction.hpp"
#include "engine/wall_interpolation.hpp"
#include "engine/worker_pool.hpp"

namespace riser {

// The four staggered nodes around a point as (i, j) of the field, ghosts included, and
// their bilinear weights (which sum to 1).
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

// sum_k w_k f[at_k]: the interpolation from a stencil.
inline double interpolate(const double* field, const NodeStencil& s) {
  double v = 0.0;
  for (int k = 0; k < 4; ++k) v += s.w[k] * field[s.at[k]];
  return v;
}

// Where a stencil's nodes send what is deposited on them: node k's value is
// alpha_k times the value of the solved node at target_k, plus a part the solver
// prescribes (alpha_k = 1, target_k = at_k for a node the solver updates; -1 for a
// no-slip wall's ghost, 0 for a prescribed face, +1 for a copied ghost).
struct DepositStencil {
  std::array<std::uint32_t, 4> target{};
  std::array<double, 4> alpha{};
};

// One axis of a lattice: nodes at origin + k h. The field stores k in [stored_lo,
// stored_hi] (one ghost beyond each end); the solver updates k in [solved_lo, solved_hi]
// (empty when solved_lo > solved_hi). A stored node below solved_lo holds alpha_lo times
// node solved_lo plus a prescribed part, likewise above; a periodic axis wraps k by wrap.
struct LatticeAxis {
  double origin = 0.0, inv_h = 1.0;
  int stored_lo = 0, stored_hi = 0, solved_lo = 0, solved_hi = 0;
  double alpha_lo = 1.0, alpha_hi = 1.0;
  int wrap = 0;  // period (0: not periodic)

  // The stored node k is made from: the solved node and the factor.
  int target(int k) const { return solved_lo > solved_hi ? std::clamp(k, stored_lo, stored_hi) : std::clamp(k, solved_lo, solved_hi); }
  double alpha(int k) const {
    if (solved_lo > solved_hi) return 0.0;
    return k < solved_lo ? alpha_lo : (k > solved_hi ? alpha_hi : 1.0);
  }
};

// A lattice of nodes on both axes with the row length of its field (ghosts included).
struct NodeLattice {
  LatticeAxis x, y;
  int stride = 0;
  // false: a point beyond the solved nodes reads and deposits on the nearest solved ones
  // instead of the ghosts (WallInterpolation::nearest_node).
  bool ghosts = true;
  // The lattice cell holding a point: its lower corner (a, b), wrapped on a periodic axis,
  // the corner above (a1, b1), and the fractions across it, clamped to the stored nodes for
  // points beyond them.
  struct Cell {
    int a, b, a1, b1;
    double fs, ft;
    // The bilinear weights of the corners (a, b), (a1, b), (a, b1), (a1, b1).
    std::array<double, 4> weights() const { return {(1 - fs) * (1 - ft), fs * (1 - ft), (1 - fs) * ft, fs * ft}; }
  };
  Cell cell(double px, double py) const;
  NodeWeights weights(double px, double py) const;
  // The corners as offsets into the field's values: what the interpolation reads.
  NodeStencil stencil(const Cell& c) const;
  // Whether all four corners are nodes the solver updates (then the deposit goes to the
  // corners themselves with alpha 1): true for nearly every particle.
  bool solved(const Cell& c) const {
    // Without branches: the corners lie in order along each axis (a periodic one wraps,
    // and all its nodes are solved).
    auto in = [](const LatticeAxis& ax, int lo, int hi) {
      return (ax.wrap > 0) | ((lo >= ax.solved_lo) & (hi <= ax.solved_hi));
    };
    return (!ghosts) | (in(x, c.a, c.a1) & in(y, c.b, c.b1));
  }
  DepositStencil deposit(const Cell& c) const;
  std::uint32_t offset(int i, int j) const { return static_cast<std::uint32_t>((j + 1) * stride + i + 1); }
};

inline NodeLattice::Cell NodeLattice::cell(double px, double py) const {
  auto along = [](const LatticeAxis& ax, double p, int& lo, int& hi, double& f) {
    const double s = (p - ax.origin) * ax.inv_h;
    const int k = floor_to_int(s);
    if (ax.wrap > 0) {
      lo = ((k % ax.wrap) + ax.wrap) % ax.wrap;
      hi = lo + 1 == ax.wrap ? 0 : lo + 1;
      f = s - k;
      return;
    }
    // Points beyond the stored nodes (a particle past the outlet before its removal) take
    // the nearest stored pair's end value.
    lo = std::clamp(k, ax.stored_lo, ax.stored_hi - 1);
    hi = lo + 1;
    f = std::clamp(s - lo, 0.0, 1.0);
  };
  Cell c{};
  along(x, px, c.a, c.a1, c.fs);
  along(y, py, c.b, c.b1, c.ft);
  return c;
}

inline NodeWeights NodeLattice::weights(double px, double py) const {
  const Cell c = cell(px, py);
  NodeWeights nw;
  if (ghosts) {
    nw.i = {c.a, c.a1, c.a, c.a1};
    nw.j = {c.b, c.b, c.b1, c.b1};
  } else {
    nw.i = {x.target(c.a), x.target(c.a1), x.target(c.a), x.target(c.a1)};
    nw.j = {y.target(c.b), y.target(c.b), y.target(c.b1), y.target(c.b1)};
  }
  nw.w = c.weights();
  return nw;
}

inline NodeStencil NodeLattice::stencil(const Cell& c) const {
  NodeStencil st;
  if (ghosts) {
    st.at = {offset(c.a, c.b), offset(c.a1, c.b), offset(c.a, c.b1), offset(c.a1, c.b1)};
  } else {
    const int ta = x.target(c.a), ta1 = x.target(c.a1), tb = y.target(c.b), tb1 = y.target(c.b1);
    st.at = {offset(ta, tb), offset(ta1, tb), offset(ta, tb1), offset(ta1, tb1)};
  }
  st.w = c.weights();
  return st;
}

[[gnu::always_inline]] inline DepositStencil NodeLattice::deposit(const Cell& c) const {
  const int ta = x.target(c.a), ta1 = x.target(c.a1), tb = y.target(c.b), tb1 = y.target(c.b1);
  DepositStencil d;
  d.target = {offset(ta, tb), offset(ta1, tb), offset(ta, tb1), offset(ta1, tb1)};
  if (!ghosts) {  // the stencil reads the targets themselves
    d.alpha = {1.0, 1.0, 1.0, 1.0};
    return d;
  }
  const double xa = x.alpha(c.a), xa1 = x.alpha(c.a1), yb = y.alpha(c.b), yb1 = y.alpha(c.b1);
  d.alpha = {xa * yb, xa1 * yb, xa * yb1, xa1 * yb1};
  return d;
}

// The two staggered lattices of a grid: u nodes at (i dx, (j + 1/2) dy), v nodes at
// ((i + 1/2) dx, j dy), with what each side's boundary condition makes of the nodes beyond
// the solved ones. Built once for a loop over particles.
struct GasNodeLattices {
  explicit GasNodeLattices(const GasGridSpec& grid, WallInterpolation wall = WallInterpolation::ghost_nodes);
  NodeLattice u, v;
};

NodeWeights u_node_weights(const GasGridSpec& grid, double x, double y);
NodeWeights v_node_weights(const GasGridSpec& grid, double x, double y);

// Both lattices' weights at a point.
struct GasNodeWeights {
  NodeWeights u, v;
};
inline GasNodeWeights gas_node_weights(const GasNodeLattices& lattices, double x, double y) {
  return {lattices.u.weights(x, y), lattices.v.weights(x, y)};
}
GasNodeWeights gas_node_weights(const GasGridSpec& grid, double x, double y);

// The gas velocity at (x, y), honouring the boundary conditions through the ghost nodes.
// The gas's boundary values must be those of its current void fraction
// (GasSolver::impose_velocity_boundaries), as they are after every step.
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

// A force's reaction on one lattice: -value w_k on the solved node each corner folds onto.
inline void subtract_folded(double* field, const NodeStencil& s, const DepositStencil& d, double value) {
  for (int k = 0; k < 4; ++k) field[d.target[k]] -= s.w[k] * value;
}

// One particle's drag on one lattice, implicit in the gas's new velocity
// (docs/model.md, "Implicit momentum exchange"): the particle takes the impulse
// dt beta (u_p - v_target) with u_p = sum_k w_k f_k the interpolated new gas velocity and
// beta its drag per unit slip of the step; the gas at the solved nodes feels
// b - beta_node u_node with beta_node += w_k alpha_k beta / V on each corner's target and
// b += w_k beta (v_target - K) / V, K = sum_k w_k (f_k - alpha_k f_target_k) the part of
// u_p the boundaries prescribe. Summed over the nodes the gas then loses exactly what the
// particle gains, whatever the new velocities. `field` holds the gas velocity on the
// lattice with the boundary values of the new level; per_volume is beta / V.
//
// The two parts are deposited interleaved, node k's beta at pairs[2 k] and its b at
// pairs[2 k + 1] (offsets of the lattice's field), one 16-byte add per node;
// add_drag_pairs sums such arrays into the gas's two fields.
inline void add_pair(double* pairs, std::uint32_t node, __m128d value) {
  double* p = pairs + 2 * static_cast<std::size_t>(node);
  _mm_storeu_pd(p, _mm_add_pd(_mm_loadu_pd(p), value));
}
inline void deposit_drag(double* pairs, const double* field, const NodeStencil& s, const DepositStencil& d,
                         double per_volume, double v_target) {
  double known = 0.0;
  for (int k = 0; k < 4; ++k) known += s.w[k] * (field[s.at[k]] - d.alpha[k] * field[d.target[k]]);
  const double b = per_volume * (v_target - known);
  for (int k = 0; k < 4; ++k) add_pair(pairs, d.target[k], _mm_set_pd(s.w[k] * b, s.w[k] * d.alpha[k] * per_volume));
}
// The same for a stencil whose corners are all solved nodes (alpha 1, no prescribed part).
inline void deposit_drag_solved(double* pairs, const NodeStencil& s, double per_volume, double v_target) {
  const __m128d both = _mm_set_pd(per_volume * v_target, per_volume);
  for (int k = 0; k < 4; ++k) add_pair(pairs, s.at[k], _mm_mul_pd(_mm_set1_pd(s.w[k]), both));
}
// Sums interleaved deposits (deposit_drag), one array per part added in part order, into
// the coefficient and source fields of one lattice, and leaves the parts zero.
void add_drag_pairs(const std::vector<double*>& parts, Field2D& coefficient, Field2D& source);

// Adds the reaction of a force F (N) exerted by the gas on a particle at (x, y) to the gas's
// explicit momentum source: -F w / (dx dy D) folded onto the solved nodes, D the slab depth
// (MODEL.md 1).
void add_reaction(GasSolver& gas, double x, double y, Vec2 force_n, double slab_depth_m);
// Adds one particle's implicit drag at (x, y) to the gas (deposit_drag on both lattices):
// drag per unit slip beta_kg_s over the step, toward the particle velocity target_m_s.
void add_implicit_drag(GasSolver& gas, double x, double y, double beta_kg_s, Vec2 target_m_s, double slab_depth_m);

// Fills the void fraction at the new time level from the particles (exact disk-cell areas,
// then the porosity model). Parts of particles outside the grid are ignored. A disk inside
// one cell, most of them when cells are ten diameters wide, adds pi r^2 without the
// closed-form overlap.
void compute_void_fraction(const ParticleArrays& p, PorosityModel model, GasSolver& gas,
                           WorkerPool* pool = nullptr);

}  // namespace riser
