// What a snapshot carries of its scene: the parameters the picture's panel lists.
#include <gtest/gtest.h>

#include "engine/scene.hpp"
#include "engine/snapshot.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

TEST(Snapshot, ParametersSayWhetherAnySideReflectsParticles) {
  // The panel lists the particle-wall parameters only where they apply.
  EXPECT_FALSE(snapshot_parameters(test::periodic_box(0.01, 0.01)).walls);
  EXPECT_TRUE(snapshot_parameters(test::walled_box(0.01, 0.01)).walls);
  Scene riser = test::periodic_box(0.01, 0.1);
  riser.domain.sides = {BoundaryKind::periodic, BoundaryKind::periodic, BoundaryKind::inflow, BoundaryKind::outflow};
  EXPECT_TRUE(snapshot_parameters(riser).walls);  // an inflow side bounces particles back
  riser.domain.sides[2] = BoundaryKind::outflow;
  EXPECT_FALSE(snapshot_parameters(riser).walls);
}

}  // namespace
}  // namespace riser
