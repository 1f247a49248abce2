#pragma once
// The rectangular 2-D domain (MODEL.md 1): x lateral in [0, width], y vertical in [0, height].
#include <array>
#include <cmath>
#include <string_view>

#include "engine/vec2.hpp"

namespace riser {

enum class Side { left = 0, right = 1, bottom = 2, top = 3 };

// What a side does to particles. An inflow side lets gas in (issue 3) and reflects
// particles like a wall: the paper removes particles only at the outlet. An outflow side
// lets particles leave; they are removed at the end of the step.
enum class BoundaryKind { wall, periodic, inflow, outflow };

std::string_view to_string(BoundaryKind kind);
std::string_view to_string(Side side);

struct Domain {
  double width = 0.0;   // m
  double height = 0.0;  // m
  std::array<BoundaryKind, 4> sides{BoundaryKind::wall, BoundaryKind::wall, BoundaryKind::wall,
                                    BoundaryKind::wall};

  BoundaryKind side(Side s) const { return sides[static_cast<int>(s)]; }
  bool periodic_x() const { return side(Side::left) == BoundaryKind::periodic; }
  bool periodic_y() const { return side(Side::bottom) == BoundaryKind::periodic; }
  // Particles bounce off walls and inflow sides.
  bool reflects(Side s) const {
    return side(s) == BoundaryKind::wall || side(s) == BoundaryKind::inflow;
  }
  bool has_outflow() const {
    for (auto k : sides)
      if (k == BoundaryKind::outflow) return true;
    return false;
  }
  double area() const { return width * height; }
  // The shortest separation between two points: the minimum image on periodic axes.
  Vec2 minimum_image(double rx, double ry) const {
    if (periodic_x()) rx -= width * std::nearbyint(rx / width);
    if (periodic_y()) ry -= height * std::nearbyint(ry / height);
    return {rx, ry};
  }
};

}  // namespace riser
