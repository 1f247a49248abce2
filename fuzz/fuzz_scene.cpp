// libFuzzer target: scene files (make test-fuzz). Any bytes must give a SceneError (a
// clear message) or a scene; a scene small enough to run here runs a few steps, which may
// end in a PlacementError or a StepFailure, never in a crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "engine/event_driver.hpp"
#include "engine/placement.hpp"
#include "engine/scene_loader.hpp"
#include "engine/simulation.hpp"
#include "small_scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    riser::Scene s = riser::parse_scene(text, "fuzz.toml", "/nonexistent");
    if (!riser::fuzz::small_enough(s)) return 0;
    s.engine.threads = 1;
    s.engine.max_events_per_step = 100000;
    riser::Simulation sim(s);
    for (int k = 0; k < 3; ++k) sim.step();
  } catch (const riser::SceneError&) {
  } catch (const riser::PlacementError&) {
  } catch (const riser::StepFailure&) {
  }
  return 0;
}
