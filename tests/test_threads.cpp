// The loops shared among threads (the gas rows, the void fraction, the forces) must give
// the same result bit for bit whatever the number of threads: each index is computed
// alone and sums run in index order.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "engine/run_recorder.hpp"
#include "engine/scene_loader.hpp"
#include "engine/simulation.hpp"
#include "engine/worker_pool.hpp"

namespace riser {
namespace {

namespace fs = std::filesystem;

TEST(WorkerPool, EachChunkKnowsItsPartAndThePartsRunInIndexOrder) {
  // Results kept per part are combined in part order, so part k must hold the k-th chunk.
  for (int threads : {1, 2, 3}) {
    WorkerPool pool(threads);
    for (std::size_t n : {1u, 2u, 5u, 1000u, 4097u}) {
      std::vector<int> part_of(n, -1);
      std::vector<int> chunks(static_cast<std::size_t>(threads), 0);
      pool.for_each_part(n, [&](std::size_t part, std::size_t b, std::size_t e) {
        ASSERT_LT(part, chunks.size());
        ++chunks[part];
        for (std::size_t i = b; i < e; ++i) part_of[i] = static_cast<int>(part);
      }, 1);
      for (int c : chunks) ASSERT_LE(c, 1) << threads << " threads, n = " << n;
      for (std::size_t i = 1; i < n; ++i) ASSERT_LE(part_of[i - 1], part_of[i]) << threads << " threads, n = " << n;
      ASSERT_EQ(part_of.front(), 0) << threads << " threads, n = " << n;
      if (n >= static_cast<std::size_t>(threads)) {
        ASSERT_EQ(part_of.back(), threads - 1) << threads << " threads, n = " << n;
      }
    }
  }
}

TEST(WorkerPool, FixedPartsDoNotDependOnTheThreads) {
  // Per-part sums combined in part order give the same bits on any number of threads only if
  // part p always covers the same indices and runs exactly once.
  for (int threads : {1, 2, 3, 4}) {
    WorkerPool pool(threads);
    for (std::size_t parts : {1u, 2u, 3u}) {
      for (std::size_t n : {0u, 1u, 5u, 1000u, 4097u}) {
        std::vector<int> part_of(n, -1), runs(parts, 0);
        pool.for_each_fixed_part(n, parts, [&](std::size_t part, std::size_t b, std::size_t e) {
          ASSERT_LT(part, parts);
          ++runs[part];
          ASSERT_EQ(b, n * part / parts);
          ASSERT_EQ(e, n * (part + 1) / parts);
          for (std::size_t i = b; i < e; ++i) part_of[i] = static_cast<int>(part);
        }, 1);
        for (int r : runs) ASSERT_EQ(r, 1) << threads << " threads, " << parts << " parts, n = " << n;
        // Every index covered; the bounds above fix which part covers it.
        for (std::size_t i = 0; i < n; ++i)
          ASSERT_GE(part_of[i], 0) << threads << " threads, " << parts << " parts, n = " << n << ", i = " << i;
      }
    }
  }
}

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

TEST(WorkerPool, SideBySideRunsBothTasksAndOnlyOnce) {
  for (int threads : {1, 2, 3}) {
    WorkerPool pool(threads);
    std::vector<int> mine(1000, 0), theirs(1000, 0);
    for (int round = 0; round < 50; ++round)
      pool.side_by_side([&] { for (int& v : mine) ++v; }, [&] { for (int& v : theirs) v += 2; });
    for (int k = 0; k < 1000; ++k) {
      ASSERT_EQ(mine[k], 50) << threads << " threads";
      ASSERT_EQ(theirs[k], 100) << threads << " threads";
    }
  }
}

TEST(WorkerPool, AFailureOnTheCallerWaitsForTheWorkerAndReachesTheCaller) {
  // The events of a failing step throw beside the worker's task: the pool must not leave
  // while the worker still runs a task that lives on the caller's stack.
  WorkerPool pool(2);
  std::atomic<bool> worker_done{false};
  EXPECT_THROW(pool.side_by_side([] { throw std::runtime_error("step failed"); },
                                 [&] {
                                   std::this_thread::sleep_for(std::chrono::milliseconds(20));
                                   worker_done = true;
                                 }),
               std::runtime_error);
  EXPECT_TRUE(worker_done.load());
  // And the pool still works afterwards.
  std::vector<int> hits(5000, 0);
  pool.for_each_chunk(hits.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) ++hits[i];
  });
  for (int h : hits) ASSERT_EQ(h, 1);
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
  const auto one = run(1), two = run(2), three = run(3);
  EXPECT_EQ(one.first, two.first);
  EXPECT_EQ(one.second, two.second);
  EXPECT_EQ(one.first, three.first);
  EXPECT_EQ(one.second, three.second);
}

}  // namespace
}  // namespace riser
