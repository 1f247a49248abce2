// libFuzzer target: scene files (make test-fuzz). Any bytes must give a SceneError (a
// clear message) or a scene; a scene small enough to run here runs a few steps, which may
// end in a PlacementError or a StepFailure, never in a crash.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string_view>

#include "engine/event_driver.hpp"
#include "engine/placement.hpp"
#include "engine/scene_loader.hpp"
#include "engine/simulation.hpp"

namespace {

// Runs only scenes that take milliseconds: a fuzzer that waits on a 1e6-particle
// placement finds nothing.
bool small_enough(const riser::Scene& s) {
  double particles = static_cast<double>(s.particles.list.size());
  if (s.particles.random) {
    const double r = 0.5 * s.particles.diameter_m;
    particles += s.particles.random->count > 0
                     ? static_cast<double>(s.particles.random->count)
                     : s.particles.random->area_fraction * s.domain.area() / (std::numbers::pi * r * r);
  }
  const double cells = s.gas.enabled ? static_cast<double>(s.gas.cells_x) * s.gas.cells_y : 0.0;
  const double feed_per_step = s.feed.mass_flux_kg_m2_s * s.domain.width * s.dt_s /
                               (std::numbers::pi / 6.0 * std::pow(s.particles.diameter_m, 2) * s.particles.density_kg_m3);
  const double neighbour_cells = s.domain.area() / std::pow(s.particles.diameter_m, 2);
  return particles <= 300 && cells <= 4096 && feed_per_step <= 50 && neighbour_cells <= 1e6;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    riser::Scene s = riser::parse_scene(text, "fuzz.toml", "/nonexistent");
    if (!small_enough(s)) return 0;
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
