// The loops shared among threads (the gas rows, the void fraction, the forces) must give
// the same result bit for bit whatever the number of threads: each index is computed
// alone and sums run in index order.
#include <gtest/gtest.h>

#include <filesystem>

#include "engine/run_recorder.hpp"
#include "engine/scene_loader.hpp"
#include "engine/simulation.hpp"
#include "engine/worker_pool.hpp"

namespace riser {
namespace {

namespace fs = std::filesystem;

TEST(WorkerPool, EveryIndexRunsExactlyOnce) {
  for (int threads : {1, 2, 3}) {
    WorkerPool pool(threads, std::chrono::microseconds(0));  // sleep at once: the wake-up path
    for (std::size_t n : {0u, 1u, 5u, 1000u, 4097u}) {
      std::vector<int> hits(n, 0);
      pool.for_each_chunk(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) ++hits[i];
      }, 1);
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i], 1) << threads << " threads, n = " << n << ", i = " << i;
    }
  }
}

TEST(Threads, ARiserGivesTheSameStateOnOneAndTwoThreads) {
  // Large enough that every shared loop really is shared (>= 1024 particles, >= 64 rows).
  auto run = [](int threads) {
    const Scene s = load_scene(fs::path(RISER_TEST_DATA_DIR) / "mini-riser.toml",
                               {"particles.random.count=1500", "gas.cells_y=80", "feed.mass_flux=25",
                                "engine.threads=" + std::to_string(threads)});
    Simulation sim(s);
    for (int k = 0; k < 60; ++k) sim.step();
    return std::make_pair(particles_csv(sim.particles()), gas_fields_csv(*sim.gas()));
  };
  const auto one = run(1), two = run(2);
  EXPECT_EQ(one.first, two.first);
  EXPECT_EQ(one.second, two.second);
}

}  // namespace
}  // namespace riser
