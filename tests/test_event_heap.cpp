// The indexed heap against a linear scan on random updates (DynamO's reference-queue test).
#include <gtest/gtest.h>

#include <random>

#include "engine/event_heap.hpp"

namespace riser {
namespace {

TEST(EventHeap, TopAlwaysMatchesLinearScan) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n : {1, 2, 3, 17, 1000}) {
    std::vector<double> keys(n);
    for (auto& k : keys) k = u(rng);
    EventHeap heap;
    heap.build(keys);
    for (int step = 0; step < 20000; ++step) {
      int best = 0;
      for (int i = 1; i < n; ++i)
        if (keys[i] < keys[best]) best = i;
      ASSERT_EQ(heap.top_key(), keys[best]);
      const int i = static_cast<int>(rng() % n);
      // Mix of moves later (typical after an event) and earlier, with exact ties.
      keys[i] = (step % 7 == 0) ? keys[(i + 1) % n] : keys[i] + (u(rng) - 0.3);
      heap.update(i, keys[i]);
    }
  }
}

}  // namespace
}  // namespace riser
