// What this machine's memory gives a random access pattern like the event loop's beyond
// the caches (docs/performance.md): the latency of one cache line fetched at a random
// place in a working set of a given size, and how many such fetches overlap when several
// independent chains of them run at once; on ordinary 4 KiB pages and on the huge pages
// the engine's large arrays use (engine/huge_page_allocator.hpp).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <vector>

#include "engine/huge_page_allocator.hpp"

namespace {

// One cache line per node; the nodes form a single random cycle (Sattolo's shuffle), so
// every load depends on the one before it and no hardware prefetcher can guess the next.
struct alignas(64) Node {
  std::uint32_t next;
};

template <class Nodes>
Nodes random_cycle(std::size_t count) {
  std::vector<std::uint32_t> order(count);
  for (std::size_t i = 0; i < count; ++i) order[i] = static_cast<std::uint32_t>(i);
  std::mt19937_64 rng(12345);
  for (std::size_t i = count - 1; i > 0; --i) {
    std::uniform_int_distribution<std::size_t> pick(0, i - 1);
    std::swap(order[i], order[pick(rng)]);
  }
  Nodes nodes(count);
  for (std::size_t i = 0; i < count; ++i) nodes[order[i]].next = order[(i + 1) % count];
  return nodes;
}

template <class Nodes>
void follow_chains(benchmark::State& state, const Nodes& nodes) {
  const std::size_t count = nodes.size();
  const int chains = static_cast<int>(state.range(1));
  std::vector<std::uint32_t> at(chains);
  // Spread the chains along the cycle so that they never walk the same lines.
  std::uint32_t p = 0;
  for (int c = 0; c < chains; ++c) {
    at[c] = p;
    for (std::size_t k = 0; k < count / chains; ++k) p = nodes[p].next;
  }
  constexpr int kStepsPerIteration = 1024;
  for (auto _ : state) {
    for (int s = 0; s < kStepsPerIteration; ++s)
      for (int c = 0; c < chains; ++c) at[c] = nodes[at[c]].next;
    benchmark::DoNotOptimize(at.data());
  }
  const double fetches = static_cast<double>(state.iterations()) * kStepsPerIteration * chains;
  state.counters["lines_per_s"] = benchmark::Counter(fetches, benchmark::Counter::kIsRate);
  state.counters["time_per_line"] =
      benchmark::Counter(fetches, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Args: working set in MiB, independent chains followed together, huge pages (1) or not.
void BM_RandomLineFetch(benchmark::State& state) {
  const std::size_t count = static_cast<std::size_t>(state.range(0)) << 20 >> 6;
  if (state.range(2) == 1) {
    follow_chains(state, random_cycle<riser::LargeVector<Node>>(count));
  } else {
    follow_chains(state, random_cycle<std::vector<Node>>(count));
  }
}
BENCHMARK(BM_RandomLineFetch)
    ->ArgsProduct({{1, 4, 8, 16, 64}, {1, 8, 24}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
