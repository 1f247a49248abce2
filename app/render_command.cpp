#include "app/render_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "app/progress.hpp"
#include "app/run_setup.hpp"
#include "app/size_option.hpp"
#include "engine/event_driver.hpp"
#include "engine/snapshot.hpp"
#include "render/frame_pipeline.hpp"
#include "render/movie.hpp"

namespace riser::app {
namespace {

constexpr int kExitRunFailed = 1, kExitBadInput = 2, kExitInterrupted = 130;

struct BadOption {
  std::string message;
};

std::pair<int, int> frame_size(const std::string& text) {
  const auto size = parse_size(text, 64, 64);
  if (!size)
    throw BadOption{fmt::format("--size '{}': expected WIDTHxHEIGHT in pixels, each 64 to 8192, e.g. 1280x720", text)};
  return *size;
}

render::ViewOptions parse_view(const RenderOptions& o) {
  render::ViewOptions v;
  const auto field = render::field_from_name(o.field);
  if (!field) throw BadOption{fmt::format("--field '{}': expected one of {}", o.field, render::field_names())};
  const auto color = render::particle_color_from_name(o.color);
  if (!color)
    throw BadOption{fmt::format("--color '{}': expected one of {}", o.color, render::particle_color_names())};
  v.field = *field;
  v.color = *color;
  v.arrows = o.arrows;
  v.zoom_height_m = o.zoom_height_m;
  if (o.zoom_at != "auto") {
    char* end = nullptr;
    const double y = std::strtod(o.zoom_at.c_str(), &end);
    if (end == o.zoom_at.c_str() || *end != '\0' || !std::isfinite(y))
      throw BadOption{fmt::format("--zoom-at '{}': expected a height in m, or auto (follow the densest region)",
                                  o.zoom_at)};
    v.zoom_center = y;
  }
  return v;
}

}  // namespace

CLI::App* add_render_command(CLI::App& app, RenderOptions& o) {
  CLI::App* cmd = app.add_subcommand("render", "Run a scene and render movie frames headless (OSMesa, no display)");
  cmd->add_option("scene", o.scene, "Scene file (TOML)")->check(CLI::ExistingFile);
  cmd->add_option("--resume", o.resume, "Start from a checkpoint instead of a scene file")->check(CLI::ExistingFile);
  cmd->add_option("--set", o.overrides, "Override a scene key (as for run)")->take_all()->allow_extra_args(false);
  cmd->add_option("--until", o.until_s, "Simulated end time in seconds")->check(CLI::PositiveNumber);
  cmd->add_option("--frames", o.frames, "Directory for the numbered PNG frames")->required();
  cmd->add_option("--every", o.every_s, "Simulated seconds between frames (default 0.02)")->check(CLI::PositiveNumber);
  cmd->add_option("--size", o.size, "Frame size WIDTHxHEIGHT (default 1280x720)");
  cmd->add_option("--field", o.field, "Gas field under the particles: " + render::field_names());
  cmd->add_option("--color", o.color, "What colours the particles: " + render::particle_color_names());
  cmd->add_option("--zoom-at", o.zoom_at, "Height (m) of the magnified window, or auto (the densest region)");
  cmd->add_option("--zoom-height", o.zoom_height_m, "Height (m) the magnified window shows (default: fit the width)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--arrows", o.arrows, "Gas velocity arrows in the magnified window");
  cmd->add_option("--movie", o.movie, "Also encode the frames as an MP4 (H.264) movie");
  cmd->add_option("--fps", o.fps, "Movie frames per second (default: real time, at most 60)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("-q,--quiet", o.quiet, "No progress output");
  return cmd;
}

int run_render(const RenderOptions& o) {
  render::FrameSettings settings;
  try {
    if (o.scene.empty() == o.resume.empty()) throw BadOption{"render: give a scene file or --resume CHECKPOINT"};
    if (!o.resume.empty() && !o.overrides.empty())
      throw BadOption{"render: --set cannot change a resumed run; use --until to run longer"};
    std::tie(settings.width, settings.height) = frame_size(o.size);
    settings.view = parse_view(o);
  } catch (const BadOption& e) {
    fmt::print(stderr, "riser: error: {}\n", e.message);
    return kExitBadInput;
  }
  RunSetup setup = o.resume.empty() ? start_from_scene(o.scene, o.overrides, o.until_s)
                                    : resume_from_checkpoint(o.resume, o.until_s);
  Simulation& sim = *setup.sim;
  settings.dir = o.frames;
  std::error_code ec;
  std::filesystem::create_directories(settings.dir, ec);
  if (ec) {
    fmt::print(stderr, "riser: error: cannot create {}: {}\n", settings.dir.string(), ec.message());
    return kExitRunFailed;
  }
  // Frames from an earlier render would join the movie: clear them.
  for (int k = 0; std::filesystem::remove(settings.dir / render::frame_name(k), ec); ++k) {
  }

  const double dt = setup.scene.dt_s;
  const auto every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(o.every_s / dt)));
  const auto target = static_cast<std::uint64_t>(std::llround(setup.scene.end_time_s / dt));
  if (!o.quiet)
    fmt::print(stderr, "riser: rendering {} at {}x{} every {:g} s to t = {:g} s into {}\n", setup.scene.title,
               settings.width, settings.height, static_cast<double>(every) * dt, setup.scene.end_time_s,
               settings.dir.string());
  install_interrupt_handler();
  Progress progress(sim.time(), setup.scene.end_time_s, !o.quiet);
  int status = 0;
  int frames = 0;
  const auto wall_start = std::chrono::steady_clock::now();
  double render_s = 0.0;
  {
    render::FramePipeline pipeline(settings);
    try {
      pipeline.submit(take_snapshot(sim));
      while (sim.steps() < target) {
        if (interrupted()) {
          status = kExitInterrupted;
          break;
        }
        sim.step();
        if (sim.steps() % every == 0) pipeline.submit(take_snapshot(sim));
        progress.update(sim.time(), sim.particles().size());
      }
    } catch (const StepFailure& e) {
      fmt::print(stderr, "\nriser: error: the run stopped: {}\n", e.what());
      status = kExitRunFailed;
    }
    frames = pipeline.finish();
    render_s = pipeline.render_seconds();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (status == 0) progress.finish(sim.time(), sim.particles().size());
  if (!o.quiet)
    fmt::print(stderr, "riser: {} frames in {} ({:.1f} ms per frame on the render thread; {:.1f} s wall)\n", frames,
               settings.dir.string(), 1e3 * render_s / std::max(frames, 1), wall);
  if (!o.movie.empty() && frames > 0) {
    const double fps = o.fps > 0.0 ? o.fps : std::min(60.0, 1.0 / (static_cast<double>(every) * dt));
    render::encode_movie(settings.dir, fps, o.movie);
    if (!o.quiet) fmt::print(stderr, "riser: movie {} ({} frames at {:g} fps)\n", o.movie, frames, fps);
  }
  return status;
}

}  // namespace riser::app
