#pragma once
// One run of a scene: the fixed external-force step of MODEL.md 3 with the collisions inside
// it processed sequentially. The step is an explicit list of stages built from the scene, so
// a scene gets only the stages it needs; each stage is timed into the profile.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/coupling.hpp"
#include "engine/event_driver.hpp"
#include "engine/gas_solver.hpp"
#include "engine/particles.hpp"
#include "engine/random.hpp"
#include "engine/scene.hpp"
#include "engine/stage_profile.hpp"
#include "engine/worker_pool.hpp"

namespace riser {

// The neighbour-cell side the engine picks when the scene leaves engine.cell_size at 0:
// about 0.4 particles per cell, never below one diameter (docs/performance.md).
double automatic_cell_size(double diameter_m, double area_fraction);

class Simulation {
 public:
  // Places the scene's initial particles (throws PlacementError if impossible).
  explicit Simulation(const Scene& scene);
  Simulation(const Scene& scene, ParticleArrays initial);
  // Continues a run from a checkpoint written by save() for this scene. Throws
  // CheckpointError if the data is damaged or belongs to another scene.
  Simulation(const Scene& scene, ByteReader& checkpoint);

  // Everything the run needs to continue exactly: particles, gas, feed, counters.
  void save(ByteWriter& w) const;

  // Advances by one dt through every stage.
  void step();
  // Steps until time() reaches t (to within half a step).
  void run_until(double t_s);

  double time() const { return static_cast<double>(steps_) * scene_.dt_s; }
  std::uint64_t steps() const { return steps_; }
  const Scene& scene() const { return scene_; }
  const ParticleArrays& particles() const { return particles_; }
  const StageProfile& profile() const { return profile_; }
  const EventCounters& event_counters() const { return driver_.counters(); }
  const EventDriver& driver() const { return driver_; }
  std::uint64_t particles_removed() const { return removed_; }
  std::uint64_t particles_fed() const { return fed_; }
  // Fed particles per second (MODEL.md 7), and the velocity they start with.
  double feed_rate_per_s() const { return feed_rate_; }
  // The gas phase, or nullptr when the scene has none.
  const GasSolver* gas() const { return gas_.get(); }
  const GasStepReport& last_gas_report() const { return gas_report_; }
  // The largest dt / tau of a particle's drag relaxation so far: how stiff the coupling was
  // (the implicit update is stable at any value; not checkpointed, a resumed run counts
  // from the resume).
  double max_drag_stiffness() const { return max_drag_stiffness_; }

  // Live changes, applied from the next step on.
  void set_collision_params(const CollisionParams& particle, const CollisionParams& wall);
  // What the desktop app changes while a run goes on (issue 6).
  struct LiveParameters {
    CollisionParams particle, wall;
    double gas_velocity_m_s = 0.0;  // superficial, at the inflow sides
    bool shear_lift = false, magnus_lift = false, fluid_torque = false;
    bool operator==(const LiveParameters&) const = default;
  };
  LiveParameters live_parameters() const;
  // Applies all of them from the next step on; the stage list follows the force switches.
  void set_live_parameters(const LiveParameters& p);

 private:
  // The parts of a checkpoint needed before construction: the particles and the settings
  // derived from the initial particles (the neighbour cells), so that they are the same.
  struct Resumed {
    Scene scene;
    ParticleArrays particles;
    ByteReader* reader;
  };
  static Resumed read_resumed(const Scene& scene, ByteReader& r);
  explicit Simulation(Resumed&& parts);

  enum class StageKind {
    external_forces,
    void_fraction,
    gas_forces,
    gas_sources,
    gas_solve,
    drag_update,
    free_flight,
    outflow,
    feed
  };
  struct Stage {
    StageKind kind;
    int profile_slot;
  };
  void build_stages();
  void apply_external_forces();
  void apply_gas_forces();
  void return_gas_sources();
  void update_drag();
  // The gas step; a pressure operator it cannot factorise stops the run as a StepFailure.
  void solve_gas();
  void remove_outflow();
  void feed_particles();
  void update_feed_velocity();
  static EventDriverSettings driver_settings(const Scene& scene, const ParticleArrays& p);

  Scene scene_;
  ParticleArrays particles_;
  EventDriver driver_;
  StageProfile profile_;
  std::vector<Stage> stages_;
  std::uint64_t steps_ = 0;
  std::uint64_t removed_ = 0;
  std::uint64_t fed_ = 0;
  std::uint64_t next_id_ = 0;
  double feed_rate_ = 0.0;      // particles per second
  double feed_due_ = 0.0;       // particles owed, the fractional remainder carried over
  double feed_velocity_ = 0.0;  // m/s, upward
  double feed_band_ = 0.0;      // m
  Random feed_rng_{0};
  std::unique_ptr<GasSolver> gas_;
  GasStepReport gas_report_;
  // What the particles deposit on the gas in one step, from gas_forces to gas_sources:
  // summed per part of the particle slots by the thread that computed their forces (data
  // kept per particle would cross between the cores twice a step), then the parts added in
  // order. The parts are fixed (kFixedSumParts), not one per thread, so that the sums do
  // not depend on the number of threads. Fields a scene does not use stay empty.
  struct PartDeposits {
    std::vector<double> drag_u, drag_v;  // the implicit drag, coefficient and source interleaved (deposit_drag)
    Field2D force_u, force_v;                // the lift forces' reaction
    void prepare_for(const GasSolver& gas, bool drag, bool lift);
  };
  std::array<PartDeposits, kFixedSumParts> deposits_;
  // Per particle slot, from gas_forces to drag_update: the weight w = c / (1 + c) of the new
  // gas in its new velocity, c = dt k / m of its drag this step.
  std::vector<double> drag_weight_;
  // And the nodes its gas velocity was interpolated from.
  struct DragStencils {
    NodeStencil u, v;
  };
  std::vector<DragStencils> drag_stencils_;
  // Per part of the force loop: its stiffest particle's dt / tau of the drag.
  std::array<double, kFixedSumParts> stiffest_{};
  std::vector<double> voidage_;                    // per gas cell: eps^-2.7, row by row
  std::vector<std::vector<std::size_t>> leaving_;  // per part: slots past an outflow side
  double max_drag_stiffness_ = 0.0;          // the largest seen by this process
  std::unique_ptr<WorkerPool> pool_;
};

}  // namespace riser
