// riser: the headless command line of RiserLab.
//   riser run SCENE.toml [--set key=value]... [--until SECONDS] [--out DIR]
//   riser run --resume CHECKPOINT [--until SECONDS] [--out DIR]
//   riser check SCENE.toml [--set key=value]...
// Exit codes: 0 success, 1 the run failed (a step could not finish, output could not be
// written), 2 bad input (scene file, --set value, command line), 130 interrupted.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "app/bench_command.hpp"
#include "app/progress.hpp"
#include "app/run_setup.hpp"
#include "app/summary_command.hpp"
#ifdef RISER_WITH_RENDER
#include "app/paraview_output.hpp"
#include "app/plot_command.hpp"
#include "app/render_command.hpp"
#endif
#include "engine/atomic_file.hpp"
#include "engine/checkpoint.hpp"
#include "engine/event_driver.hpp"
#include "engine/placement.hpp"
#include "engine/run_recorder.hpp"
#include "engine/scene_loader.hpp"
#include "engine/simulation.hpp"
#include "engine/version.hpp"

namespace {

constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInterrupted = 130;


struct RunOptions {
  std::string scene;
  std::vector<std::string> overrides;
  double until_s = -1.0;
  std::string out;
  std::string resume;
  std::optional<int> threads;
  bool quiet = false;
};

// The checkpoint: the scene's text and overrides, then the simulation and the recorder.
std::string checkpoint_payload(const riser::CheckpointScene& source, const riser::Simulation& sim,
                               const riser::RunRecorder& recorder) {
  riser::ByteWriter w;
  riser::save_scene_source(w, source);
  sim.save(w);
  recorder.save(w);
  return w.bytes();
}

void write_checkpoint(const std::filesystem::path& path, const riser::CheckpointScene& source,
                      const riser::Simulation& sim, const riser::RunRecorder& recorder) {
  riser::write_checkpoint_file(path, checkpoint_payload(source, sim, recorder));
}

int run(const RunOptions& o) {
  riser::app::RunSetup setup = o.resume.empty()
                                    ? riser::app::start_from_scene(o.scene, o.overrides, o.until_s, o.threads)
                                    : riser::app::resume_from_checkpoint(o.resume, o.until_s, o.threads);
  const riser::Scene& scene = setup.scene;
  const riser::CheckpointScene& source = setup.source;
  std::filesystem::path out;
  std::unique_ptr<riser::RunRecorder> recorder_ptr;
  if (setup.rest) {
    out = o.out.empty() ? std::filesystem::path(o.resume).parent_path() : std::filesystem::path(o.out);
    if (out.empty()) out = ".";
    try {
      recorder_ptr = std::make_unique<riser::RunRecorder>(out, *setup.sim, *setup.rest);
    } catch (const riser::CheckpointError& e) {
      throw riser::CheckpointError(fmt::format("{}: {}", o.resume, e.what()));
    }
    if (!setup.rest->at_end())
      throw riser::CheckpointError(fmt::format("{}: unexpected data after the recorder state", o.resume));
  } else {
    out = o.out.empty() ? riser::app::default_out_dir(scene, o.scene) : std::filesystem::path(o.out);
    recorder_ptr = std::make_unique<riser::RunRecorder>(out, *setup.sim);
  }
  std::unique_ptr<riser::Simulation>& sim_ptr = setup.sim;
  riser::Simulation& sim = *sim_ptr;
#ifdef RISER_WITH_RENDER
  std::optional<riser::app::ParaviewOutput> paraview;
  if (scene.output.paraview_interval_s > 0.0) paraview.emplace(out, sim, static_cast<bool>(setup.rest));
#else
  if (scene.output.paraview_interval_s > 0.0)
    throw riser::OutputError("output.paraview_interval: this riser was built without render/ (VTK)");
#endif
  riser::RunRecorder& recorder = *recorder_ptr;
  const std::filesystem::path checkpoint = out / riser::app::kCheckpointName;
  const auto checkpoint_every = scene.output.checkpoint_interval_s > 0.0
                                    ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(
                                                                     scene.output.checkpoint_interval_s / scene.dt_s)))
                                    : 0;
  // Before the first line, so that whoever reads it may interrupt.
  riser::app::install_interrupt_handler();
  if (!o.quiet)
    fmt::print(stderr, "riser: {} ({} particles, dt = {:g} s, {} t = {:g} s; stages: {})\n", scene.title,
               sim.particles().size(), scene.dt_s,
               o.resume.empty() ? "to" : fmt::format("resumed at t = {:g} s, to", sim.time()), scene.end_time_s,
               fmt::join(sim.profile().names(), ", "));

  riser::app::Progress progress(sim.time(), scene.end_time_s, !o.quiet);
  const auto wall_start = std::chrono::steady_clock::now();
  const auto target = static_cast<std::uint64_t>(std::llround(scene.end_time_s / scene.dt_s));
  int status = 0;
  // The last sound state, kept in memory at every output interval but at most every 0.1
  // simulated seconds (the state carries the run's records, megabytes by the end of a long
  // riser run): a run that goes unstable leaves it as its checkpoint.
  const auto sound_every = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(std::max(scene.output.interval_s, 0.1) / scene.dt_s)));
  std::string sound_state = checkpoint_payload(source, sim, recorder);
  double sound_time = sim.time();
  try {
    while (sim.steps() < target) {
      if (riser::app::interrupted()) {
        status = kExitInterrupted;
        break;
      }
      sim.step();
      recorder.after_step(sim);
#ifdef RISER_WITH_RENDER
      if (paraview) paraview->after_step(sim);
#endif
      if (checkpoint_every > 0 && sim.steps() % checkpoint_every == 0)
        write_checkpoint(checkpoint, source, sim, recorder);
      if (sim.steps() % sound_every == 0) {
        sound_state = checkpoint_payload(source, sim, recorder);
        sound_time = sim.time();
      }
      progress.update(sim.time(), sim.particles().size());
    }
  } catch (const riser::StepFailure& e) {
    fmt::print(stderr, "\nriser: error: the run stopped: {}\n", e.what());
    status = kExitRunFailed;
    riser::write_checkpoint_file(checkpoint, sound_state);
    fmt::print(stderr,
               "riser: the last sound state, t = {:g} s, is in {} (look at it with riser render --resume; "
               "the outputs in {} run to the failure)\n",
               sound_time, checkpoint.string(), out.string());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  // A failed step leaves the state mid-step: the checkpoint is then the last sound state,
  // written above. It comes before finish(), whose closing row a continued run must not
  // repeat.
  if (status != kExitRunFailed) write_checkpoint(checkpoint, source, sim, recorder);
  recorder.finish(sim, wall);
  if (status == 0) progress.finish(sim.time(), sim.particles().size());
  if (status == kExitInterrupted)
    fmt::print(stderr, "\nriser: interrupted at t = {:g} s; outputs so far are in {}; continue with: riser run --resume {}\n",
               sim.time(), out.string(), checkpoint.string());
  if (!o.quiet && status == 0) {
    fmt::print(stderr, "riser: done in {:.2f} s wall; outputs in {}\n", wall, out.string());
    const auto& c = sim.event_counters();
    fmt::print(stderr, "riser: {} particle and {} wall collisions, {} made elastic by the collapse remedy\n",
               c.collisions_pp, c.collisions_pw, c.collapse_remedies);
    const auto& prof = sim.profile();
    for (std::size_t i = 0; i < prof.names().size(); ++i)
      fmt::print(stderr, "riser:   stage {:<16} {:9.3f} s  {:5.1f}%\n", prof.names()[i], prof.seconds()[i],
                 100.0 * prof.seconds()[i] / std::max(prof.total(), 1e-300));
  }
  return status;
}

