#include "engine/simulation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <tuple>

#include <fmt/format.h>

#include "engine/coupling.hpp"
#include "engine/floor_to_int.hpp"
#include "engine/particle_forces.hpp"
#include "engine/placement.hpp"
#include "engine/pressure_correction.hpp"
#include "engine/stability.hpp"

namespace riser {

double automatic_cell_size(double diameter_m, double area_fraction) {
  // Occupancy per cell is (4/pi) nu (L/d)^2. Larger cells mean fewer crossings but more
  // pair tests per prediction; the balance measured at area fractions 0.05 and 0.3 lies at
  // about 0.4 particles per cell (BM_GranularGasCellSweep, docs/performance.md).
  const double nu = std::max(area_fraction, 1e-6);
  const double side = diameter_m * std::sqrt(0.4 * std::numbers::pi / (4.0 * nu));
  return std::clamp(side, diameter_m, 4.0 * diameter_m) * (1.0 + 1e-12);
}

namespace {

// The last gas step's report as checkpoints hold it (format version unchanged since the
// continuity residual became a diagnostic computed when asked: it is computed on saving).
struct SavedGasReport {
  int iterations;
  double solver_residual;
  double continuity_residual;
};
static_assert(sizeof(SavedGasReport) == 24);

double largest_diameter(const ParticleArrays& p, double fallback) {
  double r = 0.0;
  for (double v : p.radius) r = std::max(r, v);
  return r > 0.0 ? 2.0 * r : fallback;
}

GasGridSpec gas_grid(const Scene& s) {
  GasGridSpec g;
  g.nx = s.gas.cells_x;
  g.ny = s.gas.cells_y;
  g.width_m = s.domain.width;
  g.height_m = s.domain.height;
  for (int side = 0; side < 4; ++side) {
    switch (s.domain.sides[side]) {
      case BoundaryKind::wall: g.sides[side] = {s.gas.walls, 0.0}; break;
      case BoundaryKind::periodic: g.sides[side] = {GasBoundaryKind::periodic, 0.0}; break;
      case BoundaryKind::inflow: g.sides[side] = {GasBoundaryKind::inflow, s.gas.inflow_velocity_m_s}; break;
      case BoundaryKind::outflow: g.sides[side] = {GasBoundaryKind::outflow, 0.0}; break;
    }
  }
  return g;
}

bool spins_can_change(const Scene& s) {
  return s.particle_collision.mu > 0.0 || s.wall_collision.mu > 0.0 ||
         (s.gas.enabled && s.forces.fluid_torque);
}

}  // namespace

EventDriverSettings Simulation::driver_settings(const Scene& scene, const ParticleArrays& p) {
  EventDriverSettings d;
  d.domain = scene.domain;
  d.particle = scene.particle_collision;
  d.wall = scene.wall_collision;
  d.remedy = scene.remedy;
  d.spin = spins_can_change(scene);
  d.prune_rebuilds = scene.engine.prune_rebuilds;
  d.look_ahead_particles = scene.engine.look_ahead_particles;
  const double dmax = largest_diameter(p, scene.particles.diameter_m);
  double nu = 0.0;
  for (double r : p.radius) nu += std::numbers::pi * r * r;
  nu /= scene.domain.area();
  d.cell_size_m = scene.engine.cell_size_m > 0.0 ? std::max(scene.engine.cell_size_m, dmax)
                                                 : automatic_cell_size(dmax, nu);
  d.max_events_per_step = scene.engine.max_events_per_step > 0
                              ? scene.engine.max_events_per_step
                              : 1000000 + 2000 * static_cast<std::uint64_t>(p.size());
  return d;
}

Simulation::Simulation(const Scene& scene) : Simulation(scene, place_initial_particles(scene)) {}

Simulation::Simulation(const Scene& scene, ParticleArrays initial)
    : scene_(scene),
      particles_(std::move(initial)),
      driver_(particles_, driver_settings(scene_, particles_)) {
  if (scene_.gas.enabled) {
    gas_ = std::make_unique<GasSolver>(gas_grid(scene_), scene_.gas.properties, scene_.gas.solver);
    // Start from the particles' void fraction and, where gas enters at the bottom, the
    // inlet's plug flow.
    compute_void_fraction(particles_, scene_.forces.porosity, *gas_);
    const bool bottom_inflow = scene_.domain.side(Side::bottom) == BoundaryKind::inflow;
    gas_->initialize({0.0, bottom_inflow ? scene_.gas.inflow_velocity_m_s : 0.0});
  }
  if (scene_.feed.mass_flux_kg_m2_s > 0.0) {
    // MODEL.md 7: G_s W D / m per second, with the slab depth D = d_p.
    const double d = scene_.particles.diameter_m;
    const double m = sphere_mass(d, scene_.particles.density_kg_m3);
    feed_rate_ = scene_.feed.mass_flux_kg_m2_s * scene_.domain.width * d / m;
    update_feed_velocity();
    feed_band_ = scene_.feed.band_height_m > 0.0 ? scene_.feed.band_height_m
                 : gas_ ? gas_->dy()
                        : 5.0 * d;
    feed_band_ = std::max(feed_band_, 1.5 * d);
    feed_rng_ = Random(scene_.seed ^ 0x9e3779b97f4a7c15ULL);
  }
  for (std::uint64_t pid : particles_.id) next_id_ = std::max(next_id_, pid + 1);
  // The gas phase, the coupling and the event driver's rebuild of every prediction share
  // their loops among threads; the events themselves run on one. Without gas or gravity
  // nothing changes every velocity, the driver rarely rebuilds and one thread is enough.
  const int threads = scene_.engine.threads > 0 ? scene_.engine.threads : WorkerPool::automatic_threads();
  const bool rebuilds_every_step = scene_.gas.enabled || scene_.has_gravity();
  pool_ = std::make_unique<WorkerPool>(rebuilds_every_step ? threads : 1);
  if (gas_) gas_->set_worker_pool(pool_.get());
  driver_.set_worker_pool(pool_.get());
  build_stages();
}

Simulation::Resumed Simulation::read_resumed(const Scene& scene, ByteReader& r) {
  r.expect_tag("simulation");
  Resumed parts{scene, {}, &r};
  parts.scene.engine.cell_size_m = r.get<double>("the neighbour-cell size");
  const auto saved_cap = r.get<std::uint64_t>("the event cap");
  if (!(parts.scene.engine.cell_size_m > 0.0) || saved_cap == 0) r.fail("the engine settings", "impossible values");
  // The automatic cap depends on the count at the start, so the saved one continues the
  // run; a cap the scene names is the same number, unless a caller lowers it (the fuzzer).
  if (parts.scene.engine.max_events_per_step == 0) parts.scene.engine.max_events_per_step = saved_cap;
  ParticleArrays& p = parts.particles;
  for (auto* v : {&p.x, &p.y, &p.vx, &p.vy, &p.omega, &p.radius, &p.mass, &p.inertia, &p.last_collision_s})
    *v = r.get_vector<double>("the particle arrays");
  p.id = r.get_vector<std::uint64_t>("the particle ids");
  const std::size_t n = p.id.size();
  for (auto* v : {&p.x, &p.y, &p.vx, &p.vy, &p.omega, &p.radius, &p.mass, &p.inertia, &p.last_collision_s})
    if (v->size() != n) r.fail("the particle arrays", "they differ in length");
  // A saved state is one that passed the step checks: inside the domain (or within a
  // diameter of it, beyond an outflow, before removal), finite velocities.
  const Domain& dom = parts.scene.domain;
  for (std::size_t i = 0; i < n; ++i) {
    const double margin = 2.0 * p.radius[i];
    const bool inside = p.x[i] >= -margin && p.x[i] <= dom.width + margin && p.y[i] >= -margin &&
                        p.y[i] <= dom.height + margin;
    if (!(p.radius[i] > 0.0) || 2.0 * p.radius[i] > parts.scene.engine.cell_size_m || !inside ||
        !(p.mass[i] > 0.0) || !(p.inertia[i] > 0.0) || !std::isfinite(p.vx[i]) || !std::isfinite(p.vy[i]) ||
        !std::isfinite(p.omega[i]) || std::isnan(p.last_collision_s[i]))
      r.fail("the particle arrays", "a particle with an impossible size, mass, position or velocity");
  }
  return parts;
}

Simulation::Simulation(const Scene& scene, ByteReader& checkpoint)
    : Simulation(read_resumed(scene, checkpoint)) {}

Simulation::Simulation(Resumed&& parts) : Simulation(parts.scene, std::move(parts.particles)) {
  ByteReader& r = *parts.reader;
  steps_ = r.get<std::uint64_t>("the step count");
  removed_ = r.get<std::uint64_t>("the removed count");
  fed_ = r.get<std::uint64_t>("the fed count");
  next_id_ = r.get<std::uint64_t>("the next particle id");
  feed_due_ = r.get<double>("the feed remainder");
  if (!feed_rng_.set_state(r.get_string("the feed random state")))
    r.fail("the feed random state", "it is not a generator state");
  driver_.restore(r);
  const bool has_gas = r.get<std::uint8_t>("the gas flag") != 0;
  if (has_gas != static_cast<bool>(gas_)) r.fail("the gas", "the scene and the checkpoint disagree on a gas phase");
  if (gas_) {
    gas_->restore(r);
    const auto saved = r.get<SavedGasReport>("the last gas report");
    gas_report_ = {saved.iterations, saved.solver_residual};
  }
}

void Simulation::save(ByteWriter& w) const {
  w.tag("simulation");
  w.put(driver_.settings().cell_size_m);
  w.put(driver_.settings().max_events_per_step);
  const ParticleArrays& p = particles_;
  for (const auto* v : {&p.x, &p.y, &p.vx, &p.vy, &p.omega, &p.radius, &p.mass, &p.inertia, &p.last_collision_s})
    w.put_vector(*v);
  w.put_vector(p.id);
  w.put(steps_);
  w.put(removed_);
  w.put(fed_);
  w.put(next_id_);
  w.put(feed_due_);
  w.put_string(feed_rng_.state());
  driver_.save(w);
  w.put<std::uint8_t>(gas_ ? 1 : 0);
  if (gas_) {
    gas_->save(w);
    w.put(SavedGasReport{gas_report_.iterations, gas_report_.solver_residual,
                         gas_->continuity_residual(scene_.dt_s)});
  }
}

void Simulation::update_feed_velocity() {
  if (scene_.feed.velocity_m_s) {
    feed_velocity_ = *scene_.feed.velocity_m_s;
    return;
  }
  // MODEL.md 7 decision: the uniform-flow estimate u_gas - u_t.
  const double d = scene_.particles.diameter_m;
  const GasState air{scene_.gas.properties.density(), scene_.gas.properties.viscosity_pa_s};
  const double g = std::abs(scene_.gravity_m_s2.y);
  feed_velocity_ = scene_.gas.inflow_velocity_m_s -
                   (g > 0.0 ? terminal_velocity(d, scene_.particles.density_kg_m3, g, air) : 0.0);
}

void Simulation::build_stages() {
  stages_.clear();
  // MODEL.md 3: (1) gas, (2) external forces, (3) free flight with collisions, (4) feed and
  // removal, with (1) and (2) solved together for the drag (docs/model.md, "The step").
  // Stages a scene does not need are left out.
  auto add = [&](StageKind kind, const char* name) { stages_.push_back({kind, profile_.add_stage(name)}); };
  const bool gas_forces = gas_ && (scene_.forces.drag || scene_.forces.needs_gradients());
  if (scene_.has_gravity()) add(StageKind::external_forces, "external_forces");
  if (gas_) add(StageKind::void_fraction, "void_fraction");
  // Every force of the gas at the present slip, and what the particles deposit on the gas.
  if (gas_forces) add(StageKind::gas_forces, "gas_forces");
  if (gas_forces && scene_.forces.two_way) add(StageKind::gas_sources, "gas_sources");
  if (gas_) add(StageKind::gas_solve, "gas_solve");
  // The particles' side of the implicit drag, from the new gas.
  if (gas_ && scene_.forces.drag) add(StageKind::drag_update, "drag_update");
  add(StageKind::free_flight, "free_flight");
  if (scene_.domain.has_outflow()) add(StageKind::outflow, "outflow");
  if (feed_rate_ > 0.0) add(StageKind::feed, "feed");
}

void Simulation::step() {
  const double t_end = static_cast<double>(steps_ + 1) * scene_.dt_s;
  for (const Stage& s : stages_) {
    StageTimer timer(profile_, s.profile_slot);
    switch (s.kind) {
      case StageKind::external_forces: apply_external_forces(); break;
      case StageKind::void_fraction:
        compute_void_fraction(particles_, scene_.forces.porosity, *gas_, pool_.get());
        break;
      case StageKind::gas_forces: apply_gas_forces(); break;
      case StageKind::gas_sources: return_gas_sources(); break;
      case StageKind::gas_solve: solve_gas(); break;
      case StageKind::drag_update: update_drag(); break;
      case StageKind::free_flight: driver_.advance_to(t_end); break;
      case StageKind::outflow: remove_outflow(); break;
      case StageKind::feed: feed_particles(); break;
    }
  }
  ++steps_;
  // Garbage must not propagate: stop at the first step that leaves a non-finite or
  // non-physical state, and say where (engine/stability.hpp).
  if (auto unstable = find_instability(*this, pool_.get())) throw StepFailure("the state went unstable " + *unstable);
}

void Simulation::solve_gas() {
  try {
    gas_report_ = gas_->step(scene_.dt_s, scene_.gravity_m_s2);
  } catch (const PressureOperatorError& e) {
    // Every value was finite at the last step's check, yet the drag or the gas now holds
    // one that is not: a speed so large that its square overflows.
    throw StepFailure(fmt::format("the gas step failed at t = {:g} s: {}; {}", time(), e.what(),
                                  describe_fastest_particle(*this)));
  }
}

void Simulation::run_until(double t_s) {
  const auto target = static_cast<std::uint64_t>(std::llround(t_s / scene_.dt_s));
  while (steps_ < target) step();
}

void Simulation::apply_external_forces() {
  // MODEL.md 3 step 2: explicit first-order velocity update, m dv/dt = m g (Eq. 1).
  const double gx = scene_.gravity_m_s2.x * scene_.dt_s;
  const double gy = scene_.gravity_m_s2.y * scene_.dt_s;
  double* vx = particles_.vx.data();
  double* vy = particles_.vy.data();
  const std::size_t n = particles_.size();
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += gx;
    vy[i] += gy;
  }
  if (n > 0) driver_.invalidate();
}

