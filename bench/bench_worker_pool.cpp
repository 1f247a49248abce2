// The cost of handing a loop to the worker threads and getting it back: the floor below
// which a loop is not worth sharing.
#include <benchmark/benchmark.h>

#include <vector>

#include "engine/worker_pool.hpp"

namespace {

void BM_WorkerPoolRoundTrip(benchmark::State& state) {
  riser::WorkerPool pool(static_cast<int>(state.range(0)));
  std::vector<double> data(4096, 1.0);
  for (auto _ : state) {
    pool.for_each_chunk(data.size(), [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) data[i] *= 1.0000001;
    }, 1);
    benchmark::DoNotOptimize(data.data());
  }
}
BENCHMARK(BM_WorkerPoolRoundTrip)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
