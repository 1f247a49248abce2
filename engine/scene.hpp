#pragma once
// A scene: everything a run needs, as plain data with documented defaults. Scene files
// (TOML, scene_loader.hpp) fill it; tests and benchmarks may build one directly.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/collapse_remedy.hpp"
#include "engine/collision_model.hpp"
#include "engine/domain.hpp"
#include "engine/gas_solver.hpp"
#include "engine/vec2.hpp"
#include "engine/void_fraction.hpp"
#include "engine/wall_interpolation.hpp"

namespace riser {

struct InitialParticle {
  double x = 0.0, y = 0.0, vx = 0.0, vy = 0.0, omega = 0.0;  // SI
};

// Random placement: non-overlapping centres, uniform in a region, Gaussian velocities with
// the given granular temperature theta = <|v - <v>|^2>/2 (m^2/s^2) and zero mean.
struct RandomPlacement {
  double area_fraction = 0.0;  // of the region; or give count instead
  std::uint64_t count = 0;
  double temperature_m2_s2 = 0.0;
  Vec2 mean_velocity;
  // Region [x0, y0, x1, y1] in m; empty means the whole domain.
  std::optional<std::array<double, 4>> region;
};

struct ParticleSpec {
  double diameter_m = 5.0e-4;
  double density_kg_m3 = 2620.0;
  std::optional<RandomPlacement> random;
  std::vector<InitialParticle> list;  // explicit list (inline or from CSV)
};

struct OutputSpec {
  double interval_s = 0.0;            // timeseries.csv rows; 0 = first and last only
  double particles_interval_s = 0.0;  // particles_NNNNN.csv snapshots; 0 = none
  double gas_interval_s = 0.0;        // gas_NNNNN.csv fields; 0 = the final field only
  double checkpoint_interval_s = 0.0; // checkpoint.rck; 0 = only at the end and on Ctrl-C
  double paraview_interval_s = 0.0;   // particles_NNNNN.vtp, gas_NNNNN.vti and .pvd; 0 = none
  // Heights (m) between which timeseries.csv reports the pressure drop and the mean solids
  // fraction; empty: 10 % and 90 % of the domain height.
  std::optional<std::array<double, 2>> pressure_probes;
  std::filesystem::path dir;          // empty: out/<scene stem>
};

struct EngineSpec {
  double cell_size_m = 0.0;               // 0 = automatic
  std::uint64_t max_events_per_step = 0;  // 0 = automatic
  int threads = 0;                        // 0 = automatic; results do not depend on it
  // After forces change every velocity, predict only the events within the step (they are
  // all the step runs). No key in a scene file: results do not depend on it, and the tests
  // check that.
  bool prune_rebuilds = true;
  // From how many particles the event loop prefetches the queue's next events (beyond
  // the caches, where it pays; docs/performance.md). No key either: it never changes results.
  std::size_t look_ahead_particles = 32768;
};

// The gas phase (MODEL.md 5). Without it particles move through vacuum, as in issue 2.
struct GasSpec {
  bool enabled = false;
  GasProperties properties;      // air at 293 K and 1.2 bar
  double inflow_velocity_m_s = 0.0;  // superficial, through every inflow side
  int cells_x = 16, cells_y = 400;   // 5 mm cells on the paper's 0.08 x 2 m riser
  GasBoundaryKind walls = GasBoundaryKind::no_slip;  // or free_slip: what "wall" sides are for the gas
  GasSolverSettings solver;
};

// Forces of the gas on the particles (MODEL.md 4, 6).
struct ForceSpec {
  bool drag = true;
  bool shear_lift = false;    // Eq. 5
  bool magnus_lift = false;   // Eqs. 6-7
  bool fluid_torque = false;  // Eq. 8
  bool needs_gradients() const { return shear_lift || magnus_lift || fluid_torque; }
  bool two_way = true;  // false: the gas does not feel the particles' reaction
  PorosityModel porosity = PorosityModel::hoomans3d;
  WallInterpolation wall_interpolation = WallInterpolation::ghost_nodes;
};

// Particle feed at the bottom (MODEL.md 7): G_s W D / m particles per second, D = d_p.
struct FeedSpec {
  double mass_flux_kg_m2_s = 0.0;  // 0: no feed
  // Initial axial velocity of fed particles; unset: u_gas - u_t (MODEL.md 7 decision).
  std::optional<double> velocity_m_s;
  // Height of the band above the bottom where new particles go; 0: the bottom row of gas
  // cells, or 5 diameters without a gas.
  double band_height_m = 0.0;
};

// Time-averaged statistics of the riser (MODEL.md 8), computed only when asked for.
struct StatisticsSpec {
  bool enabled = false;
  std::vector<double> profile_heights_m{0.2};  // lateral solids-fraction profiles
  std::optional<double> average_from_s;        // unset: the second half of the run
  double interval_s = 1e-3;                    // between samples
  int batches = 10;                            // for the error bars
  double cluster_threshold = 0.02;             // solids fraction of a cluster cell (clusters.hpp)
  // The particle-centre profiles at the same heights (particle_profiles.hpp): bins across
  // the riser and the height of the band around each height.
  double bin_width_m = 5e-4;
  double band_height_m = 0.02;
};

struct Scene {
  std::string title;
  std::string description;
  std::filesystem::path source;  // the file it came from, if any
  std::uint64_t seed = 1;
  Domain domain;
  ParticleSpec particles;
  CollisionParams particle_collision{1.0, 0.0, 0.0};
  CollisionParams wall_collision{1.0, 0.0, 0.0};
  CollapseRemedy remedy;
  Vec2 gravity_m_s2{0.0, 0.0};
  bool has_gravity() const { return gravity_m_s2.x != 0.0 || gravity_m_s2.y != 0.0; }
  double dt_s = 1.0e-4;
  double end_time_s = 1.0;
  OutputSpec output;
  EngineSpec engine;
  GasSpec gas;
  ForceSpec forces;
  FeedSpec feed;
  StatisticsSpec statistics;
};

}  // namespace riser
