// libFuzzer target: scene files (make test-fuzz). Any bytes must give a SceneError (a
// clear message) or a scene; a scene small enough to run here runs a few steps, which may
// end in a PlacementError or a StepFailure, never in a crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "engine/scene_loader.hpp"
#include "small_scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    riser::fuzz::run_a_few_steps(riser::parse_scene(text, "fuzz.toml", "/nonexistent"));
  } catch (const riser::SceneError&) {
  }
  return 0;
}