void Simulation::apply_gas_forces() {
  // MODEL.md 4, Eq. 1 with Eqs. 2, 5, 6 and 8, the gas velocity interpolated to each
  // particle (MODEL.md 6) and eps of the particle's gas cell. The drag is implicit in the
  // new gas and particle velocities (docs/model.md, "Implicit momentum exchange"): here,
  // before the gas step, each particle's drag per unit slip k is taken at its present slip,
  // the lift forces move it explicitly to v~ = v + dt F_lift / m (gravity has already), and
  // its drag is deposited on the gas as b - beta u^{n+1}; update_drag then gives it
  // v' = (v~ + c u') / (1 + c), c = dt k / m, from the new gas u' (backward Euler for both
  // phases). The impulse it takes, dt beta (u' - v~) with beta = k / (1 + c), is then
  // exactly what the gas loses.
  GasSolver& gas = *gas_;
  gas.impose_velocity_boundaries();
  const GasState state{scene_.gas.properties.density(), scene_.gas.properties.viscosity_pa_s};
  const Field2D& eps = gas.void_fraction_next();
  const int nx = gas.grid().nx, ny = gas.grid().ny;
  const double dt = scene_.dt_s;
  const ForceSpec& forces = scene_.forces;
  const GasNodeLattices lattices(gas.grid(), scene_.forces.wall_interpolation);
  const double gas_dx = gas.dx(), gas_dy = gas.dy();
  const double cell_area = gas_dx * gas_dy;
  const double* gas_u = gas.u().values().data();
  const double* gas_v = gas.v().values().data();
  const bool reaction = scene_.forces.two_way;
  const bool lift = forces.shear_lift || forces.magnus_lift;
  // The riser's beads are all alike: their mass and slab volume's reciprocals once.
  const double common_diameter = scene_.particles.diameter_m;
  const double common_mass = sphere_mass(common_diameter, scene_.particles.density_kg_m3);
  const double inv_common_mass = 1.0 / common_mass, inv_common_volume = 1.0 / (cell_area * common_diameter);
  drag_weight_.resize(particles_.size());
  if (forces.drag) drag_stencils_.resize(particles_.size());
  if (forces.drag) {
    // Eq. 2's voidage function of every gas cell, once per step, rows shared among the
    // threads: particles met in slot order change cells too often for a cache of one.
    voidage_.resize(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
    pool_->for_each_chunk(
        static_cast<std::size_t>(ny),
        [&](std::size_t row_begin, std::size_t row_end) {
          for (std::size_t j = row_begin; j < row_end; ++j)
            voidage_functions(eps.row(static_cast<int>(j)), &voidage_[j * static_cast<std::size_t>(nx)],
                              static_cast<std::size_t>(nx));
        },
        GasSolver::kMinParallelRows);
  }
  // Each particle's force depends on its own state and the gas alone: the loop is shared
  // among the threads, each writing only its own particles and its part's deposits.
  pool_->for_each_fixed_part(particles_.size(), kFixedSumParts, [&](std::size_t part, std::size_t begin,
                                                                    std::size_t end) {
    PartDeposits& dep = deposits_[part];
    double stiffest = 0.0;  // the largest dt / tau of the part's particles
    if (reaction) dep.prepare_for(gas, forces.drag, lift);
    double* drag_u = dep.drag_u.data();
    double* drag_v = dep.drag_v.data();
    double* force_u = dep.force_u.values().data();
    double* force_v = dep.force_v.values().data();
    // In blocks, one pass per part: each particle's force is a long chain of dependent
    // latencies (a square root, a log and an exp, two divisions), and a pass over a block
    // lets the core overlap the chains of many particles and take the drag coefficients'
    // powers two at a time (drag_coefficients).
    constexpr std::size_t kBlock = 64;
    struct Slip {
      NodeLattice::Cell u_cell, v_cell;
      NodeStencil u_nodes, v_nodes;
      Vec2 w;
      double speed, eps, voidage, diameter;
      bool u_solved, v_solved;  // all four corners nodes the solver updates
    };
    std::array<Slip, kBlock> block;
    for (std::size_t b = begin; b < end; b += kBlock) {
      const std::size_t n = std::min(kBlock, end - b);
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = b + k;
        const double x = particles_.x[i], y = particles_.y[i];
        Slip& s = block[k];
        const NodeLattice::Cell& u_cell = s.u_cell = lattices.u.cell(x, y);
        const NodeLattice::Cell& v_cell = s.v_cell = lattices.v.cell(x, y);
        // The gas cell holding the particle: the u lattice's columns and the v lattice's
        // rows are the cells' (both start at 0).
        const int ci = std::clamp(u_cell.a, 0, nx - 1);
        const int cj = std::clamp(v_cell.b, 0, ny - 1);
        s.diameter = 2.0 * particles_.radius[i];
        s.eps = eps(ci, cj);
        s.u_nodes = lattices.u.stencil(u_cell);
        s.v_nodes = lattices.v.stencil(v_cell);
        s.u_solved = lattices.u.solved(u_cell);
        s.v_solved = lattices.v.solved(v_cell);
        s.w = Vec2{interpolate(gas_u, s.u_nodes), interpolate(gas_v, s.v_nodes)} -
              Vec2{particles_.vx[i], particles_.vy[i]};
        s.speed = norm(s.w);
        s.voidage = forces.drag ? voidage_[static_cast<std::size_t>(cj * nx + ci)] : 1.0;
      }
      std::array<double, kBlock> drag_coefficient;
      if (forces.drag) {
        std::array<double, kBlock> re;
        for (std::size_t k = 0; k < n; ++k) re[k] = particle_reynolds(block[k].eps, block[k].speed, block[k].diameter, state);
        drag_coefficients(re.data(), drag_coefficient.data(), n);
      }
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = b + k;
        const Slip& s = block[k];
        const double d = s.diameter, e = s.eps;
        const Vec2 slip = s.w;
        // One division for the stiffness and the update, none for the riser's equal beads.
        const double inv_m = particles_.mass[i] == common_mass ? inv_common_mass : 1.0 / particles_.mass[i];
        Vec2 f_lift;
        if (forces.needs_gradients()) {
          // Gradients only when a lift force or the torque is on (skip what is unused).
          const GasGradients grad = gas_gradients(gas_u, s.u_nodes, gas_v, s.v_nodes, gas_dx, gas_dy);
          // Eq. 7: omega_r = omega - (1/2) curl u.
          const double omega_r = particles_.omega[i] - 0.5 * grad.vorticity;
          if (forces.shear_lift) f_lift += shear_lift_force(slip, grad.dvdx, e, d, state);
          if (forces.magnus_lift) f_lift += magnus_force(slip, omega_r, e, d, state);
          if (forces.fluid_torque)
            particles_.omega[i] += dt * fluid_torque(omega_r, d, state) / particles_.inertia[i];
        }
        // v~: every force but the drag, explicitly.
        const double dt_over_m = dt * inv_m;
        const Vec2 target{particles_.vx[i] + dt_over_m * f_lift.x, particles_.vy[i] + dt_over_m * f_lift.y};
        particles_.vx[i] = target.x;
        particles_.vy[i] = target.y;
        double new_gas_weight = 0.0;
        if (forces.drag) {
          // Eq. 2's force per unit slip; at zero slip its limit, Stokes' law with the voidage.
          const double k_slip = s.speed > 0.0 ? drag_per_slip_given(drag_coefficient[k], s.speed, s.voidage, d, state)
                                              : stokes_drag_per_slip(e, s.voidage, d, state);
          const double c = dt * k_slip * inv_m;  // dt / tau of the particle's own relaxation
          stiffest = std::max(stiffest, c);
          const double keep = 1.0 / (1.0 + c);
          // v' = v~ + w (u' - v~), w = c / (1 + c): the particle takes m w (u' - v~), which is
          // dt beta (u' - v~) with beta = k / (1 + c), what the gas is given below.
          new_gas_weight = c * keep;
          if (reaction) {
            const double per_volume = k_slip * keep * (d == common_diameter ? inv_common_volume : 1.0 / (cell_area * d));
            if (s.u_solved) {
              deposit_drag_solved(drag_u, s.u_nodes, per_volume, target.x);
            } else {
              deposit_drag(drag_u, gas_u, s.u_nodes, lattices.u.deposit(s.u_cell), per_volume, target.x);
            }
            if (s.v_solved) {
              deposit_drag_solved(drag_v, s.v_nodes, per_volume, target.y);
            } else {
              deposit_drag(drag_v, gas_v, s.v_nodes, lattices.v.deposit(s.v_cell), per_volume, target.y);
            }
          }
        }
        drag_weight_[i] = new_gas_weight;
        if (forces.drag) drag_stencils_[i] = {s.u_nodes, s.v_nodes};
        if (reaction && lift) {
          const double per_volume = 1.0 / (cell_area * d);
          subtract_folded(force_u, s.u_nodes, lattices.u.deposit(s.u_cell), f_lift.x * per_volume);
          subtract_folded(force_v, s.v_nodes, lattices.v.deposit(s.v_cell), f_lift.y * per_volume);
        }
      }
    }
    stiffest_[part] = stiffest;
  });
  // The largest dt / tau of the particles' own relaxation: no longer a limit (the update is
  // implicit), kept as the measure of how stiff the coupling was.
  for (double part : stiffest_) max_drag_stiffness_ = std::max(max_drag_stiffness_, part);
  if (!particles_.empty()) driver_.invalidate();
}

