#pragma once
// The start of a run for the commands that step a simulation (run, render): from a scene
// file with overrides, or from a checkpoint, which carries its own scene.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/checkpoint.hpp"
#include "engine/scene.hpp"
#include "engine/simulation.hpp"

namespace riser::app {

inline constexpr const char* kCheckpointName = "checkpoint.rck";

struct RunSetup {
  CheckpointScene source;  // what a checkpoint of this run must carry
  Scene scene;
  std::unique_ptr<Simulation> sim;
  // After a resume: the rest of the checkpoint (the recorder's state) for whoever wants it.
  // (The bytes live on the heap so that the reader stays valid when RunSetup moves.)
  std::unique_ptr<std::string> payload;
  std::optional<ByteReader> rest;
};

// Throws SceneError, PlacementError or CheckpointError (naming the file) for bad input.
// threads, when given, replaces engine.threads: results do not depend on it, so it may
// change on a resume too.
RunSetup start_from_scene(const std::string& scene_file, const std::vector<std::string>& overrides, double until_s,
                          std::optional<int> threads = std::nullopt);
RunSetup resume_from_checkpoint(const std::filesystem::path& checkpoint, double until_s,
                                std::optional<int> threads = std::nullopt);

// Ctrl-C and SIGTERM set a flag that the stepping loops check at each step boundary.
void install_interrupt_handler();
bool interrupted();

// output.dir, or out/<scene file name>.
std::filesystem::path default_out_dir(const Scene& s, const std::string& scene_file);

}  // namespace riser::app
