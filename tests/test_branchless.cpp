// The branch-free selections of engine/branchless.hpp against their branching forms, over
// the values the look-ahead feeds them (slots, -1 for none) and the ends of int.
#include <gtest/gtest.h>

#include <climits>
#include <vector>

#include "engine/branchless.hpp"

namespace riser {
namespace {

const std::vector<int> kValues = {INT_MIN, -1000000, -2, -1, 0, 1, 2, 31, 32767, 99999, INT_MAX};

TEST(Branchless, SlotOrZeroKeepsSlotsAndMapsEverythingElseToZero) {
  for (int v : kValues) EXPECT_EQ(slot_or_zero(v), v >= 0 ? v : 0) << v;
}

TEST(Branchless, SelectIntPicksTheSecondExactlyWhenAsked) {
  for (int a : kValues)
    for (int b : kValues) {
      EXPECT_EQ(select_int(false, a, b), a) << a << " " << b;
      EXPECT_EQ(select_int(true, a, b), b) << a << " " << b;
    }
}

}  // namespace
}  // namespace riser