void Simulation::PartDeposits::prepare_for(const GasSolver& gas, bool drag, bool lift) {
  // Sized once (zeros); return_gas_sources leaves them zero after adding them up.
  const std::size_t pairs_u = drag ? 2 * gas.u().values().size() : 0, pairs_v = drag ? 2 * gas.v().values().size() : 0;
  if (drag_u.size() != pairs_u) drag_u.assign(pairs_u, 0.0);
  if (drag_v.size() != pairs_v) drag_v.assign(pairs_v, 0.0);
  for (auto [field, like] : {std::pair{&force_u, &gas.u()}, std::pair{&force_v, &gas.v()}}) {
    if (!lift) {
      *field = Field2D();
    } else if (field->nx() != like->nx() || field->ny() != like->ny()) {
      *field = Field2D(like->nx(), like->ny());
    }
  }
}

void Simulation::return_gas_sources() {
  // MODEL.md 6: each particle's drag and lift on the gas nodes, summed by gas_forces per part
  // of the slots in slot order; the parts are added here in part order (the same sums on
  // any number of threads), and left zero for the next step in the same pass. A field no
  // part used is zero.
  GasSolver& gas = *gas_;
  for (const bool on_u : {true, false}) {
    Field2D& coefficient = on_u ? gas.drag_coefficient_x() : gas.drag_coefficient_y();
    Field2D& source = on_u ? gas.drag_source_x() : gas.drag_source_y();
    std::vector<double*> parts;
    for (PartDeposits& d : deposits_) {
      std::vector<double>& pairs = on_u ? d.drag_u : d.drag_v;
      if (pairs.size() == 2 * coefficient.values().size()) parts.push_back(pairs.data());
    }
    if (parts.size() == kFixedSumParts) {
      add_drag_pairs(parts, coefficient, source);
    } else {
      coefficient.fill(0.0);
      source.fill(0.0);
    }
  }
  auto add_parts = [&](Field2D& into, Field2D PartDeposits::*member) {
    std::vector<double>& out = into.values();
    std::array<double*, kFixedSumParts> parts;
    for (std::size_t p = 0; p < kFixedSumParts; ++p) {
      std::vector<double>& v = (deposits_[p].*member).values();
      if (v.size() != out.size()) {
        std::fill(out.begin(), out.end(), 0.0);
        return;
      }
      parts[p] = v.data();
    }
    for (std::size_t k = 0; k < out.size(); ++k) {
      double sum = parts[0][k];
      parts[0][k] = 0.0;
      for (std::size_t p = 1; p < kFixedSumParts; ++p) {
        sum += parts[p][k];
        parts[p][k] = 0.0;
      }
      out[k] = sum;
    }
  };
  add_parts(gas.source_x(), &PartDeposits::force_u);
  add_parts(gas.source_y(), &PartDeposits::force_v);
}

