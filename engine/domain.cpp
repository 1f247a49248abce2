#include "engine/domain.hpp"

namespace riser {

std::string_view to_string(BoundaryKind kind) {
  switch (kind) {
    case BoundaryKind::wall: return "wall";
    case BoundaryKind::periodic: return "periodic";
    case BoundaryKind::inflow: return "inflow";
    case BoundaryKind::outflow: return "outflow";
  }
  return "?";
}

std::string_view to_string(Side side) {
  switch (side) {
    case Side::left: return "left";
    case Side::right: return "right";
    case Side::bottom: return "bottom";
    case Side::top: return "top";
  }
  return "?";
}

}  // namespace riser
