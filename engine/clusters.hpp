#pragma once
// Clusters (MODEL.md 8): connected regions of gas cells whose solids fraction exceeds a
// threshold. Decision (the paper gives no definition): 4-connected cells (sharing a face)
// with 1 - eps above `threshold`, by default 0.02, three times the uniform-flow estimate
// of the paper's riser (MODEL.md 9: 0.0067).
#include <vector>

#include "engine/field2d.hpp"
#include "engine/particles.hpp"

namespace riser {

struct Cluster {
  int cells = 0;
  double area_m2 = 0.0;
  double x_m = 0.0, y_m = 0.0;       // solids-weighted centroid
  double solids_mass_kg = 0.0;        // of the particles whose centres lie in its cells
  double vertical_velocity_m_s = 0.0; // their mass-weighted mean (0 if none)
  bool at_wall = false;               // a cell in the first or last column
};

// Clusters of the solids-fraction field `solids` (nx x ny cells of dx x dy), with the
// particles' mass and vertical momentum gathered per cell.
std::vector<Cluster> find_clusters(const Field2D& solids, double dx, double dy, double threshold,
                                   const ParticleArrays& particles);

}  // namespace riser