void Simulation::update_drag() {
  // The particles' side of the implicit drag (apply_gas_forces): v' = v~ + w (u' - v~),
  // w = c / (1 + c), with u' the new gas velocity at the particle from the stencils the
  // deposit used (the particles have not moved since).
  const GasSolver& gas = *gas_;
  const double* gas_u = gas.u().values().data();
  const double* gas_v = gas.v().values().data();
  pool_->for_each_chunk(particles_.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const DragStencils& st = drag_stencils_[i];
      const double ux = interpolate(gas_u, st.u), uy = interpolate(gas_v, st.v);
      const double w = drag_weight_[i];
      particles_.vx[i] += w * (ux - particles_.vx[i]);
      particles_.vy[i] += w * (uy - particles_.vy[i]);
    }
  });
  if (!particles_.empty()) driver_.invalidate();
}

void Simulation::remove_outflow() {
  // MODEL.md 7: particles whose centre has crossed an outflow side leave at the end of the step.
  const Domain& d = scene_.domain;
  auto beyond = [&](std::size_t i) {
    return (d.side(Side::left) == BoundaryKind::outflow && particles_.x[i] < 0.0) ||
           (d.side(Side::right) == BoundaryKind::outflow && particles_.x[i] > d.width) ||
           (d.side(Side::bottom) == BoundaryKind::outflow && particles_.y[i] < 0.0) ||
           (d.side(Side::top) == BoundaryKind::outflow && particles_.y[i] > d.height);
  };
  // Found by the threads, each over the slots its loops wrote, then removed from the last
  // down: a slot refilled from the end takes a particle already kept, so the same ones go.
  leaving_.resize(static_cast<std::size_t>(pool_->threads()));
  for (auto& found : leaving_) found.clear();  // a short loop runs as part 0 alone
  pool_->for_each_part(particles_.size(), [&](std::size_t part, std::size_t begin, std::size_t end) {
    std::vector<std::size_t>& found = leaving_[part];
    for (std::size_t i = begin; i < end; ++i)
      if (beyond(i)) found.push_back(i);
  });
  bool any = false;
  for (std::size_t part = leaving_.size(); part-- > 0;) {
    const std::vector<std::size_t>& found = leaving_[part];
    for (std::size_t k = found.size(); k-- > 0;) {
      particles_.swap_remove(found[k]);
      ++removed_;
      any = true;
    }
  }
  if (any) driver_.invalidate();
}

