#include "app/run_setup.hpp"

#include <atomic>
#include <csignal>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "engine/scene_loader.hpp"

namespace riser::app {
namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted = true; }
}  // namespace

void install_interrupt_handler() {
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}
bool interrupted() { return g_interrupted; }

std::filesystem::path default_out_dir(const Scene& s, const std::string& scene_file) {
  if (!s.output.dir.empty()) return s.output.dir;
  return std::filesystem::path("out") / std::filesystem::path(scene_file).stem();
}

RunSetup start_from_scene(const std::string& scene_file, const std::vector<std::string>& overrides, double until_s,
                          std::optional<int> threads) {
  const std::filesystem::path file(scene_file);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError({fmt::format("{}: cannot open the scene file", file.string())});
  std::stringstream text;
  text << in.rdbuf();
  RunSetup r;
  // Absolute, so that a resumed run finds relative paths from any working directory.
  r.source.source = std::filesystem::absolute(file).lexically_normal().string();
  r.source.text = text.str();
  r.source.overrides = overrides;
  r.scene = parse_scene(r.source.text, file.string(), file.parent_path(), overrides);
  if (until_s > 0.0) r.scene.end_time_s = until_s;
  if (threads) r.scene.engine.threads = *threads;
  r.sim = std::make_unique<Simulation>(r.scene);
  return r;
}

RunSetup resume_from_checkpoint(const std::filesystem::path& checkpoint, double until_s,
                                std::optional<int> threads) {
  RunSetup r;
  r.payload = std::make_unique<std::string>(read_checkpoint_file(checkpoint));
  r.rest.emplace(*r.payload);
  try {
    r.source = load_scene_source(*r.rest);
    r.scene = parse_scene(r.source.text, r.source.source, std::filesystem::path(r.source.source).parent_path(),
                          r.source.overrides);
    if (until_s > 0.0) r.scene.end_time_s = until_s;
    if (threads) r.scene.engine.threads = *threads;
    r.sim = std::make_unique<Simulation>(r.scene, *r.rest);
  } catch (const CheckpointError& e) {
    throw CheckpointError(fmt::format("{}: {}", checkpoint.string(), e.what()));
  }
  if (r.sim->time() >= r.scene.end_time_s * (1.0 - 1e-12))
    throw CheckpointError(fmt::format(
        "{}: the checkpoint is at t = {:g} s, already at the end time {:g} s; pass --until to run longer",
        checkpoint.string(), r.sim->time(), r.scene.end_time_s));
  return r;
}

}  // namespace riser::app