int check(const RunOptions& o) {
  const riser::Scene s = riser::load_scene(o.scene, o.overrides);
  fmt::print("{}: OK: \"{}\", domain {:g} x {:g} m, dt = {:g} s, end = {:g} s\n", o.scene, s.title,
             s.domain.width, s.domain.height, s.dt_s, s.end_time_s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"riser: headless runs of the RiserLab gas-solid riser simulator"};
  app.set_version_flag("--version", std::string("riser ") + riser::kVersion);
  app.require_subcommand(1);

  RunOptions opts;
  auto add_scene_options = [&](CLI::App* cmd, bool required) {
    cmd->add_option("scene", opts.scene, "Scene file (TOML), e.g. presets/granular-gas.toml")
        ->required(required)
        ->check(CLI::ExistingFile);
    cmd->add_option("--set", opts.overrides,
                    "Override a scene key, dotted TOML path: --set collision.e=0.9 (repeatable)")
        ->take_all()
        ->allow_extra_args(false);
  };
  CLI::App* run_cmd = app.add_subcommand("run", "Run a scene and write its outputs");
  add_scene_options(run_cmd, false);
  run_cmd->add_option("--resume", opts.resume,
                      "Continue a run from its checkpoint (OUT/checkpoint.rck) instead of a scene file")
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--until", opts.until_s, "Simulated end time in seconds (overrides time.end)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_option("--out", opts.out, "Output directory (default: output.dir, or out/<scene name>)");
  run_cmd->add_option("--threads", opts.threads,
                      "Threads to step with (overrides engine.threads; 0 = automatic); the results do not "
                      "depend on it, so a resumed run may change it")
      ->check(CLI::Range(0, 256));
  run_cmd->add_flag("-q,--quiet", opts.quiet, "No progress output");

  CLI::App* check_cmd = app.add_subcommand("check", "Validate a scene file without running it");
  add_scene_options(check_cmd, true);
#ifdef RISER_WITH_RENDER
  riser::app::RenderOptions render_opts;
  CLI::App* render_cmd = riser::app::add_render_command(app, render_opts);
  riser::app::PlotOptions plot_opts;
  CLI::App* plot_cmd = riser::app::add_plot_command(app, plot_opts);
#endif
  riser::app::SummaryOptions summary_opts;
  CLI::App* summary_cmd = riser::app::add_summary_command(app, summary_opts);
  riser::app::BenchOptions bench_opts;
  CLI::App* bench_cmd = riser::app::add_bench_command(app, bench_opts);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  if (*run_cmd && opts.resume.empty() == opts.scene.empty()) {
    std::fputs(opts.scene.empty() ? "riser: error: run: give a scene file, or --resume CHECKPOINT\n"
                                          : "riser: error: run: give a scene file or --resume CHECKPOINT, not both\n",
               stderr);
    return kExitBadInput;
  }
  if (*run_cmd && !opts.resume.empty() && !opts.overrides.empty()) {
    fmt::print(stderr,
               "riser: error: run: --set cannot change a resumed run (it continues the checkpointed scene "
               "exactly); use --until to run longer\n");
    return kExitBadInput;
  }
  try {
    if (*run_cmd) return run(opts);
#ifdef RISER_WITH_RENDER
    if (*render_cmd) return riser::app::run_render(render_opts);
    if (*plot_cmd) return riser::app::run_plot(plot_opts);
#endif
    if (*bench_cmd) return riser::app::run_bench(bench_opts);
    if (*summary_cmd) return riser::app::run_summary(summary_opts);
    if (*check_cmd) return check(opts);
  } catch (const riser::SceneError& e) {
    for (const auto& p : e.problems()) fmt::print(stderr, "riser: error: {}\n", p);
    return kExitBadInput;
  } catch (const riser::PlacementError& e) {
    fmt::print(stderr, "riser: error: {}: {}\n", opts.scene, e.what());
    return kExitBadInput;
  } catch (const riser::CheckpointError& e) {
    fmt::print(stderr, "riser: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const riser::OutputError& e) {
    fmt::print(stderr, "riser: error: {}\n", e.what());
    return kExitRunFailed;
  }
  return 0;
}