void Simulation::feed_particles() {
  // MODEL.md 7: random places in the bottom band, clear of the walls and of every particle;
  // a particle that finds no room this step stays owed and is fed in a later step.
  feed_due_ += feed_rate_ * scene_.dt_s;
  const auto owed = static_cast<std::uint64_t>(std::floor(feed_due_));
  if (owed == 0) return;
  const double d = scene_.particles.diameter_m, r = 0.5 * d;
  const Domain& dom = scene_.domain;
  // Everything that could touch the band: the particles below its top plus one diameter.
  std::vector<Vec2> near;
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (particles_.y[i] < feed_band_ + d) near.push_back({particles_.x[i], particles_.y[i]});
  std::uint64_t placed = 0;
  for (std::uint64_t k = 0; k < owed; ++k) {
    bool ok = false;
    for (int attempt = 0; attempt < 200 && !ok; ++attempt) {
      const Vec2 c{feed_rng_.uniform(r, dom.width - r), feed_rng_.uniform(r, feed_band_ - r)};
      ok = true;
      for (const Vec2& q : near) {
        const Vec2 sep = dom.minimum_image(c.x - q.x, c.y - q.y);
        // A hair of clearance, so that a fresh particle never starts in contact.
        if (dot(sep, sep) < d * d * (1.0 + 1e-9)) {
          ok = false;
          break;
        }
      }
      if (ok) {
        particles_.add(next_id_++, c.x, c.y, 0.0, feed_velocity_, 0.0, d, scene_.particles.density_kg_m3);
        near.push_back(c);
        ++placed;
      }
    }
    if (!ok) break;  // the band is full: the rest stay owed
  }
  feed_due_ -= static_cast<double>(placed);
  fed_ += placed;
  if (placed > 0) driver_.invalidate();
}

