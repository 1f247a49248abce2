#pragma once
// Integer selections without a branch, for code whose conditions are coin tosses (is this
// cell empty, is this event a crossing): a mispredicted branch costs more than the few
// operations that compute both sides. Two's complement and arithmetic right shifts (C++20).

namespace riser {

// j if it is a slot (>= 0), else 0: an index that is safe to read or prefetch.
constexpr int slot_or_zero(int j) { return j & ~(j >> 31); }

// b when take_b holds, else a.
constexpr int select_int(bool take_b, int a, int b) {
  const int mask = -static_cast<int>(take_b);
  return a ^ ((a ^ b) & mask);
}

}  // namespace riser
