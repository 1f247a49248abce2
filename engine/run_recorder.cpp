#include "engine/run_recorder.hpp"

#include "engine/pressure_correction.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/atomic_file.hpp"
#include "engine/count_dispersion.hpp"
#include "engine/diagnostics.hpp"
#include "engine/version.hpp"

namespace riser {
namespace {

std::uint64_t steps_per(double interval_s, double dt_s) {
  if (interval_s <= 0.0) return 0;
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(interval_s / dt_s)));
}

}  // namespace

std::string particles_csv(const ParticleArrays& p) {
  // Sorted by id so that the file does not depend on slot order.
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return p.id[a] < p.id[b]; });
  std::string out = "id,x,y,vx,vy,omega\n";
  for (std::size_t i : order)
    out += fmt::format("{},{},{},{},{},{}\n", p.id[i], p.x[i], p.y[i], p.vx[i], p.vy[i], p.omega[i]);
  return out;
}

std::string gas_fields_csv(const GasSolver& gas) {
  std::string out = "i,j,x,y,eps,u,v,p\n";
  const auto& g = gas.grid();
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      out += fmt::format("{},{},{},{},{},{},{},{}\n", i, j, (i + 0.5) * gas.dx(), (j + 0.5) * gas.dy(),
                         gas.void_fraction()(i, j), 0.5 * (gas.u()(i, j) + gas.u()(i + 1, j)),
                         0.5 * (gas.v()(i, j) + gas.v()(i, j + 1)), gas.pressure()(i, j));
  return out;
}

namespace {

// Whether a run gets the fall's columns: no gas, and gravity.
bool falls(const Simulation& sim) { return !sim.gas() && sim.scene().has_gravity(); }

// The two rows of cell centres around height y and the weight of the upper one.
struct RowBlend {
  int lower, upper;
  double f;
};
RowBlend row_blend(const GasSolver& gas, double y) {
  const int ny = gas.grid().ny;
  const double s = std::clamp(y / gas.dy() - 0.5, 0.0, ny - 1.0);
  const int j = std::min(static_cast<int>(s), std::max(ny - 2, 0));
  return {j, std::min(j + 1, ny - 1), ny > 1 ? s - j : 0.0};
}

}  // namespace

SectionReading read_section(const GasSolver& gas, double y_low, double y_high) {
  // Pressure at a height: linear between the two rows of cell centres around it.
  const auto& g = gas.grid();
  auto row_pressure = [&](double y) {
    const RowBlend b = row_blend(gas, y);
    double sum = 0.0;
    for (int i = 0; i < g.nx; ++i)
      sum += (1 - b.f) * gas.pressure()(i, b.lower) + b.f * gas.pressure()(i, b.upper);
    return sum / g.nx;
  };
  SectionReading r;
  r.pressure_drop_pa = row_pressure(y_low) - row_pressure(y_high);
  const int j0 = std::clamp(static_cast<int>(y_low / gas.dy()), 0, g.ny - 1);
  const int j1 = std::clamp(static_cast<int>(y_high / gas.dy()), j0, g.ny - 1);
  double solids = 0.0;
  for (int j = j0; j <= j1; ++j)
    for (int i = 0; i < g.nx; ++i) solids += 1.0 - gas.void_fraction()(i, j);
  r.solids_fraction = solids / ((j1 - j0 + 1) * g.nx);
  return r;
}

