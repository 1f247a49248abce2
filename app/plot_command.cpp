#include "app/plot_command.hpp"
#include "app/size_option.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>

#include "render/charts.hpp"
#include "render/csv_table.hpp"
#include "render/image_io.hpp"
#include "render/osmesa_window.hpp"
#include "render/riser_view.hpp"
#include "engine/ensemble.hpp"
#include "engine/run_recorder.hpp"
#include "engine/scene_loader.hpp"
#include "engine/snapshot.hpp"

namespace riser::app {
namespace {

namespace fs = std::filesystem;

// The run's title from summary.json, or its directory name.
std::string label_of(const fs::path& run) {
  std::ifstream in(run / "summary.json");
  if (in) {
    try {
      const auto j = nlohmann::json::parse(in);
      if (j.contains("title")) return j["title"].get<std::string>();
    } catch (const nlohmann::json::exception&) {
    }
  }
  return run.filename().string();
}

// Curves of runs given the same label are one case run with several seeds: they become one
// curve, the mean of theirs, with the error bars of engine/ensemble.hpp at each point (the
// spread between the runs, or their own errors combined, whichever is larger). The runs of
// an ensemble must share their x.
std::vector<render::Curve> merge_ensembles(const std::vector<render::Curve>& curves) {
  std::vector<render::Curve> out;
  std::vector<std::vector<const render::Curve*>> groups;
  for (const render::Curve& c : curves) {
    auto it = std::find_if(out.begin(), out.end(), [&](const render::Curve& o) { return o.label == c.label; });
    if (it == out.end()) {
      out.push_back(c);
      groups.push_back({&c});
    } else {
      groups[static_cast<std::size_t>(it - out.begin())].push_back(&c);
    }
  }
  for (std::size_t g = 0; g < out.size(); ++g) {
    if (groups[g].size() < 2) continue;
    render::Curve& m = out[g];
    for (const render::Curve* c : groups[g])
      if (c->x != m.x) throw std::runtime_error("plot: the runs labelled '" + m.label + "' have different x (another grid or bins?)");
    m.error.assign(m.x.size(), 0.0);
    for (std::size_t i = 0; i < m.x.size(); ++i) {
      std::vector<RunEstimate> values;
      for (const render::Curve* c : groups[g]) values.push_back({c->y[i], c->error.empty() ? 0.0 : c->error[i]});
      const EnsembleEstimate e = combine(values);
      m.y[i] = e.mean;
      m.error[i] = e.error();
    }
    m.label += fmt::format(" ({} runs)", groups[g].size());
  }
  return out;
}

// One curve per run from a profile file with columns x_column, y_column and error_column; x
// is multiplied by x_scale.
void add_profile_curves(const PlotOptions& o, const std::string& file, const std::string& x_column, double x_scale,
                        const std::string& y_column, const std::string& error_column, render::ChartSpec& spec) {
  std::vector<render::Curve> curves;
  for (std::size_t k = 0; k < o.runs.size(); ++k) {
    const render::CsvTable t = render::read_csv(fs::path(o.runs[k]) / file);
    render::Curve c;
    c.label = k < o.labels.size() ? o.labels[k] : label_of(o.runs[k]);
    for (double x : t.column(x_column)) c.x.push_back(x_scale * x);
    c.y = t.column(y_column);
    c.error = t.column(error_column);
    curves.push_back(std::move(c));
  }
  spec.curves = merge_ensembles(curves);
}

// The quantities of a particle profile (particle_profiles.hpp): its column, the error's
// column and the axis title.
struct ProfileQuantity {
  const char* name;
  const char* column;
  const char* error;
  const char* axis;
};
constexpr ProfileQuantity kProfileQuantities[] = {
    {"solids_fraction", "solids_fraction", "solids_fraction_error", "solids volume fraction of the slab (particle centres)"},
    {"number_density", "number_density_m2", "number_density_error", "particles per m^2 of the plane"},
    {"flux_up", "flux_up_kg_m2_s", "flux_up_error", "upward solids flux (kg/m^2 s)"},
    {"flux_down", "flux_down_kg_m2_s", "flux_down_error", "downward solids flux (kg/m^2 s)"},
    {"mean_vy", "mean_vy_m_s", "mean_vy_error", "mean vertical velocity of the particles (m/s)"},
};

render::ChartSpec profile_chart(const PlotOptions& o) {
  render::ChartSpec spec;
  spec.x_label = "x (mm)";
  if (o.quantity == "cells") {
    spec.title = o.title.empty() ? fmt::format("Time-averaged solids fraction at y = {:g} m", o.height_m) : o.title;
    spec.y_label = "solids volume fraction 1 - eps";
    add_profile_curves(o, fmt::format("profile_{:.3f}m.csv", o.height_m), "x_m", 1e3, "solids_fraction",
                       "standard_error", spec);
    return spec;
  }
  for (const ProfileQuantity& q : kProfileQuantities)
    if (o.quantity == q.name) {
      spec.title = o.title.empty() ? fmt::format("Time-averaged {} at y = {:g} m", q.axis, o.height_m) : o.title;
      spec.y_label = q.axis;
      spec.y_from_zero = o.quantity != "mean_vy";
      add_profile_curves(o, fmt::format("particle_profile_{:.3f}m.csv", o.height_m), "x_m", 1e3, q.column, q.error,
                         spec);
      return spec;
    }
  throw std::runtime_error("plot profile: --quantity '" + o.quantity +
                           "' is none of cells, solids_fraction, number_density, flux_up, flux_down, mean_vy");
}

// The wall-cluster velocities of each run (wall_cluster_velocities.csv) as a probability
// density, so that runs of different lengths compare.
render::ChartSpec histogram_chart(const PlotOptions& o) {
  render::ChartSpec spec;
  spec.title = o.title.empty() ? "Vertical velocity of the clusters touching a wall" : o.title;
  spec.x_label = "vertical velocity (m/s; negative: falling)";
  spec.y_label = "share of the wall-cluster samples per m/s";
  std::vector<render::Curve> curves;
  for (std::size_t k = 0; k < o.runs.size(); ++k) {
    const render::CsvTable t = render::read_csv(fs::path(o.runs[k]) / "wall_cluster_velocities.csv");
    const std::vector<double> low = t.column("velocity_low_m_s"), high = t.column("velocity_high_m_s"),
                              count = t.column("count");
    double total = 0.0;
    for (double n : count) total += n;
    render::Curve c;
    c.label = k < o.labels.size() ? o.labels[k] : label_of(o.runs[k]);
    for (std::size_t b = 0; b < count.size(); ++b) {
      c.x.push_back(0.5 * (low[b] + high[b]));
      c.y.push_back(total > 0.0 ? count[b] / (total * (high[b] - low[b])) : 0.0);
    }
    curves.push_back(std::move(c));
  }
  spec.curves = merge_ensembles(curves);
  return spec;
}

render::ChartSpec axial_chart(const PlotOptions& o) {
  render::ChartSpec spec;
  spec.title = o.title.empty() ? "Time-averaged axial solids profile" : o.title;
  spec.x_label = "height y (m)";
  spec.y_label = "solids volume fraction 1 - eps (row average)";
  add_profile_curves(o, "axial_profile.csv", "y_m", 1.0, "solids_fraction", "standard_error", spec);
  return spec;
}

render::ChartSpec timeseries_chart(PlotOptions o) {
  if (o.left.empty() || o.right.empty()) {
    const render::CsvTable first = render::read_csv(fs::path(o.runs.front()) / "timeseries.csv");
    // A riser's hold-up and pressure drop; under gravity without gas the energy left to
    // lose and the height; a free granular gas's temperature and clustering.
    const bool riser = first.has("solids_holdup_kg_m"), falling = first.has("energy_above_floor_j");
    if (o.left.empty()) {
      o.left = riser ? "solids_holdup_kg_m" : falling ? "energy_above_floor_j" : "granular_temperature_m2_s2";
      o.log_left = o.log_left || !riser;  // both span decades (Haff: 1 / t^2; a bounce: e^2)
    }
    if (o.right.empty())
      o.right = riser                            ? "pressure_drop_pa"
                : falling                        ? "height_m"
                : first.has("count_dispersion") ? "count_dispersion"
                                                 : "none";
  }
  render::ChartSpec spec;
  const std::string left = timeseries_column_label(o.left), right = timeseries_column_label(o.right);
  // The title names the two without their units, which the axes carry.
  auto without_unit = [](const std::string& label) {
    const auto cut = label.rfind(" (");
    return label.back() == ')' && cut != std::string::npos ? label.substr(0, cut) : label;
  };
  spec.title = o.title.empty() ? fmt::format("{} (solid) and {} (dashed)", without_unit(left), without_unit(right))
                               : o.title;
  spec.x_label = "time (s)";
  spec.y_label = left;
  spec.right_label = right;
  spec.y_from_zero = true;
  spec.log_y = o.log_left;
  for (std::size_t k = 0; k < o.runs.size(); ++k) {
    const render::CsvTable t = render::read_csv(fs::path(o.runs[k]) / "timeseries.csv");
    const std::string label = k < o.labels.size() ? o.labels[k] : label_of(o.runs[k]);
    spec.curves.push_back({label, t.column("time_s"), t.column(o.left), {}});
    if (!o.right.empty() && o.right != "none")
      spec.right_curves.push_back({label + " (" + without_unit(right) + ")", t.column("time_s"), t.column(o.right), {}});
  }
  if (o.right.empty() || o.right == "none") spec.title = o.title.empty() ? without_unit(left) : o.title;
  return spec;
}

// Any numeric CSV (RiserLab's own outputs, a benchmark's table): the --y columns against
// the --x column, one curve per column and file.
render::ChartSpec table_chart(const PlotOptions& o) {
  if (o.x.empty() || o.y.empty()) throw std::runtime_error("plot table: give the columns with --x COL and --y COL...");
  render::ChartSpec spec;
  spec.x_label = o.x_label.empty() ? o.x : o.x_label;
  spec.y_label = o.y_label.empty() ? fmt::format("{}", fmt::join(o.y, ", ")) : o.y_label;
  spec.title = o.title.empty() ? fmt::format("{} against {}", spec.y_label, spec.x_label) : o.title;
  spec.y_from_zero = false;
  spec.log_y = o.log_left;
  for (std::size_t k = 0; k < o.runs.size(); ++k) {
    const render::CsvTable t = render::read_csv(o.runs[k]);
    const std::string file = k < o.labels.size() ? o.labels[k] : fs::path(o.runs[k]).stem().string();
    for (const std::string& c : o.y) {
      const std::string label = o.runs.size() > 1 ? file + ": " + c : c;
      spec.curves.push_back({label, t.column(o.x), t.column(c), {}});
    }
  }
  return spec;
}

// A Snapshot rebuilt from a run's files: particles_NNNNN.csv, gas_NNNNN.csv (if written
// with it) and the scene named in summary.json for sizes and parameters.
Snapshot snapshot_from_files(const PlotOptions& o) {
  const fs::path run(o.runs.front());
  std::ifstream in(run / "summary.json");
  if (!in) throw std::runtime_error((run / "summary.json").string() + ": missing; is this a run directory?");
  const auto summary = nlohmann::json::parse(in, nullptr, false);
  if (summary.is_discarded() || !summary.contains("scene"))
    throw std::runtime_error((run / "summary.json").string() + ": no scene recorded");
  const Scene scene = load_scene(summary["scene"].get<std::string>());
  int index = o.index;
  if (index < 0)
    while (fs::exists(run / fmt::format("particles_{:05d}.csv", index + 1))) ++index;
  if (index < 0) throw std::runtime_error(run.string() + ": no particles_NNNNN.csv snapshots (output.particles_interval)");
  const render::CsvTable p = render::read_csv(run / fmt::format("particles_{:05d}.csv", index));
  Snapshot s;
  s.title = scene.title;
  s.width_m = scene.domain.width;
  s.height_m = scene.domain.height;
  s.parameters = snapshot_parameters(scene);
  s.x = p.column("x");
  s.y = p.column("y");
  s.vx = p.column("vx");
  s.vy = p.column("vy");
  s.omega = p.column("omega");
  for (double id : p.column("id")) s.id.push_back(static_cast<std::uint64_t>(id));
  s.radius.assign(s.x.size(), 0.5 * scene.particles.diameter_m);
  // The time from the file's "# t = ... s" line; older runs: from the run's length.
  s.time_s = -1.0;
  for (const std::string& c : p.comments)
    if (std::sscanf(c.c_str(), " t = %lf", &s.time_s) == 1) break;
  if (s.time_s < 0.0) {
    int last = index;
    while (fs::exists(run / fmt::format("particles_{:05d}.csv", last + 1))) ++last;
    s.time_s = last > 0 ? summary.value("sim_time_s", 0.0) * index / last : 0.0;
  }
  const fs::path gas_file = run / fmt::format("gas_{:05d}.csv", index);
  if (scene.gas.enabled && fs::exists(gas_file)) {
    const render::CsvTable g = render::read_csv(gas_file);
    // The gas field of the same instant only (gas and particle intervals may differ).
    double t_gas = s.time_s;
    for (const std::string& c : g.comments) std::sscanf(c.c_str(), " t = %lf", &t_gas);
    if (std::abs(t_gas - s.time_s) > 1e-9 * std::max(1.0, s.time_s)) return s;
    s.has_gas = true;
    s.gas.nx = scene.gas.cells_x;
    s.gas.ny = scene.gas.cells_y;
    s.gas.dx = scene.domain.width / s.gas.nx;
    s.gas.dy = scene.domain.height / s.gas.ny;
    for (double e : g.column("eps")) s.gas.solids_fraction.push_back(1.0 - e);
    s.gas.u = g.column("u");
    s.gas.v = g.column("v");
    for (double pr : g.column("p")) s.gas.pressure.push_back(pr - scene.gas.properties.pressure_pa);
    s.gas.vorticity.assign(s.gas.u.size(), 0.0);
  }
  return s;
}

int draw_snapshot(const PlotOptions& o, int w, int h) {
  const Snapshot s = snapshot_from_files(o);
  render::ViewOptions v;
  const auto field = render::field_from_name(o.field);
  const auto color = render::particle_color_from_name(o.color);
  if (!field || !color) {
    fmt::print(stderr, "riser: error: --field is one of {}; --color one of {}\n", render::field_names(),
               render::particle_color_names());
    return 2;
  }
  v.field = *field;
  v.color = *color;
  if (o.zoom_at >= 0.0) v.zoom_center = o.zoom_at;
  render::OsmesaWindow window(w, h);
  render::RiserView view(window.window());
  view.set_options(v);
  view.show(s);
  window.window()->Render();
  render::write_png(o.out, render::capture(window.window()));
  fmt::print(stderr, "riser: wrote {} (t = {:g} s, {} particles)\n", o.out, s.time_s, s.particles());
  return 0;
}

}  // namespace

CLI::App* add_plot_command(CLI::App& app, PlotOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "plot", "Plot run outputs to PNG headless (lateral profile, time series, axial, wall-cluster histogram, snapshot, "
              "any CSV's columns)");
  cmd->add_option("kind", o.kind, "profile | timeseries | axial | histogram | snapshot | table")
      ->required()
      ->check(CLI::IsMember({"profile", "timeseries", "axial", "histogram", "snapshot", "table"}));
  cmd->add_option("runs", o.runs, "Output directories of runs (several go on one chart); for table, CSV files")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--label", o.labels,
                  "Legend label of each run or file, in order (default: the run's title, the file's name); "
                  "profile, axial and histogram: runs with one label are seeds of one case, drawn as their mean");
  cmd->add_option("--out,-o", o.out, "PNG file to write")->required();
  cmd->add_option("--title", o.title, "Chart title");
  cmd->add_option("--size", o.size, "Image size WIDTHxHEIGHT (default 1000x650)");
  cmd->add_option("--height", o.height_m, "profile: the height of the profile in m (default 0.2)");
  cmd->add_option("--quantity", o.quantity,
                  "profile: cells (the gas cells' 1 - eps, default) or, from the particle centres, solids_fraction, "
                  "number_density, flux_up, flux_down, mean_vy");
  cmd->add_option("--left", o.left,
                  "timeseries: column on the left axis (default solids_holdup_kg_m with a gas, "
                  "energy_above_floor_j without one under gravity, granular_temperature_m2_s2 otherwise)");
  cmd->add_flag("--log-left", o.log_left,
               "timeseries and table: the left axis on a log scale (a timeseries's default for a run "
               "without gas)");
  cmd->add_option("--index", o.index, "snapshot: which particles_NNNNN.csv (default: the last)");
  cmd->add_option("--field", o.field, "snapshot: the gas field under the particles");
  cmd->add_option("--color", o.color, "snapshot: what colours the particles");
  cmd->add_option("--zoom-at", o.zoom_at, "snapshot: height (m) of the magnified window (default: the densest)");
  cmd->add_option("--right", o.right,
                  "timeseries: column on the right axis, or none (default pressure_drop_pa with a gas, "
                  "height_m without one under gravity, count_dispersion otherwise)");
  cmd->add_option("--legend", o.legend, "The legend's corner, where the curves leave room (default top-right)")
      ->check(CLI::IsMember({"top-right", "top-left", "bottom-left", "bottom-right"}));
  cmd->add_option("--x", o.x, "table: the column along x");
  cmd->add_option("--y", o.y, "table: the columns drawn against it (--log-left: on a log axis)");
  cmd->add_option("--x-label", o.x_label, "table: the x axis's title (default: the column's name)");
  cmd->add_option("--y-label", o.y_label, "table: the y axis's title (default: the columns' names)");
  return cmd;
}

