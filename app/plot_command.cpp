#include "app/plot_command.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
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

render::ChartSpec profile_chart(const PlotOptions& o) {
  render::ChartSpec spec;
  spec.title = o.title.empty() ? fmt::format("Time-averaged solids fraction at y = {:g} m", o.height_m) : o.title;
  spec.x_label = "x (mm)";
  spec.y_label = "solids volume fraction 1 - eps";
  for (std::size_t k = 0; k < o.runs.size(); ++k) {
    const fs::path file = fs::path(o.runs[k]) / fmt::format("profile_{:.3f}m.csv", o.height_m);
    const render::CsvTable t = render::read_csv(file);
    render::Curve c;
    c.label = k < o.labels.size() ? o.labels[k] : label_of(o.runs[k]);
    for (double x : t.column("x_m")) c.x.push_back(1e3 * x);
    c.y = t.column("solids_fraction");
    c.error = t.column("standard_error");
    spec.curves.push_back(std::move(c));
  }
  return spec;
}

render::ChartSpec axial_chart(const PlotOptions& o) {
  render::ChartSpec spec;
  spec.title = o.title.empty() ? "Time-averaged axial solids profile" : o.title;
  spec.x_label = "height y (m)";
  spec.y_label = "solids volume fraction 1 - eps (row average)";
  for (std::size_t k = 0; k < o.runs.size(); ++k) {
    const render::CsvTable t = render::read_csv(fs::path(o.runs[k]) / "axial_profile.csv");
    render::Curve c;
    c.label = k < o.labels.size() ? o.labels[k] : label_of(o.runs[k]);
    c.x = t.column("y_m");
    c.y = t.column("solids_fraction");
    c.error = t.column("standard_error");
    spec.curves.push_back(std::move(c));
  }
  return spec;
}

render::ChartSpec timeseries_chart(const PlotOptions& o) {
  render::ChartSpec spec;
  spec.title = o.title.empty() ? fmt::format("{} (solid) and {} (dashed)", o.left, o.right) : o.title;
  spec.x_label = "time (s)";
  spec.y_label = o.left;
  spec.right_label = o.right;
  spec.y_from_zero = true;
  for (std::size_t k = 0; k < o.runs.size(); ++k) {
    const render::CsvTable t = render::read_csv(fs::path(o.runs[k]) / "timeseries.csv");
    const std::string label = k < o.labels.size() ? o.labels[k] : label_of(o.runs[k]);
    spec.curves.push_back({label, t.column("time_s"), t.column(o.left), {}});
    if (!o.right.empty() && o.right != "none")
      spec.right_curves.push_back({label + " (" + o.right + ")", t.column("time_s"), t.column(o.right), {}});
  }
  if (o.right.empty() || o.right == "none") spec.title = o.title.empty() ? o.left : o.title;
  return spec;
}

}  // namespace

CLI::App* add_plot_command(CLI::App& app, PlotOptions& o) {
  CLI::App* cmd = app.add_subcommand("plot", "Plot run outputs to PNG headless (lateral profile, time series, axial)");
  cmd->add_option("kind", o.kind, "profile | timeseries | axial")
      ->required()
      ->check(CLI::IsMember({"profile", "timeseries", "axial"}));
  cmd->add_option("runs", o.runs, "Output directories of runs (several go on one chart)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--label", o.labels, "Legend label of each run, in order (default: the run's title)");
  cmd->add_option("--out,-o", o.out, "PNG file to write")->required();
  cmd->add_option("--title", o.title, "Chart title");
  cmd->add_option("--size", o.size, "Image size WIDTHxHEIGHT (default 1000x650)");
  cmd->add_option("--height", o.height_m, "profile: the height of the profile in m (default 0.2)");
  cmd->add_option("--left", o.left, "timeseries: column on the left axis (default solids_holdup_kg_m)");
  cmd->add_option("--right", o.right, "timeseries: column on the right axis, or none (default pressure_drop_pa)");
  return cmd;
}

int run_plot(const PlotOptions& o) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(o.size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x' || w < 64 || h < 64 ||
      w > 8192 || h > 8192) {
    fmt::print(stderr, "riser: error: --size '{}': expected WIDTHxHEIGHT, each 64 to 8192\n", o.size);
    return 2;
  }
  render::ChartSpec spec;
  try {
    spec = o.kind == "profile" ? profile_chart(o) : o.kind == "axial" ? axial_chart(o) : timeseries_chart(o);
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "riser: error: {}\n", e.what());
    return 2;
  }
  render::OsmesaWindow window(w, h);
  render::write_png(o.out, render::chart_image(window.window(), spec));
  fmt::print(stderr, "riser: wrote {}\n", o.out);
  return 0;
}

}  // namespace riser::app