std::string timeseries_column_label(const std::string& column) {
  static const std::pair<const char*, const char*> kLabels[] = {
      {"time_s", "time (s)"},
      {"particles", "particles in the domain"},
      {"kinetic_translational_j", "translational kinetic energy (J)"},
      {"kinetic_rotational_j", "rotational kinetic energy (J)"},
      {"granular_temperature_m2_s2", "granular temperature (m^2/s^2)"},
      {"momentum_x_kg_m_s", "momentum along x (kg m/s)"},
      {"momentum_y_kg_m_s", "momentum along y (kg m/s)"},
      {"collisions_pp", "particle-particle collisions so far"},
      {"collisions_pw", "particle-wall collisions so far"},
      {"collapse_remedies", "collapse remedies so far"},
      {"particles_removed", "particles removed so far"},
      {"particles_fed", "particles fed so far"},
      {"count_dispersion", "count dispersion var(N) / mean(N)"},
      {"height_m", "height of the centre of mass (m)"},
      {"energy_above_floor_j", "energy above the floor (J)"},
      {"pressure_drop_pa", "pressure drop (Pa)"},
      {"solids_fraction", "solids fraction 1 - eps between the probes"},
      {"solids_holdup_kg_m", "solids hold-up (kg/m)"},
      {"gas_solver_residual", "gas solver residual"},
      {"mass_flux_out_kg_m2_s", "solids flux out (kg/m^2 s)"},
      {"clusters", "clusters in the riser"},
      {"wall_share", "share of the particles within two diameters of a wall"},
      {"wall_vy_m_s", "mean vertical velocity of the wall layer (m/s)"},
  };
  for (const auto& [name, label] : kLabels)
    if (column == name) return label;
  const std::string band = "solids_fraction_band";
  if (column.rfind(band, 0) == 0 && column.size() > band.size())
    return fmt::format("solids fraction 1 - eps in height band {} (0: the bottom)", column.substr(band.size()));
  return column;
}

std::array<double, 2> pressure_probes(const Scene& scene) {
  return scene.output.pressure_probes.value_or(
      std::array<double, 2>{0.1 * scene.domain.height, 0.9 * scene.domain.height});
}

RiserReading read_riser(const Simulation& sim) {
  const auto probes = pressure_probes(sim.scene());
  RiserReading r;
  r.section = read_section(*sim.gas(), probes[0], probes[1]);
  double mass = 0.0;
  for (double m : sim.particles().mass) mass += m;
  r.solids_holdup_kg_m = mass / sim.scene().particles.diameter_m;
  return r;
}

std::vector<double> lateral_profile(const GasSolver& gas, double y) {
  const RowBlend b = row_blend(gas, y);
  std::vector<double> out(gas.grid().nx);
  for (int i = 0; i < gas.grid().nx; ++i)
    out[i] = 1.0 - ((1 - b.f) * gas.void_fraction()(i, b.lower) + b.f * gas.void_fraction()(i, b.upper));
  return out;
}

std::vector<double> axial_profile(const GasSolver& gas) {
  const auto& g = gas.grid();
  std::vector<double> out(g.ny, 0.0);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) out[j] += 1.0 - gas.void_fraction()(i, j);
    out[j] /= g.nx;
  }
  return out;
}

namespace {
constexpr int kAxialBands = 10;  // axial solids profile columns in timeseries.csv
// Profile samples are summed in units this long (BatchMeans); at the default sampling
// interval of 1 ms a unit is 10 ms, far shorter than a batch of a 10 s window.
constexpr std::size_t kSamplesPerUnit = 10;
// The same for the wide accumulators (the axial profile's rows, the particle profiles'
// bins): a unit of 100 samples is 0.1 s at the default interval, still a tenth of a
// batch of a 10 s window, and keeps their sums, which a checkpoint and the run's last
// sound state carry, under a megabyte each.
constexpr std::size_t kWideSamplesPerUnit = 100;
// The wall layer of timeseries.csv: particles whose centre is within two diameters of a
// side wall, where the gas they feel falls to zero (MODEL.md 6).
constexpr double kWallReachDiameters = 2.0;
// What riser_means_ averages, as summary.json names it.
constexpr std::array<const char*, 4> kRiserMeans = {"solids_holdup_kg_m", "pressure_drop_pa", "wall_share",
                                                    "wall_vy_m_s"};
// The wall strips and the core of summary.json's wall/core readings: a sixteenth of the
// width at each wall (the paper's riser: 5 mm, one default gas cell) and the middle quarter
// (0.03-0.05 m).
constexpr double kWallStripShare = 1.0 / 16.0, kCoreLow = 0.375, kCoreHigh = 0.625;
}

void RunRecorder::create_dir() const {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw OutputError(fmt::format("cannot create output directory {}: {}", dir_.string(), ec.message()));
}