int run_plot(const PlotOptions& o) {
  const auto size = parse_size(o.size, 64, 64);
  if (!size) {
    fmt::print(stderr, "riser: error: --size '{}': expected WIDTHxHEIGHT, each 64 to 8192\n", o.size);
    return 2;
  }
  const auto [w, h] = *size;
  const bool table = o.kind == "table";
  for (const std::string& path : o.runs)
    if (table ? !fs::is_regular_file(path) : !fs::is_directory(path)) {
      fmt::print(stderr, "riser: error: plot {}: '{}' is not {}\n", o.kind, path,
                 table ? "a CSV file" : "a run's output directory");
      return 2;
    }
  render::ChartSpec spec;
  try {
    if (o.kind == "snapshot") return draw_snapshot(o, w, h);
    spec = o.kind == "profile"     ? profile_chart(o)
           : o.kind == "axial"     ? axial_chart(o)
           : o.kind == "histogram" ? histogram_chart(o)
           : table                 ? table_chart(o)
                                   : timeseries_chart(o);
  } catch (const SceneError& e) {
    for (const auto& p : e.problems()) fmt::print(stderr, "riser: error: {}\n", p);
    return 2;
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "riser: error: {}\n", e.what());
    return 2;
  }
  using Corner = render::ChartSpec::Corner;
  spec.legend = o.legend == "top-left"      ? Corner::top_left
                : o.legend == "bottom-left"  ? Corner::bottom_left
                : o.legend == "bottom-right" ? Corner::bottom_right
                                             : Corner::top_right;
  render::OsmesaWindow window(w, h);
  render::write_png(o.out, render::chart_image(window.window(), spec));
  fmt::print(stderr, "riser: wrote {}\n", o.out);
  return 0;
}

}  // namespace riser::app