Simulation::LiveParameters Simulation::live_parameters() const {
  return {scene_.particle_collision, scene_.wall_collision, scene_.gas.inflow_velocity_m_s,
          scene_.forces.shear_lift, scene_.forces.magnus_lift, scene_.forces.fluid_torque};
}

void Simulation::set_live_parameters(const LiveParameters& p) {
  set_collision_params(p.particle, p.wall);
  if (gas_ && p.gas_velocity_m_s != scene_.gas.inflow_velocity_m_s) {
    scene_.gas.inflow_velocity_m_s = p.gas_velocity_m_s;
    gas_->set_inflow_velocity(p.gas_velocity_m_s);
    if (feed_rate_ > 0.0) update_feed_velocity();
  }
  ForceSpec& f = scene_.forces;
  if (f.shear_lift != p.shear_lift || f.magnus_lift != p.magnus_lift || f.fluid_torque != p.fluid_torque) {
    f.shear_lift = p.shear_lift;
    f.magnus_lift = p.magnus_lift;
    f.fluid_torque = p.fluid_torque;
    driver_.set_spin(spins_can_change(scene_));
    build_stages();
  }
}

void Simulation::set_collision_params(const CollisionParams& particle, const CollisionParams& wall) {
  scene_.particle_collision = particle;
  scene_.wall_collision = wall;
  driver_.set_particle_params(particle);
  driver_.set_wall_params(wall);
  driver_.set_spin(spins_can_change(scene_));
}

}  // namespace riser
