// The cluster detector on synthetic fields with known answers.
#include <gtest/gtest.h>

#include "engine/clusters.hpp"

namespace riser {
namespace {

TEST(Clusters, FindsConnectedRegionsAboveTheThreshold) {
  // 6 x 8 cells of 1 cm. A 2 x 3 block against the left wall, a single cell in the middle,
  // and two cells touching only at a corner (not connected: two clusters).
  Field2D phi(6, 8, 0.001);
  for (int j = 1; j <= 3; ++j)
    for (int i = 0; i <= 1; ++i) phi(i, j) = 0.05;
  phi(3, 6) = 0.03;
  phi(4, 1) = 0.04;
  phi(5, 2) = 0.04;
  ParticleArrays p;
  p.add(0, 0.005, 0.015, 0.0, -1.0, 0.0, 5e-4, 2620.0);  // in the wall block, falling at 1 m/s
  p.add(1, 0.015, 0.025, 0.0, -0.5, 0.0, 5e-4, 2620.0);  // also in the block
  p.add(2, 0.035, 0.065, 0.0, 2.0, 0.0, 5e-4, 2620.0);   // in the single cell, rising
  p.add(3, 0.055, 0.055, 0.0, 9.0, 0.0, 5e-4, 2620.0);   // in a dilute cell: no cluster
  const auto cl = find_clusters(phi, 0.01, 0.01, 0.02, p);
  ASSERT_EQ(cl.size(), 4u);
  // Labelled in scan order (rows from the bottom): the wall block first.
  EXPECT_EQ(cl[0].cells, 6);
  EXPECT_TRUE(cl[0].at_wall);
  EXPECT_NEAR(cl[0].x_m, 0.01, 1e-12);
  EXPECT_NEAR(cl[0].y_m, 0.025, 1e-12);
  EXPECT_NEAR(cl[0].area_m2, 6e-4, 1e-15);
  EXPECT_NEAR(cl[0].vertical_velocity_m_s, -0.75, 1e-12);  // equal masses: the plain mean
  EXPECT_EQ(cl[1].cells, 1);  // (4, 1)
  EXPECT_FALSE(cl[1].at_wall);
  EXPECT_EQ(cl[2].cells, 1);  // (5, 2): touches (4, 1) only at a corner
  EXPECT_TRUE(cl[2].at_wall);
  EXPECT_EQ(cl[3].cells, 1);  // (3, 6)
  EXPECT_NEAR(cl[3].vertical_velocity_m_s, 2.0, 1e-12);
  EXPECT_EQ(cl[1].solids_mass_kg, 0.0);
  EXPECT_EQ(cl[1].vertical_velocity_m_s, 0.0);
}

TEST(Clusters, ThresholdIsStrictAndAnEmptyFieldHasNone) {
  Field2D phi(4, 4, 0.02);
  ParticleArrays none;
  EXPECT_TRUE(find_clusters(phi, 0.01, 0.01, 0.02, none).empty());
  phi.fill(0.5);
  const auto all = find_clusters(phi, 0.01, 0.01, 0.02, none);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].cells, 16);
}

}  // namespace
}  // namespace riser
