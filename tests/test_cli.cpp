// The riser executable as a user meets it: exit codes, messages, outputs.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <vector>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "engine/run_recorder.hpp"
#include "ffprobe_frames.hpp"
#include "engine/scene_loader.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int status;
  std::string output;  // stdout and stderr together
};

Result shell(const std::string& cmd);

Result riser(const std::string& args) { return shell(std::string(RISER_CLI) + " " + args); }

Result shell(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int raw = pipe ? ::pclose(pipe) : -1;
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, out};
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("riser_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const std::string kPreset = std::string(RISER_PRESETS_DIR) + "/granular-gas.toml";

TEST(Cli, HelpAndVersion) {
  auto r = riser("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("run"), std::string::npos);
  r = riser("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("riser 0."), std::string::npos);
  r = riser("run --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("--set"), std::string::npos);
}

TEST(Cli, UsageErrorsExitWith2) {
  EXPECT_EQ(riser("").status, 2);
  EXPECT_EQ(riser("frobnicate").status, 2);
  EXPECT_EQ(riser("run /no/such/scene.toml").status, 2);
  const std::string scene = std::string(RISER_PRESETS_DIR) + "/granular-gas.toml";
  const auto r = riser("run " + scene + " --threads -1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--threads"), std::string::npos) << r.output;
}

TEST(Cli, BadSceneValuesExitWith2NamingTheKey) {
  const auto dir = temp_dir("bad");
  auto r = riser("run " + kPreset + " --set collision.e=1.5 --out " + dir.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("collision.e"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));  // refused before the run
  r = riser("run " + kPreset + " --set particles.diameter=-1 --out " + dir.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("particles.diameter"), std::string::npos) << r.output;
  r = riser("run " + kPreset + " --set time.dt=0 --out " + dir.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("time.dt"), std::string::npos) << r.output;

  const fs::path bad = dir / "bad.toml";
  std::ofstream(bad) << "title = \"x\"\n[domain]\nwidth = 0.01\nheight = 0.01\n"
                        "[particles]\ndiameter = 5e-4\ndensity = 2620\n[[particles.list]]\n"
                        "x = 0.005\ny = 0.005\n[[particles.list]]\nx = 0.0051\ny = 0.005\n"
                        "[time]\ndt = 1e-4\nend = 0.01\n";
  r = riser("run " + bad.string() + " --out " + dir.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("bad.toml:11:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("overlaps particle 0"), std::string::npos) << r.output;
}

TEST(Cli, RunWritesTheDocumentedOutputs) {
  const auto dir = temp_dir("run");
  const auto r = riser("run " + kPreset + " --until 0.05 --out " + dir.string() + " -q");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"summary.json", "timeseries.csv", "particles.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in);
  for (const char* key : {"sim_time_s", "steps", "particles", "collisions_pp", "collisions_pw",
                          "collapse_remedies", "wall_time_s", "stage_profile", "kinetic_energy_j",
                          "momentum"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["sim_time_s"].get<double>(), 0.05, 1e-12);
  EXPECT_EQ(j["steps"].get<int>(), 50);
  EXPECT_TRUE(j["stage_profile"].contains("free_flight"));
  EXPECT_FALSE(j["stage_profile"].contains("external_forces"));  // no gravity in this scene
  EXPECT_TRUE(j["kinetic_energy_j"].contains("rotational"));
  // No gas: the counts' dispersion instead of clusters, an even gas (below 1) at the start,
  // in cells of ten diameters across the 0.0886 m box.
  ASSERT_TRUE(j.contains("count_dispersion"));
  EXPECT_LT(j["count_dispersion"]["index"].get<double>(), 1.0);
  EXPECT_EQ(j["count_dispersion"]["cells"][0].get<int>(), 18);
  // timeseries: header plus one row per 0.005 s from 0 to 0.05, the dispersion last.
  std::ifstream ts(dir / "timeseries.csv");
  int lines = 0;
  std::string header;
  for (std::string l; std::getline(ts, l);) {
    if (lines == 0) header = l;
    ++lines;
  }
  EXPECT_EQ(lines, 1 + 11);
  EXPECT_TRUE(header.ends_with(",count_dispersion")) << header;
  // No temporary files are left behind by the atomic writes.
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(Cli, SameSceneTwiceGivesIdenticalParticles) {
  const auto a = temp_dir("det_a"), b = temp_dir("det_b");
  ASSERT_EQ(riser("run " + kPreset + " --until 0.05 -q --out " + a.string()).status, 0);
  ASSERT_EQ(riser("run " + kPreset + " --until 0.05 -q --out " + b.string()).status, 0);
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  EXPECT_EQ(slurp(a / "particles.csv"), slurp(b / "particles.csv"));
}

TEST(Cli, ParticleSnapshotsAtIntervals) {
  const auto dir = temp_dir("snap");
  ASSERT_EQ(riser("run " + kPreset + " --until 0.03 -q --set output.particles_interval=0.01 --out " +
                  dir.string()).status, 0);
  for (int k = 0; k <= 3; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "particles_%05d.csv", k);
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
}

TEST(Cli, RiserSectionWithGasRunsAndWritesGasOutputs) {
  const auto dir = temp_dir("gas");
  const auto r = riser("run " + std::string(RISER_TEST_DATA_DIR) + "/mini-riser.toml -q --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"gas.csv", "gas_00000.csv", "gas_00001.csv", "gas_00002.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  std::ifstream ts(dir / "timeseries.csv");
  std::string header;
  std::getline(ts, header);
  EXPECT_NE(header.find("pressure_drop_pa"), std::string::npos) << header;
  EXPECT_NE(header.find("solids_fraction"), std::string::npos) << header;
  EXPECT_NE(header.find("solids_holdup_kg_m"), std::string::npos) << header;
  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in);
  for (const char* stage : {"void_fraction", "gas_solve", "gas_forces", "gas_sources", "drag_update", "external_forces", "free_flight", "outflow"})
    EXPECT_TRUE(j["stage_profile"].contains(stage)) << stage;
  // The pressure correction reached its default tolerance (1e-4), and the mass it leaves
  // unbalanced in a step is a small fraction of that, relative to rho / dt.
  EXPECT_LT(j["gas"]["last_solver_residual"].get<double>(), 1e-4);
  EXPECT_LT(j["gas"]["last_continuity_residual"].get<double>(), 1e-5);
}

TEST(Cli, LateralProfilesWithErrorBars) {
  const auto dir = temp_dir("profile");
  const auto r = riser("run " + std::string(RISER_TEST_DATA_DIR) + "/mini-riser.toml -q --out " + dir.string() +
                       " --set statistics.profile_heights=[0.02,0.05] --set statistics.average_from=0.004"
                       " --set statistics.batches=4 --set statistics.interval=1e-4 --set output.gas_interval=1e-4");
  ASSERT_EQ(r.status, 0) << r.output;
  // The same profile computed here from the gas snapshots of every step: the solids
  // fraction 1 - eps of each column, linear between the rows of cell centres around the
  // height (5 mm rows: 0.02 m and 0.05 m lie halfway between rows 3 and 4, 9 and 10),
  // sampled at steps 41-200 (after t = 0.004 s), in 4 batches of 40 samples.
  auto gas_eps = [&](int step) {
    std::ifstream in(dir / fmt::format("gas_{:05d}.csv", step));
    std::string line;
    std::getline(in, line);
    std::getline(in, line);  // i,j,x,y,eps,u,v,p
    std::vector<double> eps;
    while (std::getline(in, line)) {
      int i = 0, j = 0;
      double x = 0, y = 0, e = 0;
      if (std::sscanf(line.c_str(), "%d,%d,%lf,%lf,%lf", &i, &j, &x, &y, &e) == 5) eps.push_back(e);
    }
    return eps;  // row by row from the bottom, 4 columns
  };
  std::vector<std::vector<double>> eps_by_step(201);
  for (int step = 41; step <= 200; ++step) {
    eps_by_step[step] = gas_eps(step);
    ASSERT_EQ(eps_by_step[step].size(), 80u) << "gas snapshot of step " << step;
  }
  for (const auto& [f, lower_row] : {std::pair{"profile_0.020m.csv", 3}, std::pair{"profile_0.050m.csv", 9}}) {
    std::ifstream in(dir / f);
    ASSERT_TRUE(in) << f;
    std::string line;
    std::getline(in, line);
    EXPECT_NE(line.find("4 batches"), std::string::npos) << line;
    std::getline(in, line);
    EXPECT_EQ(line, "x_m,solids_fraction,standard_error");
    int column = 0;
    for (; std::getline(in, line); ++column) {
      double x = 0, phi = -1, err = -1;
      ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &x, &phi, &err), 3) << line;
      EXPECT_NEAR(x, (column + 0.5) * 0.005, 1e-12);
      std::vector<double> batch(4, 0.0);
      for (int step = 41; step <= 200; ++step) {
        const std::vector<double>& e = eps_by_step[step];
        const double solids = 1.0 - 0.5 * (e[lower_row * 4 + column] + e[(lower_row + 1) * 4 + column]);
        batch[(step - 41) / 40] += solids / 40.0;
      }
      const double mean = (batch[0] + batch[1] + batch[2] + batch[3]) / 4.0;
      double var = 0.0;
      for (double b : batch) var += (b - mean) * (b - mean);
      const double error = std::sqrt(var / 3.0 / 4.0);
      EXPECT_NEAR(phi, mean, 1e-12) << f << ", column " << column;
      EXPECT_NEAR(err, error, 1e-9 * error + 1e-15) << f << ", column " << column;
      EXPECT_GT(err, 0.0) << f << ", column " << column << ": the solids fraction varies in time";
    }
    EXPECT_EQ(column, 4);  // one per gas column
  }
  for (const char* f : {"clusters.csv", "wall_cluster_velocities.csv", "axial_profile.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  std::ifstream ts(dir / "timeseries.csv");
  std::string header;
  std::getline(ts, header);
  EXPECT_NE(header.find(",clusters"), std::string::npos) << header;
  EXPECT_NE(header.find(",mass_flux_out_kg_m2_s"), std::string::npos) << header;
  EXPECT_NE(header.find(",solids_fraction_band9"), std::string::npos) << header;
  // Without a gas there is no void fraction to profile.
  const auto bad = riser("check " + kPreset + " --set statistics.batches=4");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("[gas]"), std::string::npos) << bad.output;
}

TEST(Cli, SummaryCombinesSeedsOfACaseAndKeepsTheQuantitiesAsked) {
  // Two seeds of the fed mini riser with a short averaging window: one label makes them one
  // case, whose hold-up is the mean of the two runs' own window means.
  const std::string base = "run " + std::string(RISER_TEST_DATA_DIR) +
                           "/mini-riser.toml -q --set feed.mass_flux=25 --until 0.04 --set statistics.average_from=0.01"
                           " --set statistics.batches=3 --set statistics.interval=1e-3"
                           " --set statistics.profile_heights=[0.05]";
  std::vector<fs::path> dirs;
  double holdup_sum = 0.0;
  for (const char* seed : {"1", "2"}) {
    dirs.push_back(temp_dir(std::string("summary-") + seed));
    const auto r = riser(base + " --set seed=" + seed + " --out " + dirs.back().string());
    ASSERT_EQ(r.status, 0) << r.output;
    std::ifstream in(dirs.back() / "summary.json");
    holdup_sum += nlohmann::json::parse(in)["window"]["solids_holdup_kg_m"]["mean"].get<double>();
  }
  const fs::path csv = temp_dir("summary-table") / "table.csv";
  const auto r = riser("summary " + dirs[0].string() + " " + dirs[1].string() +
                       " --label mini mini --only solids_holdup_kg_m wall_core_ratio@0.05 --csv " + csv.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("| case | runs | solids_holdup_kg_m | wall_core_ratio@0.05 |"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("pressure_drop_pa"), std::string::npos) << r.output;  // not asked for
  EXPECT_NE(r.output.find("| mini | 2 |"), std::string::npos) << r.output;
  std::ifstream in(csv);
  std::string line;
  bool found = false;
  while (std::getline(in, line)) {
    if (line.rfind("mini,2,solids_holdup_kg_m,", 0) != 0) continue;
    found = true;
    const double mean = std::stod(line.substr(std::string("mini,2,solids_holdup_kg_m,").size()));
    EXPECT_NEAR(mean, 0.5 * holdup_sum, 1e-12 * holdup_sum) << line;
  }
  EXPECT_TRUE(found) << "no hold-up row in " << csv;
  const auto bad = riser("summary " + dirs[0].string() + " --only wall_core_ratio@0.3");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("--only wall_core_ratio@0.3: no run has this quantity"), std::string::npos) << bad.output;
}

TEST(Cli, SteadyFedRiserPassesItsFeedThroughTheOutlet) {
  // 25 kg/m^2 s fed at the bottom of the mini riser (0.1 m, 5 m/s): once the particles
  // have crossed it (well under 0.2 s) the mass flux out matches the feed. Over 0.1 s that
  // is about 145 particles: counting noise 8 %, so 25 % is three standard deviations.
  const auto dir = temp_dir("flux");
  const auto r = riser("run " + std::string(RISER_TEST_DATA_DIR) + "/mini-riser.toml -q --out " + dir.string() +
                       " --set feed.mass_flux=25 --until 0.6 --set output.interval=0.1");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream ts(dir / "timeseries.csv");
  std::string header, line;
  std::getline(ts, header);
  std::vector<std::string> names;
  {
    std::stringstream hs(header);
    for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  }
  const auto col = std::find(names.begin(), names.end(), "mass_flux_out_kg_m2_s") - names.begin();
  const auto tcol = std::find(names.begin(), names.end(), "time_s") - names.begin();
  int checked = 0;
  double sum = 0.0;
  while (std::getline(ts, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::stod(c));
    if (v[tcol] < 0.25) continue;
    EXPECT_NEAR(v[col], 25.0, 0.25 * 25.0) << line;
    sum += v[col];
    ++checked;
  }
  ASSERT_GE(checked, 3);
  // Over the whole window the count is larger and the bound tighter: three standard
  // deviations of the Poisson noise on the particles expected through the outlet (the
  // 2-D riser's mass flux is per area of the 2 cm x 1 diameter slab).
  const double bead_kg = 2620.0 * std::numbers::pi / 6.0 * std::pow(5e-4, 3);
  const double expected_count = 25.0 * 0.02 * 5e-4 * 0.1 * checked / bead_kg;
  EXPECT_NEAR(sum / checked, 25.0, 25.0 * 3.0 / std::sqrt(expected_count)) << expected_count << " particles expected";
}

std::string slurp_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Cli, ResumedRunMatchesTheUninterruptedOne) {
  // The teaching riser (gas, feed, outflow, statistics): 0 -> 0.1 s in one run, with
  // checkpoints along the way, against 0 -> 0.05 s resumed to 0.1 s on three threads
  // (--threads: the results do not depend on the number, and the first runs take the
  // machine's).
  const std::string scene = std::string(RISER_PRESETS_DIR) + "/riser-section.toml";
  const std::string common = " -q --set statistics.average_from=0.02";
  const auto whole = temp_dir("resume_whole"), part = temp_dir("resume_part");
  ASSERT_EQ(riser("run " + scene + common + " --set output.checkpoint_interval=0.013 --until 0.1 --out " +
                  whole.string()).status, 0);
  ASSERT_EQ(riser("run " + scene + common + " --until 0.05 --out " + part.string()).status, 0);
  ASSERT_TRUE(fs::exists(part / "checkpoint.rck"));
  const auto r = riser("run --resume " + (part / "checkpoint.rck").string() + " --until 0.1 --threads 3");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("resumed at t = 0.05 s"), std::string::npos) << r.output;
  for (const char* f : {"particles.csv", "timeseries.csv", "gas.csv", "profile_0.200m.csv", "clusters.csv"}) {
    // Both runs must have written it: two missing files would compare equal.
    ASSERT_TRUE(fs::exists(whole / f) && fs::exists(part / f)) << f;
    const std::string expected = slurp_file(whole / f);
    // The section has formed no wall cluster by 0.1 s: clusters.csv is its header alone.
    if (std::string_view(f) != "clusters.csv") {
      EXPECT_GT(std::count(expected.begin(), expected.end(), '\n'), 1) << f << " has no rows";
    }
    EXPECT_EQ(expected, slurp_file(part / f)) << f;
  }
}

TEST(Cli, InterruptWritesACheckpointThatResumes) {
  const auto dir = temp_dir("interrupt");
  // SIGINT after a moment: the outputs so far and a checkpoint, exit 130.
  // Interrupt once the run has said it started (its handler is installed by then).
  const std::string log = (dir / "log.txt").string();
  const auto r = riser("run " + kPreset + " --until 1000 --out " + dir.string() + " >" + log + " 2>&1 & pid=$!; " +
                       "for i in $(seq 300); do grep -q particles " + log + " && break; sleep 0.1; done; sleep 0.3; " +
                       "kill -INT $pid; wait $pid; s=$?; cat " + log + "; exit $s");
  EXPECT_EQ(r.status, 130) << r.output;
  EXPECT_NE(r.output.find("--resume"), std::string::npos) << r.output;
  ASSERT_TRUE(fs::exists(dir / "checkpoint.rck"));
  std::ifstream in(dir / "summary.json");
  const double stopped = nlohmann::json::parse(in)["sim_time_s"].get<double>();
  const auto resumed = riser("run --resume " + (dir / "checkpoint.rck").string() + " -q --until " +
                             std::to_string(stopped + 0.01));
  EXPECT_EQ(resumed.status, 0) << resumed.output;
  std::ifstream in2(dir / "summary.json");
  EXPECT_NEAR(nlohmann::json::parse(in2)["sim_time_s"].get<double>(), stopped + 0.01, 1e-9);
}

TEST(Cli, BadCheckpointsAreRefusedWithExit2) {
  const auto dir = temp_dir("bad_checkpoint");
  ASSERT_EQ(riser("run " + kPreset + " --until 0.01 -q --out " + dir.string()).status, 0);
  const std::string good = slurp_file(dir / "checkpoint.rck");
  auto attempt = [&](const std::string& content) {
    std::ofstream(dir / "bad.rck", std::ios::binary) << content;
    return riser("run --resume " + (dir / "bad.rck").string() + " --until 0.02 -q");
  };
  auto r = attempt(good.substr(0, good.size() / 2));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
  std::string corrupt = good;
  corrupt[good.size() / 2] ^= 0x01;
  r = attempt(corrupt);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("checksum"), std::string::npos) << r.output;
  std::string other = good;
  const int future = static_cast<unsigned char>(good[8]) + 1;  // the format version, plus one
  other[8] = static_cast<char>(future);
  r = attempt(other);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("version " + std::to_string(future)), std::string::npos) << r.output;
  r = riser("run --resume " + (dir / "checkpoint.rck").string() + " --set collision.e=0.5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--set"), std::string::npos) << r.output;
  r = riser("run --resume " + (dir / "checkpoint.rck").string() + " -q --until 0.01");  // already there
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--until"), std::string::npos) << r.output;
}

TEST(Cli, EveryPresetRunsItsFirstStepsAndWritesItsOutputs) {
  // What a user does first with each preset, for ten of its own steps: it loads, it steps,
  // and its outputs agree with each other.
  int presets = 0;
  for (const auto& entry : fs::directory_iterator(RISER_PRESETS_DIR)) {
    if (entry.path().extension() != ".toml") continue;
    ++presets;
    const std::string name = entry.path().stem().string();
    SCOPED_TRACE(name);
    const riser::Scene scene = riser::load_scene(entry.path());
    const auto dir = temp_dir("preset_" + name);
    const auto r = riser("run " + entry.path().string() + " -q --out " + dir.string() +
                         fmt::format(" --until {:.17g}", 10 * scene.dt_s));
    ASSERT_EQ(r.status, 0) << r.output;
    std::ifstream in(dir / "summary.json");
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["steps"].get<int>(), 10);
    EXPECT_NEAR(j["sim_time_s"].get<double>(), 10 * scene.dt_s, 1e-9 * scene.dt_s);
    const auto particles = j["particles"].get<std::size_t>();
    EXPECT_GT(particles, 0u) << "a preset with nothing in it after ten steps";
    std::ifstream csv(dir / "particles.csv");
    std::string line;
    std::size_t rows = 0;
    std::getline(csv, line);
    EXPECT_EQ(line, "id,x,y,vx,vy,omega");
    while (std::getline(csv, line)) ++rows;
    EXPECT_EQ(rows, particles) << "particles.csv against summary.json";
    std::ifstream ts(dir / "timeseries.csv");
    std::size_t ts_rows = 0;
    while (std::getline(ts, line)) ++ts_rows;
    EXPECT_GE(ts_rows, 2u) << "timeseries.csv: a header and the first row at least";
    EXPECT_TRUE(fs::exists(dir / "checkpoint.rck"));
    EXPECT_EQ(j.contains("gas"), scene.gas.enabled) << "a gas preset reports its gas, and only a gas preset";
  }
  EXPECT_GE(presets, 10);
}