void RunRecorder::configure_intervals(const Simulation& sim) {
  const Scene& s = sim.scene();
  row_every_steps_ = steps_per(s.output.interval_s, s.dt_s);
  snapshot_every_steps_ = steps_per(s.output.particles_interval_s, s.dt_s);
  gas_every_steps_ = steps_per(s.output.gas_interval_s, s.dt_s);
}

RunRecorder::RunRecorder(std::filesystem::path dir, const Simulation& sim, ByteReader& r) : dir_(std::move(dir)) {
  create_dir();
  configure_intervals(sim);
  r.expect_tag("recorder");
  // The averaging window and batch size stay those the run started with.
  sample_every_steps_ = r.get<std::uint64_t>("the sampling interval");
  sample_from_step_ = r.get<std::uint64_t>("the averaging start");
  const auto n_profiles = r.get<std::uint64_t>("the number of profiles");
  if (n_profiles != (sim.scene().statistics.enabled && sim.gas() ? sim.scene().statistics.profile_heights_m.size() : 0))
    r.fail("the profiles", "the scene asks for other profile heights");
  for (std::uint64_t k = 0; k < n_profiles; ++k) profiles_.push_back(BatchMeans::restore(r));
  const auto n_axial = r.get<std::uint64_t>("the axial profile flag");
  if (n_axial > 1) r.fail("the axial profile", "more than one");
  for (std::uint64_t k = 0; k < n_axial; ++k) axial_.push_back(BatchMeans::restore(r));
  if (!profiles_.empty() && sample_every_steps_ == 0) r.fail("the sampling interval", "zero");
  for (const BatchMeans& b : profiles_)
    if (b.width() != static_cast<std::size_t>(sim.gas()->grid().nx)) r.fail("the profiles", "another grid width");
  for (const BatchMeans& b : axial_)
    if (!sim.gas() || b.width() != static_cast<std::size_t>(sim.gas()->grid().ny))
      r.fail("the axial profile", "another grid height");
  for (std::uint64_t k = 0; k < n_profiles; ++k) particle_profiles_.push_back(ParticleProfile::restore(r));
  for (std::uint64_t k = 0; k < n_axial; ++k) riser_means_.push_back(BatchMeans::restore(r));
  for (const BatchMeans& b : riser_means_)
    if (b.width() != kRiserMeans.size()) r.fail("the riser's window averages", "another width");
  removed_at_last_row_ = r.get<std::uint64_t>("the removal count at the last row");
  time_at_last_row_ = r.get<double>("the time of the last row");
  last_row_step_ = r.get<std::uint64_t>("the step of the last row");
  snapshots_ = r.get<std::int32_t>("the snapshot count");
  gas_snapshots_ = r.get<std::int32_t>("the gas snapshot count");
  clusters_csv_ = r.get_string("the cluster records");
  wall_velocity_counts_ = r.get_vector<double>("the wall-cluster histogram");
  timeseries_ = r.get_string("the time series");
}

void RunRecorder::save(ByteWriter& w) const {
  w.tag("recorder");
  w.put(sample_every_steps_);
  w.put(sample_from_step_);
  w.put<std::uint64_t>(profiles_.size());
  for (const BatchMeans& b : profiles_) b.save(w);
  w.put<std::uint64_t>(axial_.size());
  for (const BatchMeans& b : axial_) b.save(w);
  for (const ParticleProfile& p : particle_profiles_) p.save(w);
  for (const BatchMeans& b : riser_means_) b.save(w);
  w.put(removed_at_last_row_);
  w.put(time_at_last_row_);
  w.put(last_row_step_);
  w.put<std::int32_t>(snapshots_);
  w.put<std::int32_t>(gas_snapshots_);
  w.put_string(clusters_csv_);
  w.put_vector(wall_velocity_counts_);
  w.put_string(timeseries_);
}

