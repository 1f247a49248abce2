#pragma once
// floor(s) as an int, for |s| < 2^31, as truncation and a correction below zero. Without
// SSE4.1's rounding instruction (the engine targets baseline x86-64) std::floor compiles
// to some sixteen instructions; the cells and node weights of every particle take six per
// step. The same integer as static_cast<int>(std::floor(s)) wherever both are defined.
namespace riser {

inline int floor_to_int(double s) {
  const int t = static_cast<int>(s);
  return t - (s < static_cast<double>(t) ? 1 : 0);
}

}  // namespace riser