#ifdef RISER_WITH_RENDER
using riser::test::ffprobe_frame_count;

TEST(CliRender, FramesAndAMovieWithoutADisplay) {
  const auto dir = temp_dir("render");
  const auto r = shell("env -u DISPLAY " + std::string(RISER_CLI) + " render " +
                       std::string(RISER_TEST_DATA_DIR) + "/mini-riser.toml --until 0.01 --every 0.002 --size 320x180 "
                       "--frames " + (dir / "frames").string() + " --movie " + (dir / "movie.mp4").string());
  ASSERT_EQ(r.status, 0) << r.output;
  // Frames at t = 0, 0.002, ..., 0.01.
  for (int k = 0; k < 6; ++k)
    EXPECT_TRUE(fs::exists(dir / "frames" / ("frame_0000" + std::to_string(k) + ".png"))) << k;
  EXPECT_FALSE(fs::exists(dir / "frames" / "frame_00006.png"));
  EXPECT_EQ(ffprobe_frame_count(dir / "movie.mp4"), 6);
  EXPECT_FALSE(fs::exists(dir / "movie.partial.mp4"));
}

TEST(CliRender, TheDemoCommandFilmsItsPreset) {
  // make demo's command (the Makefile) on its preset, for three frames instead of 201.
  const auto dir = temp_dir("demo");
  const auto r = shell("env -u DISPLAY " + std::string(RISER_CLI) + " render " + std::string(RISER_PRESETS_DIR) +
                       "/riser-dense-non-ideal.toml --until 0.002 --every 0.001 --zoom-at auto --size 320x180"
                       " --frames " + (dir / "frames").string() + " --movie " + (dir / "falling-wall-clusters.mp4").string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (int k = 0; k < 3; ++k)
    EXPECT_TRUE(fs::exists(dir / "frames" / ("frame_0000" + std::to_string(k) + ".png"))) << k;
  EXPECT_EQ(ffprobe_frame_count(dir / "falling-wall-clusters.mp4"), 3);
}

TEST(CliRender, BadOptionsAreRefusedWithExit2) {
  const auto dir = temp_dir("render_bad");
  const std::string base = "render " + std::string(RISER_TEST_DATA_DIR) + "/mini-riser.toml --until 0.001 --frames " +
                           dir.string();
  auto r = riser(base + " --field density");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("solids_fraction"), std::string::npos) << r.output;  // lists the choices
  r = riser(base + " --size 12x12");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--size"), std::string::npos) << r.output;
  r = riser(base + " --color hue");
  EXPECT_EQ(r.status, 2);
  r = riser(base + " --zoom-at middle");
  EXPECT_EQ(r.status, 2);
}

