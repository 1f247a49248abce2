#pragma once
// What the fuzz targets run: only scenes that take milliseconds. A fuzzer that waits on a
// 1e6-particle placement finds nothing.
#include <cmath>
#include <numbers>

#include "engine/event_driver.hpp"
#include "engine/placement.hpp"
#include "engine/scene.hpp"
#include "engine/simulation.hpp"

namespace riser::fuzz {

inline bool small_enough(const Scene& s) {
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

// A scene small enough runs three steps on one thread, with a step capped at 10^5 events;
// a placement that finds no room or a step that stops with its diagnostic is a fine end.
inline void run_a_few_steps(Scene s) {
  if (!small_enough(s)) return;
  s.engine.threads = 1;
  s.engine.max_events_per_step = 100000;
  try {
    Simulation sim(s);
    for (int k = 0; k < 3; ++k) sim.step();
  } catch (const PlacementError&) {
  } catch (const StepFailure&) {
  }
}

}  // namespace riser::fuzz
