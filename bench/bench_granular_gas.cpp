// Collisions per second and particle-steps per second of the event-driven engine on a 2-D
// elastic granular gas in a periodic box (issue 2 targets; docs/performance.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "engine/simulation.hpp"

namespace {

// look_ahead: -1 the engine's threshold, 0 never, 1 always (EngineSpec::look_ahead_particles).
riser::Scene gas_scene(double area_fraction, int n, double cell_factor, int look_ahead) {
  riser::Scene s;
  s.title = "bench";
  const double d = 5e-4;
  const double side = std::sqrt(n * std::numbers::pi * d * d / 4.0 / area_fraction);
  s.domain.width = s.domain.height = side;
  s.domain.sides = {riser::BoundaryKind::periodic, riser::BoundaryKind::periodic,
                    riser::BoundaryKind::periodic, riser::BoundaryKind::periodic};
  s.particles.diameter_m = d;
  s.particles.density_kg_m3 = 2620.0;
  riser::RandomPlacement rp;
  rp.area_fraction = area_fraction;
  rp.temperature_m2_s2 = 0.5;
  s.particles.random = rp;
  // Elastic and smooth: a stationary gas, so every iteration measures the same state.
  s.particle_collision = {1.0, 0.0, 0.0};
  // One step lasts about one mean free time (Enskog collision frequency, MODEL.md 9).
  const double nd = n / (side * side);
  const double g2 = (1.0 - 7.0 * area_fraction / 16.0) / std::pow(1.0 - area_fraction, 2);
  const double omega = 2.0 * d * nd * g2 * std::sqrt(std::numbers::pi * 0.5);
  s.dt_s = 1.0 / omega;
  s.end_time_s = 1e9;
  s.engine.cell_size_m = cell_factor * d;  // 0: the engine's automatic choice
  if (look_ahead == 0) s.engine.look_ahead_particles = static_cast<std::size_t>(n) + 1;
  if (look_ahead == 1) s.engine.look_ahead_particles = 1;
  return s;
}

void run_gas(benchmark::State& state, int look_ahead) {
  const double nu = static_cast<double>(state.range(0)) / 100.0;
  const int n = static_cast<int>(state.range(1));
  const double cell_factor = static_cast<double>(state.range(2)) / 100.0;
  riser::Simulation sim(gas_scene(nu, n, cell_factor, look_ahead));
  for (int k = 0; k < 3; ++k) sim.step();  // builds the event list, relaxes the start
  const auto c0 = sim.event_counters().collisions_pp;
  const auto x0 = sim.event_counters().cell_crossings;
  const auto s0 = sim.event_counters().stale_events;
  std::int64_t steps = 0;
  for (auto _ : state) {
    sim.step();
    ++steps;
  }
  const auto collisions = static_cast<double>(sim.event_counters().collisions_pp - c0);
  state.counters["collisions_per_s"] = benchmark::Counter(collisions, benchmark::Counter::kIsRate);
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps) * n, benchmark::Counter::kIsRate);
  state.counters["crossings_per_collision"] =
      static_cast<double>(sim.event_counters().cell_crossings - x0) / std::max(collisions, 1.0);
  state.counters["stale_per_collision"] =
      static_cast<double>(sim.event_counters().stale_events - s0) / std::max(collisions, 1.0);
}

void BM_GranularGas(benchmark::State& state) { run_gas(state, -1); }

// The same with the event queue's look-ahead forced off (fourth argument 0) or on (1),
// wherever its threshold (EngineSpec::look_ahead_particles) would put it: whether it pays
// depends on the machine's caches.
void BM_GranularGasLookAhead(benchmark::State& state) { run_gas(state, static_cast<int>(state.range(3))); }

// Args: area fraction in percent, particle count, neighbour-cell side in percent of the
// diameter (0: automatic). The first family is the table; the second sweeps the
// cell size that the automatic choice is tuned on.
BENCHMARK(BM_GranularGas)
    ->ArgsProduct({{5, 30}, {1000, 10000, 100000}, {0}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK(BM_GranularGasLookAhead)
    ->ArgsProduct({{5, 30}, {1000, 10000, 30000, 50000, 70000, 100000, 400000}, {0}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK(BM_GranularGas)
    ->Name("BM_GranularGasCellSweep")
    ->ArgsProduct({{5, 30}, {10000}, {100, 130, 160, 200, 250, 300, 400, 500}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);
// The cost per collision against N between the sizes: where the working set
// (about 130 bytes a particle) leaves each cache level.
BENCHMARK(BM_GranularGas)
    ->Name("BM_GranularGasSizeSweep")
    ->ArgsProduct({{5, 30}, {3000, 20000, 40000, 70000, 200000, 400000}, {0}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