RunRecorder::RunRecorder(std::filesystem::path dir, const Simulation& sim) : dir_(std::move(dir)) {
  create_dir();
  configure_intervals(sim);
  const Scene& s = sim.scene();
  timeseries_ =
      "time_s,particles,kinetic_translational_j,kinetic_rotational_j,"
      "granular_temperature_m2_s2,momentum_x_kg_m_s,momentum_y_kg_m_s,collisions_pp,"
      "collisions_pw,collapse_remedies,particles_removed,particles_fed";
  if (sim.gas()) timeseries_ += ",pressure_drop_pa,solids_fraction,solids_holdup_kg_m,gas_solver_residual";
  if (sim.gas()) timeseries_ += ",mass_flux_out_kg_m2_s";
  // Without a gas grid there are no clusters to find (MODEL.md 8); the counts' dispersion
  // measures clustering instead (count_dispersion.hpp).
  if (!sim.gas()) timeseries_ += ",count_dispersion";
  // Under gravity without a gas: how the particles fall and settle (read_fall), as the app
  // plots them.
  if (falls(sim)) timeseries_ += ",height_m,energy_above_floor_j";
  if (sim.gas() && s.statistics.enabled) {
    timeseries_ += ",clusters,wall_share,wall_vy_m_s";
    for (int b = 0; b < kAxialBands; ++b) timeseries_ += fmt::format(",solids_fraction_band{}", b);
  }
  timeseries_ += "\n";
  record_row(sim);
  if (snapshot_every_steps_ > 0) write_snapshot(sim);
  if (gas_every_steps_ > 0 && sim.gas()) write_gas_fields(sim);
  if (s.statistics.enabled && sim.gas()) {
    // MODEL.md 8: by default the second half of the run (the paper: the final 10 s of 20).
    const double from = s.statistics.average_from_s.value_or(0.5 * s.end_time_s);
    sample_every_steps_ = steps_per(s.statistics.interval_s, s.dt_s);
    sample_from_step_ = static_cast<std::uint64_t>(std::llround(from / s.dt_s));
    // Units of kSamplesPerUnit samples, grouped into statistics.batches batches at the end.
    for (std::size_t k = 0; k < s.statistics.profile_heights_m.size(); ++k)
      profiles_.emplace_back(static_cast<std::size_t>(sim.gas()->grid().nx), kSamplesPerUnit);
    axial_.emplace_back(static_cast<std::size_t>(sim.gas()->grid().ny), kWideSamplesPerUnit);
    for (double h : s.statistics.profile_heights_m)
      particle_profiles_.emplace_back(h, s.statistics.band_height_m, s.domain.width, s.statistics.bin_width_m,
                                      s.particles.diameter_m, kWideSamplesPerUnit);
    riser_means_.emplace_back(kRiserMeans.size(), kSamplesPerUnit);
  }
}

std::vector<Cluster> RunRecorder::clusters_now(const Simulation& sim) const {
  const GasSolver& gas = *sim.gas();
  Field2D solids(gas.grid().nx, gas.grid().ny, 0.0);
  for (int j = 0; j < gas.grid().ny; ++j)
    for (int i = 0; i < gas.grid().nx; ++i) solids(i, j) = 1.0 - gas.void_fraction()(i, j);
  return find_clusters(solids, gas.dx(), gas.dy(), sim.scene().statistics.cluster_threshold, sim.particles());
}

void RunRecorder::sample_profiles(const Simulation& sim) {
  const auto& heights = sim.scene().statistics.profile_heights_m;
  for (std::size_t k = 0; k < profiles_.size(); ++k) profiles_[k].add(lateral_profile(*sim.gas(), heights[k]));
  for (BatchMeans& a : axial_) a.add(axial_profile(*sim.gas()));
  for (ParticleProfile& p : particle_profiles_) p.sample(sim.particles());
  for (BatchMeans& m : riser_means_) {
    const RiserReading r = read_riser(sim);
    const WallLayer wall =
        wall_layer(sim.particles(), sim.scene().domain.width, kWallReachDiameters * sim.scene().particles.diameter_m);
    m.add({r.solids_holdup_kg_m, r.section.pressure_drop_pa, wall.share, wall.mean_vy_m_s});
  }
  if (wall_velocity_counts_.empty())
    wall_velocity_counts_.assign(static_cast<std::size_t>(-2.0 * kVelocityMin / kVelocityBin), 0.0);
  for (const Cluster& c : clusters_now(sim)) {
    clusters_csv_ += fmt::format("{},{},{},{},{},{},{}\n", sim.time(), c.cells, c.x_m, c.y_m, c.solids_mass_kg,
                                 c.vertical_velocity_m_s, c.at_wall ? 1 : 0);
    if (!c.at_wall || c.solids_mass_kg <= 0.0) continue;
    const auto bin = static_cast<long>(std::floor((c.vertical_velocity_m_s - kVelocityMin) / kVelocityBin));
    if (bin >= 0 && bin < static_cast<long>(wall_velocity_counts_.size())) wall_velocity_counts_[bin] += 1.0;
  }
}