TEST(CliRender, PlotsOfRunOutputs) {
  const auto run = temp_dir("plot_run");
  ASSERT_EQ(riser("run " + std::string(RISER_TEST_DATA_DIR) + "/mini-riser.toml -q --out " + run.string() +
                  " --set statistics.profile_heights=[0.02] --set statistics.average_from=0.004"
                  " --set statistics.interval=1e-4 --set output.particles_interval=0.01"
                  " --set output.gas_interval=0.01").status, 0);
  for (const std::string kind : {"profile", "timeseries", "axial"}) {
    const fs::path png = run / (kind + ".png");
    const auto r = riser("plot " + kind + " " + run.string() + " " + run.string() + " --height 0.02 -o " + png.string());
    EXPECT_EQ(r.status, 0) << kind << r.output;
    EXPECT_GT(fs::file_size(png), 2000u) << kind;
  }
  // A particle snapshot as a picture (the paper's Fig. 1), with its time read from the file.
  const auto snap = riser("plot snapshot " + run.string() + " --index 1 --size 640x360 -o " + (run / "s.png").string());
  EXPECT_EQ(snap.status, 0) << snap.output;
  EXPECT_NE(snap.output.find("t = 0.01 s"), std::string::npos) << snap.output;
  EXPECT_GT(fs::file_size(run / "s.png"), 2000u);
  const auto bad = riser("plot timeseries " + run.string() + " --left no_such_column -o " + (run / "x.png").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("no_such_column"), std::string::npos) << bad.output;
}

