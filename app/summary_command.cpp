#include "app/summary_command.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "engine/atomic_file.hpp"
#include "engine/ensemble.hpp"

namespace riser::app {
namespace {

namespace fs = std::filesystem;

// One run's readings by name ("wall_core_ratio@0.2"), each a mean and its error.
struct RunReadings {
  std::string title;
  std::map<std::string, RunEstimate> values;
  std::vector<std::string> order;  // names in the order they were read
  void add(const std::string& name, RunEstimate e) {
    if (!values.count(name)) order.push_back(name);
    values[name] = e;
  }
};

RunEstimate estimate(const nlohmann::json& j) { return {j.at("mean").get<double>(), j.at("error").get<double>()}; }

// The wall-cluster histogram of a run: how many samples, the share falling (bins wholly
// below zero) and their mean velocity (bin centres); no error of its own.
void add_wall_clusters(const fs::path& run, RunReadings& r) {
  std::ifstream in(run / "wall_cluster_velocities.csv");
  if (!in) return;
  std::string line;
  double count = 0.0, falling = 0.0, velocity = 0.0;
  while (std::getline(in, line)) {
    double low = 0.0, high = 0.0, n = 0.0;
    if (line.empty() || line[0] == '#' || std::sscanf(line.c_str(), "%lf,%lf,%lf", &low, &high, &n) != 3) continue;
    count += n;
    if (high <= 0.0) falling += n;
    velocity += n * 0.5 * (low + high);
  }
  r.add("wall_clusters", {count, 0.0});
  if (count > 0.0) {
    r.add("wall_clusters_falling_share", {falling / count, 0.0});
    r.add("wall_clusters_vy_m_s", {velocity / count, 0.0});
  }
}

RunReadings read_run(const fs::path& run) {
  std::ifstream in(run / "summary.json");
  if (!in) throw std::runtime_error((run / "summary.json").string() + ": missing; is this a finished run?");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) throw std::runtime_error((run / "summary.json").string() + ": not JSON");
  if (!j.contains("window"))
    throw std::runtime_error((run / "summary.json").string() +
                             ": no averaging window (a riser run with [statistics] writes one)");
  RunReadings r;
  r.title = j.value("title", run.filename().string());
  const nlohmann::json& w = j["window"];
  for (const char* name : {"solids_holdup_kg_m", "pressure_drop_pa", "wall_share", "wall_vy_m_s"})
    if (w.contains(name)) r.add(name, estimate(w[name]));
  for (const nlohmann::json& p : w.value("profiles", nlohmann::json::array())) {
    const std::string at = fmt::format("@{:g}", p.at("height_m").get<double>());
    for (const char* name : {"wall_core_ratio", "wall_vy_m_s", "core_vy_m_s", "wall_down_share"})
      if (p.contains(name)) r.add(std::string(name) + at, estimate(p[name]));
  }
  add_wall_clusters(run, r);
  return r;
}

std::string format_estimate(const EnsembleEstimate& e) {
  if (e.runs == 0) return "";
  const double err = e.error();
  // As many decimals as the error needs: two significant digits of it.
  const int digits = err > 0.0 ? std::clamp(1 - static_cast<int>(std::floor(std::log10(err))), 0, 6) : 3;
  if (err > 0.0) return fmt::format("{:.{}f} ± {:.{}f}", e.mean, digits, err, digits);
  // A count (the wall clusters' samples) in full, not as 2.869e+04.
  if (e.mean == std::floor(e.mean) && std::abs(e.mean) < 1e15) return fmt::format("{:.0f}", e.mean);
  return fmt::format("{:.4g}", e.mean);
}

}  // namespace

CLI::App* add_summary_command(CLI::App& app, SummaryOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "summary", "The averaging window's readings of finished riser runs in one table; runs with one label are "
                 "seeds of one case, combined with error bars from their spread");
  cmd->add_option("runs", o.runs, "Output directories of finished runs")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--label", o.labels, "The case of each run, in order (default: its title); equal labels form one "
                                        "ensemble");
  cmd->add_option("--only", o.only, "Only these quantities, in this order (for example solids_holdup_kg_m "
                                    "wall_core_ratio@0.2)");
  cmd->add_option("--csv", o.csv, "Also write the table as CSV (case, runs, quantity, mean, between, within)");
  return cmd;
}

int run_summary(const SummaryOptions& o) {
  std::vector<std::string> cases;
  std::map<std::string, std::vector<RunReadings>> by_case;
  std::vector<std::string> quantities;
  try {
    for (std::size_t k = 0; k < o.runs.size(); ++k) {
      RunReadings r = read_run(o.runs[k]);
      const std::string label = k < o.labels.size() ? o.labels[k] : r.title;
      if (!by_case.count(label)) cases.push_back(label);
      for (const std::string& q : r.order)
        if (std::find(quantities.begin(), quantities.end(), q) == quantities.end()) quantities.push_back(q);
      by_case[label].push_back(std::move(r));
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "riser: error: {}\n", e.what());
    return 2;
  }
  if (o.labels.size() > o.runs.size()) {
    fmt::print(stderr, "riser: error: {} labels for {} runs\n", o.labels.size(), o.runs.size());
    return 2;
  }
  if (!o.only.empty()) {
    for (const std::string& q : o.only)
      if (std::find(quantities.begin(), quantities.end(), q) == quantities.end()) {
        fmt::print(stderr, "riser: error: --only {}: no run has this quantity; they have: {}\n", q,
                   fmt::join(quantities, " "));
        return 2;
      }
    quantities = o.only;
  }
  std::string table = "| case | runs |";
  std::string rule = "|---|---:|";
  for (const std::string& q : quantities) {
    table += " " + q + " |";
    rule += "---:|";
  }
  table += "\n" + rule + "\n";
  std::string csv = "case,runs,quantity,mean,between_error,within_error\n";
  for (const std::string& c : cases) {
    const std::vector<RunReadings>& runs = by_case[c];
    table += fmt::format("| {} | {} |", c, runs.size());
    for (const std::string& q : quantities) {
      std::vector<RunEstimate> values;
      for (const RunReadings& r : runs)
        if (r.values.count(q)) values.push_back(r.values.at(q));
      const EnsembleEstimate e = combine(values);
      table += " " + format_estimate(e) + " |";
      if (e.runs > 0) csv += fmt::format("{},{},{},{},{},{}\n", c, e.runs, q, e.mean, e.between_error, e.within_error);
    }
    table += "\n";
  }
  fmt::print("{}", table);
  if (!o.csv.empty()) write_file_atomically(o.csv, csv);
  return 0;
}

}  // namespace riser::app