void RunRecorder::write_profiles(const Simulation& sim) const {
  const auto& st = sim.scene().statistics;
  const GasSolver& gas = *sim.gas();
  for (const BatchMeans& a : axial_) {
    const auto nb = static_cast<std::size_t>(st.batches);
    const auto mean = a.mean(nb), err = a.standard_error(nb);
    std::string out = fmt::format("# row-averaged solids fraction; {} batches from t = {} s\n", a.batches(nb),
                                  averaging_start_s(sim));
    out += "y_m,solids_fraction,standard_error\n";
    for (int j = 0; j < gas.grid().ny; ++j) out += fmt::format("{},{},{}\n", (j + 0.5) * gas.dy(), mean[j], err[j]);
    write_file_atomically(dir_ / "axial_profile.csv", out);
  }
  for (std::size_t k = 0; k < profiles_.size(); ++k) {
    const auto nb = static_cast<std::size_t>(st.batches);
    const auto mean = profiles_[k].mean(nb), err = profiles_[k].standard_error(nb);
    std::string out = fmt::format("# lateral solids fraction at y = {} m; {} batches from t = {} s\n",
                                  st.profile_heights_m[k], profiles_[k].batches(nb),
                                  averaging_start_s(sim));
    out += "x_m,solids_fraction,standard_error\n";
    for (int i = 0; i < gas.grid().nx; ++i)
      out += fmt::format("{},{},{}\n", (i + 0.5) * gas.dx(), mean[i], err[i]);
    write_file_atomically(dir_ / fmt::format("profile_{:.3f}m.csv", st.profile_heights_m[k]), out);
  }
  for (const ParticleProfile& p : particle_profiles_)
    write_file_atomically(dir_ / fmt::format("particle_profile_{:.3f}m.csv", p.height()),
                          p.csv(static_cast<std::size_t>(st.batches), averaging_start_s(sim)));
}

void RunRecorder::write_gas_fields(const Simulation& sim) {
  write_file_atomically(dir_ / fmt::format("gas_{:05d}.csv", gas_snapshots_++),
                        fmt::format("# t = {} s\n", sim.time()) + gas_fields_csv(*sim.gas()));
}

void RunRecorder::after_step(const Simulation& sim) {
  const std::uint64_t step = sim.steps();
  if (row_every_steps_ > 0 && step % row_every_steps_ == 0) record_row(sim);
  if (snapshot_every_steps_ > 0 && step % snapshot_every_steps_ == 0) write_snapshot(sim);
  if (gas_every_steps_ > 0 && sim.gas() && step % gas_every_steps_ == 0) write_gas_fields(sim);
  if (!profiles_.empty() && step > sample_from_step_ && step % sample_every_steps_ == 0) sample_profiles(sim);
}

