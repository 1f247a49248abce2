#pragma once
// The initial particles of a scene: an explicit list, or random non-overlapping placement.
#include <stdexcept>

#include "engine/particles.hpp"
#include "engine/scene.hpp"

namespace riser {

class PlacementError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Deterministic in scene.seed. Throws PlacementError when the requested random packing
// cannot be reached.
ParticleArrays place_initial_particles(const Scene& scene);

}  // namespace riser
