#pragma once
// What a particle within half a gas cell of a boundary feels (MODEL.md 6 decision,
// docs/model.md "Coupling"): ghost_nodes honours the gas boundary conditions through the
// ghost nodes and prescribed faces (the default); nearest_node takes the nearest solved
// node's velocity, as if the boundary were not there (kept as a lever for the study).
namespace riser {

enum class WallInterpolation { ghost_nodes, nearest_node };

}  // namespace riser