void RunRecorder::record_row(const Simulation& sim) {
  if (sim.steps() == last_row_step_) return;
  last_row_step_ = sim.steps();
  const EnergyMomentum em = measure_energy_momentum(sim.particles());
  const EventCounters& c = sim.event_counters();
  timeseries_ += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}", sim.time(), sim.particles().size(),
                             em.translational_j, em.rotational_j, em.temperature_m2_s2,
                             em.momentum.x, em.momentum.y, c.collisions_pp, c.collisions_pw,
                             c.collapse_remedies, sim.particles_removed(), sim.particles_fed());
  if (!sim.gas()) timeseries_ += fmt::format(",{}", count_dispersion(sim.particles(), sim.scene()).index);
  if (falls(sim)) {
    const FallReading fall = read_fall(sim.particles(), sim.scene().gravity_m_s2, sim.scene().domain);
    timeseries_ += fmt::format(",{},{}", fall.height_m, fall.energy_above_floor_j);
  }
  if (const GasSolver* gas = sim.gas()) {
    const Scene& s = sim.scene();
    const RiserReading r = read_riser(sim);
    timeseries_ += fmt::format(",{},{},{},{}", r.section.pressure_drop_pa, r.section.solids_fraction,
                               r.solids_holdup_kg_m, sim.last_gas_report().solver_residual);
    // Solids leaving through the outlet since the last row, per unit slab area.
    const double span = sim.time() - time_at_last_row_;
    const double m = sphere_mass(s.particles.diameter_m, s.particles.density_kg_m3);
    const double flux = span > 0.0 ? static_cast<double>(sim.particles_removed() - removed_at_last_row_) * m /
                                         (span * s.domain.width * s.particles.diameter_m)
                                   : 0.0;
    removed_at_last_row_ = sim.particles_removed();
    time_at_last_row_ = sim.time();
    timeseries_ += fmt::format(",{}", flux);
    if (s.statistics.enabled) {
      timeseries_ += fmt::format(",{}", clusters_now(sim).size());
      const WallLayer wall = wall_layer(sim.particles(), s.domain.width, kWallReachDiameters * s.particles.diameter_m);
      timeseries_ += fmt::format(",{},{}", wall.share, wall.mean_vy_m_s);
      const std::vector<double> axial = axial_profile(*gas);
      const int ny = gas->grid().ny;
      for (int b = 0; b < kAxialBands; ++b) {
        const int j0 = b * ny / kAxialBands, j1 = std::max(j0 + 1, (b + 1) * ny / kAxialBands);
        double band = 0.0;
        for (int j = j0; j < j1 && j < ny; ++j) band += axial[j];
        timeseries_ += fmt::format(",{}", band / (j1 - j0));
      }
    }
  }
  timeseries_ += "\n";
}

void RunRecorder::write_timeseries() const {
  write_file_atomically(dir_ / "timeseries.csv", timeseries_);
}

void RunRecorder::write_snapshot(const Simulation& sim) {
  write_file_atomically(dir_ / fmt::format("particles_{:05d}.csv", snapshots_++),
                        fmt::format("# t = {} s\n", sim.time()) + particles_csv(sim.particles()));
}

