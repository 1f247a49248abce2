// The indexed heap against a linear scan on random updates (DynamO's reference-queue test).
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "engine/calendar_queue.hpp"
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

// The calendar queue must pop in exactly the heap's order, through the pattern the event
// loop makes: take the top, move it later; now and then move another entry, or to never.
TEST(CalendarQueue, PopsInTheHeapsOrder) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::exponential_distribution<double> wait(1.0);
  for (int n : {1, 2, 5, 100, 5000}) {
    std::vector<double> keys(n);
    for (auto& k : keys) k = wait(rng);
    keys[0] = std::numeric_limits<double>::infinity();
    EventHeap heap;
    CalendarQueue cal;
    heap.build(keys);
    cal.build(keys);
    double now = 0.0;
    for (int step = 0; step < 50000; ++step) {
      ASSERT_EQ(cal.top_key(), heap.top_key()) << "n " << n << " step " << step;
      if (!(heap.top_key() < std::numeric_limits<double>::infinity())) break;
      ASSERT_EQ(cal.top(), heap.top()) << "n " << n << " step " << step;
      now = heap.top_key();
      const int i = heap.top();
      // Rates that drift over time exercise the width re-estimate and the overflow.
      const double scale = step < 20000 ? 1.0 : 30.0;
      double next = now + scale * wait(rng);
      if (step % 97 == 0) next = std::numeric_limits<double>::infinity();
      if (step % 13 == 0) next = now;  // an event at this very instant
      heap.update(i, next);
      cal.update(i, next);
      if (step % 5 == 0) {
        const int j = static_cast<int>(rng() % n);
        const double k = now + 3.0 * u(rng) * scale;
        heap.update(j, k);
        cal.update(j, k);
      }
    }
  }
}

// With a horizon the queue holds only the keys at or below it: it must pop those in the
// heap's order, and report nothing (an infinite top) once only later keys are left, also
// when updates move entries across the horizon in both directions.
TEST(CalendarQueue, WithAHorizonPopsTheHeapsOrderUpToIt) {
  std::mt19937_64 rng(11);
  std::exponential_distribution<double> wait(1.0);
  const double horizon = 2.0;
  for (int n : {1, 7, 300, 4000}) {
    std::vector<double> keys(n);
    for (auto& k : keys) k = 3.0 * wait(rng);  // about half beyond the horizon
    EventHeap heap;  // holds every key; the reference
    CalendarQueue cal;
    heap.build(keys);
    cal.build(keys, horizon);
    int popped = 0;
    for (int step = 0; step < 20000; ++step) {
      if (!(heap.top_key() <= horizon)) {
        ASSERT_EQ(cal.top_key(), std::numeric_limits<double>::infinity()) << "n " << n;
        break;
      }
      ASSERT_EQ(cal.top_key(), heap.top_key()) << "n " << n << " step " << step;
      ASSERT_EQ(cal.top(), heap.top()) << "n " << n << " step " << step;
      const double now = heap.top_key();
      const int i = heap.top();
      const double next = now + 0.5 * wait(rng);  // often across the horizon
      heap.update(i, next);
      cal.update(i, next);
      ++popped;
      if (step % 3 == 0) {  // another entry moved, from beyond the horizon back inside too
        const int j = static_cast<int>(rng() % n);
        const double k = now + 0.7 * wait(rng);
        heap.update(j, k);
        cal.update(j, k);
      }
    }
    EXPECT_GT(popped, 0) << "n " << n;
  }
}

// One fast item inside a tight cluster of keys (a particle between two walls beside a
// clump of simultaneous events, as in a fuzzer's checkpoint): the bucket the width was
// chosen for holds the whole cluster, and without narrower buckets every pop would scan it
// again (157 entries a pop here). The pops must keep the heap's order and look at a few
// entries each. A cluster of equal keys cannot be spread: it must keep the order too, and
// the narrowing must not repeat without end.
TEST(CalendarQueue, ACrowdedBucketCostsAFewEntriesAPop) {
  for (const bool tied : {false, true}) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::exponential_distribution<double> wait(1.0);  // keeps the spread items about 1000 a unit
    const int spread = 1000, cluster = 2000;
    std::vector<double> keys(1 + spread + cluster);
    keys[0] = 0.3;  // the fast item
    for (int i = 1; i <= spread; ++i) keys[i] = u(rng);
    for (int i = spread + 1; i < static_cast<int>(keys.size()); ++i) keys[i] = 0.3 + (tied ? 0.0 : 1e-9 * u(rng));
    EventHeap heap;
    CalendarQueue cal;
    heap.build(keys);
    cal.build(keys);
    const int pops = 20000;
    for (int step = 0; step < pops; ++step) {
      ASSERT_EQ(cal.top_key(), heap.top_key()) << "tied " << tied << " step " << step;
      ASSERT_EQ(cal.top(), heap.top()) << "tied " << tied << " step " << step;
      const int i = heap.top();
      const double next = heap.top_key() + (i == 0 ? 1e-12 : wait(rng));
      heap.update(i, next);
      cal.update(i, next);
    }
    // Two entries a bucket is the design (1.4 a pop measured).
    if (!tied) {
      EXPECT_LT(static_cast<double>(cal.entries_scanned()) / pops, 4.0);
    }
  }
}

}  // namespace
}  // namespace riser
