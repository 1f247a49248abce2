#pragma once
// The gas phase of MODEL.md 5 (paper Eqs. 9-10, Kuipers et al. 1992): volume-averaged
// continuity and momentum of a compressible, isothermal ideal gas on a staggered Cartesian
// grid, advanced with an explicit momentum predictor and an implicit pressure correction.
//
// Grid: cell (i, j) has centre ((i + 1/2) dx, (j + 1/2) dy) and holds p, rho, eps;
// u(i, j) lives on the vertical face x = i dx (i = 0..nx), v(i, j) on the horizontal face
// y = j dy (j = 0..ny). Velocities are interstitial (the superficial velocity is eps u).
#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "engine/checkpoint_io.hpp"
#include "engine/field2d.hpp"
#include "engine/vec2.hpp"
#include "engine/worker_pool.hpp"

namespace riser {

class PressureCorrection;

// Air at 293 K and 1.2 bar by default (MODEL.md 5).
struct GasProperties {
  double pressure_pa = 1.2e5;          // reference (outlet) pressure
  double temperature_k = 293.0;
  double molar_mass_kg_mol = 0.02897;
  double viscosity_pa_s = 1.81e-5;
  // rho = p M / (R T): the isothermal ideal gas.
  double compressibility() const { return molar_mass_kg_mol / (8.314462618 * temperature_k); }
  double density() const { return pressure_pa * compressibility(); }
};

enum class GasBoundaryKind {
  no_slip,    // wall; may move tangentially (a lid)
  free_slip,  // wall without shear
  inflow,     // prescribed superficial velocity normal to the side, no tangential flow
  outflow,    // prescribed pressure
  periodic,
};

struct GasSide {
  GasBoundaryKind kind = GasBoundaryKind::no_slip;
  double velocity_m_s = 0.0;  // inflow: superficial speed into the domain; no_slip: tangential wall speed
};

struct GasGridSpec {
  int nx = 16, ny = 400;
  double width_m = 0.08, height_m = 2.0;
  std::array<GasSide, 4> sides{};  // left, right, bottom, top (as Side)
};

enum class ConvectionScheme { upwind, van_leer };

// The value carried across a face by a mass flux (MODEL.md 5): upwind of the flux, with
// van Leer's limiter over the upwind cell's far neighbour. m2, m1 | p1, p2 are the values
// on the face's minus and plus sides, nearest inside. The selected form decides both the
// flux's sign and the limiter's test without a branch (SSE2 masks): across the riser
// they are coin tosses, about two mispredictions per face, most of the momentum
// predictor's time otherwise; the same arithmetic, so the same value bit for bit.
double upwind_face_value(double flux, double m2, double m1, double p1, double p2, ConvectionScheme scheme);
double upwind_face_value_selected(double flux, double m2, double m1, double p1, double p2, ConvectionScheme scheme);
// Two faces at once, one in each lane of an SSE2 register: upwind_face_value_selected of
// each, bit for bit (the same operations lane by lane), at the cost of about one (a face's
// division, most of its cost, shares the instruction).
struct FacePair {
  double first, second;
};
FacePair upwind_face_values_selected(FacePair flux, FacePair m2, FacePair m1, FacePair p1, FacePair p2,
                                     ConvectionScheme scheme);

struct GasSolverSettings {
  double tolerance = 1e-4;  // relative residual the pressure-correction solve must reach (docs/performance.md)
  ConvectionScheme convection = ConvectionScheme::van_leer;
};

struct GasStepReport {
  int iterations = 0;            // triangular solve pairs of the pressure correction
  double solver_residual = 0.0;  // its relative residual
};

class GasSolver {
 public:
  GasSolver(const GasGridSpec& grid, const GasProperties& gas, const GasSolverSettings& settings);
  ~GasSolver();
  GasSolver(GasSolver&&) noexcept;
  GasSolver& operator=(GasSolver&&) noexcept;

  // One step of dt with gravity g; uses the void fraction set for the new time level and
  // the momentum sources (N/m^3, on the u and v faces) from the particles.
  GasStepReport step(double dt_s, Vec2 gravity_m_s2);

  // Sets the initial state: the void fraction from void_fraction_next() and a uniform
  // superficial velocity (the plug flow of an inlet) in every interior face.
  void initialize(Vec2 superficial_velocity_m_s);

