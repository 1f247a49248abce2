// libFuzzer target: checkpoints (make test-fuzz). The first byte chooses what the rest is:
// even, a whole checkpoint file (header, length and checksum first); odd, a payload that
// has passed the checksum, so that mutations reach the sections behind it. Either must give
// a CheckpointError (or a SceneError for the embedded scene) or a restored run.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "engine/checkpoint.hpp"
#include "engine/event_driver.hpp"
#include "engine/placement.hpp"
#include "engine/scene_loader.hpp"
#include "engine/simulation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const std::string payload = (data[0] & 1) ? std::string(bytes) : riser::checkpoint_payload_of(bytes, "fuzz.rck");
    riser::ByteReader r(payload);
    const riser::CheckpointScene source = riser::load_scene_source(r);
    riser::Scene scene = riser::parse_scene(source.text, source.source, "/nonexistent", source.overrides);
    scene.engine.threads = 1;
    // A capped step in a second under the sanitizers, not in fifteen: a mutated speed that
    // crosses the domain millions of times a step makes every event search the whole grid
    // (fuzz/seeds/README.md, fast-particle).
    scene.engine.max_events_per_step = 10000;
    riser::Simulation sim(scene, r);
    sim.step();
  } catch (const riser::CheckpointError&) {
  } catch (const riser::SceneError&) {
  } catch (const riser::PlacementError&) {
  } catch (const riser::StepFailure&) {
  }
  return 0;
}