TEST(CliRender, PlotsTheColumnsOfAnyCsvTable) {
  // `riser plot table`: columns of a numeric CSV (a benchmark's table, timeseries.csv)
  // against one of them; one curve per column and file.
  const auto dir = temp_dir("plot_table");
  {
    std::ofstream csv(dir / "cost.csv");
    csv << "# a comment line\nlog10 N,0.05 on,0.3 on\n3,1.0,1.0\n4,1.1,1.05\n5,1.4,1.3\n";
  }
  const std::string file = (dir / "cost.csv").string(), png = (dir / "cost.png").string();
  auto r = riser("plot table " + file + " " + file +
                 " --x 'log10 N' --y '0.05 on' '0.3 on' --y-label cost --legend top-left -o " + png);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_GT(fs::file_size(png), 2000u);
  r = riser("plot table " + file + " --x 'log10 N' --y '0.05 on' --legend middle -o " + png);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--legend"), std::string::npos) << r.output;
  // A missing column is named with the ones there are; a table needs its columns, and a
  // file (a run kind a directory).
  r = riser("plot table " + file + " --x 'log10 N' --y 0.1 -o " + png);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("no column '0.1'; it has log10 N, 0.05 on, 0.3 on"), std::string::npos) << r.output;
  r = riser("plot table " + file + " -o " + png);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--x COL and --y COL"), std::string::npos) << r.output;
  r = riser("plot table " + dir.string() + " --x a --y b -o " + png);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("is not a CSV file"), std::string::npos) << r.output;
  r = riser("plot timeseries " + file + " -o " + png);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("is not a run's output directory"), std::string::npos) << r.output;
  {
    std::ofstream csv(dir / "words.csv");
    csv << "case,error\nHaff,0.02\n";
  }
  r = riser("plot table " + (dir / "words.csv").string() + " --x case --y error -o " + png);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("words.csv:2: 'Haff' is not a number"), std::string::npos) << r.output;
}