  // The void fraction at the new time level (cell-centred); defaults to 1.
  Field2D& void_fraction_next() { return eps_next_; }
  // Explicit momentum source per unit volume on u faces (x) and v faces (y): the part of
  // -S_p of Eq. 10 that does not depend on the gas velocity (the lift forces' reaction).
  Field2D& source_x() { return src_u_; }
  Field2D& source_y() { return src_v_; }
  // The particles' drag on the gas, implicit in the new velocity (docs/model.md, "Implicit
  // momentum exchange"): on each face, per unit volume, the drag is b - beta u^{n+1} with
  // beta (kg/m^3 s) the drag_coefficient and b (N/m^3) the drag_source. Filled by the
  // coupling before each step; zero for a gas alone.
  Field2D& drag_coefficient_x() { return beta_u_; }
  Field2D& drag_coefficient_y() { return beta_v_; }
  Field2D& drag_source_x() { return drag_u_; }
  Field2D& drag_source_y() { return drag_v_; }
  // Sets the velocity boundary values (inflow faces, ghosts) for the void fraction at the
  // new time level, so that the coupling reads and deposits against the values this step
  // will keep (step() imposes the same values again).
  void impose_velocity_boundaries();

  const Field2D& u() const { return u_; }
  const Field2D& v() const { return v_; }
  const Field2D& pressure() const { return p_; }
  const Field2D& density() const { return rho_; }
  const Field2D& void_fraction() const { return eps_; }
  Field2D& u_mutable() { return u_; }
  Field2D& v_mutable() { return v_; }
  const GasGridSpec& grid() const { return grid_; }
  double dx() const { return dx_; }
  double dy() const { return dy_; }

  // Sum of eps rho over the cells, per unit slab depth (kg/m).
  double mass_per_depth() const;
  // max |discrete continuity (Eq. 9)| / (rho / dt) of the last step of length dt, as its
  // pressure correction posed it. A diagnostic, computed when asked (reports, tests),
  // not every step; valid until the next step.
  double continuity_residual(double dt) const;
  // A new superficial velocity through every inflow side, from the next step on.
  void set_inflow_velocity(double velocity_m_s) {
    for (GasSide& side : grid_.sides)
      if (side.kind == GasBoundaryKind::inflow) side.velocity_m_s = velocity_m_s;
  }

  // Checkpoints: every field of the state; restore() checks the grid matches.
  void save(ByteWriter& w) const;
  void restore(ByteReader& r);

  // Threads to share the row loops with (none: the caller alone). Results do not depend
  // on it: every row is computed alone and maxima are taken over rows.
  void set_worker_pool(WorkerPool* pool);

  // The pressure solver's work so far.
  const PressureCorrection& pressure_correction() const { return *pressure_; }

  // The largest dt for which the explicit convection and diffusion are stable.
  double stable_dt() const;

  // Grid rows below which a loop over them (here and in the coupling) stays on one thread:
  // handing fewer over costs more than they do.
  static constexpr std::size_t kMinParallelRows = 64;

 private:
  void apply_velocity_boundaries(Field2D& u, Field2D& v) const;
  void apply_scalar_boundaries(Field2D& f, bool pressure) const;
  void cache_transport_fields();
  void predict_momentum(double dt, Vec2 g, Field2D& u_star, Field2D& v_star);
  GasStepReport correct_pressure(double dt, Field2D& u_star, Field2D& v_star);
  // Runs f(row_begin, row_end) over [0, rows), shared among the pool's threads.
  template <class F>
  void for_rows(int rows, F&& f) const {
    if (!pool_) {
      f(0, rows);
      return;
    }
    pool_->for_each_chunk(
        static_cast<std::size_t>(std::max(rows, 0)),
        [&](std::size_t begin, std::size_t end) { f(static_cast<int>(begin), static_cast<int>(end)); },
        kMinParallelRows);
  }
  bool periodic_x() const { return grid_.sides[0].kind == GasBoundaryKind::periodic; }
  bool periodic_y() const { return grid_.sides[2].kind == GasBoundaryKind::periodic; }

  GasGridSpec grid_;
  GasProperties gas_;
  GasSolverSettings settings_;
  double dx_, dy_;
  Field2D p_, rho_, eps_, eps_next_, rho_old_, eps_old_;
  Field2D u_, v_, src_u_, src_v_;
  Field2D beta_u_, beta_v_, drag_u_, drag_v_;
  // Per face, (eps rho)^{n+1} / ((eps rho)^{n+1} + dt beta): how much of a pressure
  // correction's push the face keeps against the drag that holds it to its particles
  // (1 without particles). From predict_momentum to correct_pressure.
  Field2D keep_u_, keep_v_;
  Field2D u_star_, v_star_, pcor_;  // scratch of step(): predicted velocities, p'
  // Scratch of predict_momentum(), from the old level: eps rho of the cells and corners,
  // and eps times the viscous stresses (sxx, syy in the cells, sxy at the corners).
  Field2D er_cell_, er_corner_, eps_sxx_, eps_syy_, eps_sxy_;
  Eigen::VectorXd rhs_, pc_;    // scratch of correct_pressure()
  mutable std::vector<double> row_worst_;  // scratch of continuity_residual()
  WorkerPool* pool_ = nullptr;
  // The pressure-correction operator and the factorisation that preconditions it.
  std::unique_ptr<PressureCorrection> pressure_;
};

}  // namespace riser