void RunRecorder::finish(const Simulation& sim, double wall_time_s) {
  record_row(sim);
  write_timeseries();
  write_file_atomically(dir_ / "particles.csv", particles_csv(sim.particles()));
  if (sim.gas()) write_file_atomically(dir_ / "gas.csv", gas_fields_csv(*sim.gas()));
  if (!profiles_.empty()) {
    write_profiles(sim);
    write_file_atomically(dir_ / "clusters.csv",
                          "time_s,cells,x_m,y_m,solids_mass_kg,vertical_velocity_m_s,at_wall\n" + clusters_csv_);
    std::string hist = "# vertical velocity of clusters touching a wall, over the averaging window\n"
                       "velocity_low_m_s,velocity_high_m_s,count\n";
    for (std::size_t b = 0; b < wall_velocity_counts_.size(); ++b) {
      const double low = kVelocityMin + static_cast<double>(b) * kVelocityBin;
      hist += fmt::format("{},{},{}\n", low, low + kVelocityBin, wall_velocity_counts_[b]);
    }
    write_file_atomically(dir_ / "wall_cluster_velocities.csv", hist);
  }

  const EnergyMomentum em = measure_energy_momentum(sim.particles());
  const EventCounters& c = sim.event_counters();
  const Scene& s = sim.scene();
  nlohmann::ordered_json j;
  j["riserlab_version"] = kVersion;
  j["title"] = s.title;
  j["scene"] = s.source.string();
  j["seed"] = s.seed;
  j["sim_time_s"] = sim.time();
  j["dt_s"] = s.dt_s;
  j["steps"] = sim.steps();
  j["particles"] = sim.particles().size();
  j["particles_removed"] = sim.particles_removed();
  j["particles_fed"] = sim.particles_fed();
  j["collisions_pp"] = c.collisions_pp;
  j["collisions_pw"] = c.collisions_pw;
  j["collapse_remedies"] = c.collapse_remedies;
  j["cell_crossings"] = c.cell_crossings;
  j["stale_events"] = c.stale_events;
  j["wall_time_s"] = wall_time_s;
  nlohmann::ordered_json prof = nlohmann::ordered_json::object();
  const StageProfile& p = sim.profile();
  for (std::size_t i = 0; i < p.names().size(); ++i) prof[p.names()[i]] = p.seconds()[i];
  j["stage_profile"] = prof;
  j["kinetic_energy_j"] = {{"translational", em.translational_j},
                           {"rotational", em.rotational_j},
                           {"total", em.total_j()}};
  j["momentum"] = {em.momentum.x, em.momentum.y};
  j["granular_temperature_m2_s2"] = em.temperature_m2_s2;
  j["neighbour_cell_m"] = {sim.driver().grid().cell_width(), sim.driver().grid().cell_height()};
  if (!riser_means_.empty()) {
    // The window's averages with batch-mean errors (MODEL.md 8): the riser's readings, and
    // at each profile height the wall strips against the core from the particle centres.
    const auto nb = static_cast<std::size_t>(s.statistics.batches);
    nlohmann::ordered_json window;
    window["from_s"] = averaging_start_s(sim);
    window["batches"] = riser_means_.front().batches(nb);
    const auto mean = riser_means_.front().mean(nb), error = riser_means_.front().standard_error(nb);
    for (std::size_t k = 0; k < kRiserMeans.size(); ++k) window[kRiserMeans[k]] = {{"mean", mean[k]}, {"error", error[k]}};
    // The pressure drop holds the gas's own weight between the probes as well as the
    // solids' (MODEL.md 9): rho_g g dy, about 25 Pa over 1.8 m of the paper's riser.
    const auto probes = pressure_probes(s);
    window["gas_head_pa"] = s.gas.properties.density() * std::abs(s.gravity_m_s2.y) * (probes[1] - probes[0]);
    nlohmann::ordered_json heights = nlohmann::ordered_json::array();
    const double w = s.domain.width;
    for (const ParticleProfile& profile : particle_profiles_) {
      const ParticleProfile::WallCore wc = profile.wall_core(nb, kWallStripShare * w, kCoreLow * w, kCoreHigh * w);
      auto est = [](const ParticleProfile::Estimate& e) { return nlohmann::ordered_json{{"mean", e.mean}, {"error", e.error}}; };
      heights.push_back({{"height_m", profile.height()},
                         {"wall_core_ratio", est(wc.wall_core_ratio)},
                         {"wall_vy_m_s", est(wc.wall_vy)},
                         {"core_vy_m_s", est(wc.core_vy)},
                         {"wall_down_share", est(wc.wall_down_share)}});
    }
    window["profiles"] = heights;
    window["wall_strip_m"] = kWallStripShare * w;
    window["core_m"] = {kCoreLow * w, kCoreHigh * w};
    j["window"] = window;
  }
  if (const GasSolver* gas = sim.gas()) {
    j["gas"] = {{"cells", {gas->grid().nx, gas->grid().ny}},
                {"mass_per_depth_kg_m", gas->mass_per_depth()},
                {"last_solver_residual", sim.last_gas_report().solver_residual},
                {"last_continuity_residual", gas->continuity_residual(sim.scene().dt_s)},
                // This process's work in the pressure correction (a resumed run counts from
                // the resume).
                {"pressure_solves", gas->pressure_correction().solves()},
                {"pressure_factorisations", gas->pressure_correction().factorisations()},
                {"pressure_triangular_solves", gas->pressure_correction().preconditioner_solves()},
                // dt / tau of a particle's drag relaxation at its largest (the implicit
                // update is stable at any value).
                {"max_drag_dt_over_tau", sim.max_drag_stiffness()}};
  } else {
    const CountDispersion d = count_dispersion(sim.particles(), sim.scene());
    j["count_dispersion"] = {{"index", d.index}, {"cells", {d.nx, d.ny}}, {"mean_count", d.mean_count}};
  }
  write_file_atomically(dir_ / "summary.json", j.dump(2) + "\n");
}

}  // namespace riser