TEST(Cli, EveryTimeseriesColumnHasALabelForThePlots) {
  // riser plot labels its axes in words and units (timeseries_column_label): a column
  // added to timeseries.csv without a label would show up here, under its bare name.
  const auto riser_run = temp_dir("labels_riser"), ball_run = temp_dir("labels_ball");
  ASSERT_EQ(riser("run " + std::string(RISER_TEST_DATA_DIR) + "/mini-riser.toml --until 0.002 -q --out " +
                  riser_run.string() + " --set statistics.profile_heights=[0.02]").status, 0);
  ASSERT_EQ(riser("run " + std::string(RISER_PRESETS_DIR) + "/bouncing-ball.toml --until 0.01 -q --out " +
                  ball_run.string()).status, 0);
  std::size_t columns = 0;
  for (const fs::path& run : {riser_run, ball_run}) {
    std::ifstream ts(run / "timeseries.csv");
    std::string header;
    std::getline(ts, header);
    std::stringstream names(header);
    for (std::string name; std::getline(names, name, ',');) {
      ++columns;
      EXPECT_NE(riser::timeseries_column_label(name), name) << run << ": " << name;
    }
  }
  EXPECT_GT(columns, 40u);  // with gas and statistics, and without gas under gravity
  EXPECT_EQ(riser::timeseries_column_label("solids_holdup_kg_m"), "solids hold-up (kg/m)");
  EXPECT_EQ(riser::timeseries_column_label("no_such_column"), "no_such_column");
}

