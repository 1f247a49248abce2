#pragma once
// The outputs of `riser run` in one directory: timeseries.csv at the scene's interval,
// particle snapshots when asked, particles.csv and summary.json at the end. Every file is
// written atomically; statistics are computed only at the instants that are recorded.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/batch_means.hpp"
#include "engine/clusters.hpp"
#include "engine/particle_profiles.hpp"
#include "engine/simulation.hpp"

namespace riser {

class RunRecorder {
 public:
  RunRecorder(std::filesystem::path dir, const Simulation& sim);
  // Continues the recording of a resumed run (the state saved by save()); writes nothing yet.
  RunRecorder(std::filesystem::path dir, const Simulation& sim, ByteReader& checkpoint);

  // The rows and the statistics gathered so far, for a checkpoint.
  void save(ByteWriter& w) const;

  // Call after every step; records a row or a snapshot when one is due.
  void after_step(const Simulation& sim);
  // Writes the final row, particles.csv and summary.json. wall_time_s is the run's duration.
  void finish(const Simulation& sim, double wall_time_s);

  const std::filesystem::path& dir() const { return dir_; }
  // When the profile averages begin (fixed when the run starts; a resumed run keeps it).
  double averaging_start_s(const Simulation& sim) const {
    return static_cast<double>(sample_from_step_) * sim.scene().dt_s;
  }

 private:
  void create_dir() const;
  void configure_intervals(const Simulation& sim);
  void record_row(const Simulation& sim);
  void write_timeseries() const;
  void write_snapshot(const Simulation& sim);
  void write_gas_fields(const Simulation& sim);

  std::filesystem::path dir_;
  std::uint64_t row_every_steps_ = 0;       // 0: first and last only
  std::uint64_t snapshot_every_steps_ = 0;  // 0: none
  std::uint64_t gas_every_steps_ = 0;       // 0: the final field only
  int gas_snapshots_ = 0;
  // Lateral profiles (MODEL.md 8): one accumulator per height, sampled from sample_from_.
  std::vector<BatchMeans> profiles_;
  std::vector<BatchMeans> axial_;  // the row-averaged solids fraction, one accumulator
  std::vector<ParticleProfile> particle_profiles_;  // from the particle centres, one per height
  // The riser's readings over the averaging window, sampled with the profiles: hold-up,
  // pressure drop, wall-layer share and its vertical velocity (kRiserMeans).
  std::vector<BatchMeans> riser_means_;
  std::uint64_t removed_at_last_row_ = 0;
  double time_at_last_row_ = 0.0;
  std::uint64_t sample_every_steps_ = 0, sample_from_step_ = 0;
  void sample_profiles(const Simulation& sim);
  std::vector<Cluster> clusters_now(const Simulation& sim) const;
  std::string clusters_csv_;                  // every cluster of every sample
  std::vector<double> wall_velocity_counts_;  // histogram of wall-cluster velocities
  static constexpr double kVelocityBin = 0.25, kVelocityMin = -5.0;
  void write_profiles(const Simulation& sim) const;
  std::uint64_t last_row_step_ = ~0ULL;
  int snapshots_ = 0;
  std::string timeseries_;
};

// What a column of timeseries.csv holds, in words and units, for the axes of a plot
// ("solids_holdup_kg_m": "solids hold-up (kg/m)"); an unknown name is returned as it is.
std::string timeseries_column_label(const std::string& column);

// particles.csv text: id, x, y, vx, vy, omega (round-trip precision).
std::string particles_csv(const ParticleArrays& p);

// Gas fields at cell centres: i, j, x, y, eps, u, v (velocities averaged from the faces), p.
std::string gas_fields_csv(const GasSolver& gas);

// The row-averaged pressure difference p(y_low) - p(y_high) (Pa) and the mean solids
// fraction 1 - eps of the cells between the two heights.
struct SectionReading {
  double pressure_drop_pa = 0.0;
  double solids_fraction = 0.0;
};
SectionReading read_section(const GasSolver& gas, double y_low, double y_high);

// The heights of the section a riser's pressure drop is read across: output.pressure_probes,
// or 10 % and 90 % of the domain's height (m).
std::array<double, 2> pressure_probes(const Scene& scene);

// What the riser's time series report at an instant, both timeseries.csv and the app's
// live plots: read_section between the scene's probes, and the solids hold-up, the mass of
// the particles per unit slab depth (one diameter), kg/m. The simulation must have gas.
struct RiserReading {
  SectionReading section;
  double solids_holdup_kg_m = 0.0;
};
RiserReading read_riser(const Simulation& sim);

// The solids fraction 1 - eps of each column of gas cells at height y (linear between the
// rows of cell centres around it).
std::vector<double> lateral_profile(const GasSolver& gas, double y);

// The solids fraction averaged over each row of gas cells, bottom to top.
std::vector<double> axial_profile(const GasSolver& gas);

}  // namespace riser