TEST(CliRender, ABouncingBallRecordsAndPlotsTheEnergyItKeepsAtEachBounce) {
  // Under gravity without a gas, timeseries.csv has the height and the energy above the
  // floor; the preset's bead (e = 0.9) bounces at 0.143 s and keeps e^2 = 0.81 of it (the
  // rows are 1 ms apart; LiveRunner's test explains the tolerance). The plot's defaults
  // follow.
  const auto run = temp_dir("plot_ball");
  ASSERT_EQ(riser("run " + std::string(RISER_PRESETS_DIR) + "/bouncing-ball.toml --until 0.3 -q --out " +
                  run.string()).status, 0);
  std::ifstream ts(run / "timeseries.csv");
  std::string header, line;
  std::getline(ts, header);
  ASSERT_NE(header.find(",height_m,energy_above_floor_j"), std::string::npos) << header;
  std::vector<double> time, energy;
  while (std::getline(ts, line)) {
    time.push_back(std::stod(line.substr(0, line.find(','))));
    energy.push_back(std::stod(line.substr(line.rfind(',') + 1)));
  }
  ASSERT_GT(time.size(), 150u);
  EXPECT_NEAR(time[140], 0.140, 1e-12);
  EXPECT_NEAR(time[146], 0.146, 1e-12);
  EXPECT_NEAR(energy[146] / energy[140], 0.81, 1.2e-3);
  EXPECT_NEAR(energy[140] / energy[0], 1.0, 1.2e-3);
  const fs::path png = run / "ts.png";
  const auto r = riser("plot timeseries " + run.string() + " -o " + png.string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_GT(fs::file_size(png), 2000u);
}

TEST(CliRender, AGranularGasPlotsItsTemperatureAndDispersionByDefault) {
  // A run without gas has no hold-up or pressure drop: the defaults follow what it has.
  const auto run = temp_dir("plot_gas");
  ASSERT_EQ(riser("run " + kPreset + " --until 0.05 -q --out " + run.string()).status, 0);
  const fs::path png = run / "ts.png";
  const auto r = riser("plot timeseries " + run.string() + " -o " + png.string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_GT(fs::file_size(png), 2000u);
}
#endif

TEST(Cli, ADtThatCannotBeStableIsRefusedAtLoadTime) {
  // The paper's riser: 5 m/s through 5 mm cells allows at most 0.5 ms.
  const std::string riser_scene = std::string(RISER_PRESETS_DIR) + "/riser-non-ideal.toml";
  auto r = riser("check " + riser_scene + " --set time.dt=1e-3");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("time.dt"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cannot be stable"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("use time.dt <= 0.000499 s"), std::string::npos) << r.output;
  EXPECT_EQ(riser("check " + riser_scene + " --set time.dt=4e-4").status, 0);
}

TEST(Cli, ARunThatFailsAStepStopsWithADiagnosticAndACheckpoint) {
  // A packed bed settling in a weak gas stream, with an event cap far below its bursts of
  // collisions: a step fails deterministically, and the run says why and keeps its last
  // sound state.
  const auto dir = temp_dir("unstable");
  const std::string scene = std::string(RISER_TEST_DATA_DIR) + "/packed-inflow.toml";
  const std::string failing = " --set gas.inflow_velocity=1.0 --set engine.max_events_per_step=20";
  auto r = riser("run " + scene + " -q" + failing + " --out " + dir.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("the run stopped: at t = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("engine.max_events_per_step = 20"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the last sound state, t = 0 s"), std::string::npos) << r.output;
  // The checkpoint holds that state: it loads, and continuing fails the same way.
  r = riser("run --resume " + (dir / "checkpoint.rck").string() + " -q --out " + (dir / "again").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("engine.max_events_per_step = 20"), std::string::npos) << r.output;
}

TEST(Cli, CheckValidatesWithoutRunning) {
  auto r = riser("check " + kPreset);
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("OK"), std::string::npos);
  r = riser("check " + kPreset + " --set collision.mu=-2");
  EXPECT_EQ(r.status, 2);
}

}  // namespace
