// Profiles finer than a gas cell from the particle centres (engine/particle_profiles.hpp),
// against counts and sums worked out by hand, and the wall layer of timeseries.csv.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/particle_profiles.hpp"

namespace riser {
namespace {

constexpr double kD = 5e-4, kRho = 2620.0;

TEST(ParticleProfile, CountsDensityFluxesAndVelocityPerBin) {
  // Band 0.19-0.21 m, 0.08 m in 160 bins of 0.5 mm. Bin 0 holds two particles rising at
  // 1 and 3 m/s; bin 10 one falling at 2 m/s; one particle outside the band is ignored.
  ParticleProfile profile(0.2, 0.02, 0.08, 5e-4, kD, 1);
  ParticleArrays p;
  p.add(0, 1e-4, 0.195, 0.0, 1.0, 0.0, kD, kRho);
  p.add(1, 4e-4, 0.205, 0.0, 3.0, 0.0, kD, kRho);
  p.add(2, 10.5 * 5e-4, 0.2, 0.0, -2.0, 0.0, kD, kRho);
  p.add(3, 0.04, 0.25, 0.0, 9.0, 0.0, kD, kRho);
  for (int k = 0; k < 4; ++k) profile.sample(p);
  const ParticleProfile::Result r = profile.result(4);
  ASSERT_EQ(profile.bins(), 160u);
  const double area = 5e-4 * 0.02, volume = area * kD, m = p.mass[0], vp = std::numbers::pi * kD * kD * kD / 6.0;
  EXPECT_NEAR(r.number_density.mean[0], 2.0 / area, 1e-9);
  EXPECT_NEAR(r.solids_fraction.mean[0], 2.0 * vp / volume, 1e-12);
  EXPECT_NEAR(r.flux_up.mean[0], m * 4.0 / volume, 1e-9);
  EXPECT_NEAR(r.flux_down.mean[0], 0.0, 1e-15);
  EXPECT_NEAR(r.mean_vy.mean[0], 2.0, 1e-12);
  EXPECT_NEAR(r.flux_down.mean[10], m * 2.0 / volume, 1e-9);
  EXPECT_NEAR(r.mean_vy.mean[10], -2.0, 1e-12);
  EXPECT_NEAR(r.number_density.mean[80], 0.0, 1e-15);  // the particle above the band
  EXPECT_NEAR(r.number_density.error[0], 0.0, 1e-9);   // the same every sample
  // The slab solids fraction is two thirds of the area fraction (spheres in a slab d deep).
  EXPECT_NEAR(r.solids_fraction.mean[0], 2.0 / 3.0 * r.number_density.mean[0] * std::numbers::pi * kD * kD / 4.0,
              1e-12);
}

TEST(ParticleProfile, ErrorBarsComeFromTheSpreadOfTheBatches) {
  // One particle in bin 3 in every other sample: 0 and 1 alternate; batches of two samples
  // all see one, so the error is zero; batches of one sample would see the full spread.
  ParticleProfile pairs(0.2, 0.02, 0.08, 5e-4, kD, 2), singles(0.2, 0.02, 0.08, 5e-4, kD, 1);
  ParticleArrays one, none;
  one.add(0, 3.5 * 5e-4, 0.2, 0.0, 1.0, 0.0, kD, kRho);
  for (int k = 0; k < 20; ++k) {
    pairs.sample(k % 2 ? one : none);
    singles.sample(k % 2 ? one : none);
  }
  const double area = 5e-4 * 0.02;
  EXPECT_NEAR(pairs.result(10).number_density.mean[3], 0.5 / area, 1e-6);
  EXPECT_NEAR(pairs.result(10).number_density.error[3], 0.0, 1e-6);
  // Twenty batches of one sample, half 0 and half 1/area: std 0.513/area over sqrt(20).
  EXPECT_NEAR(singles.result(20).number_density.error[3], std::sqrt(0.25 * 20.0 / 19.0 / 20.0) / area, 1e-6);
  // The velocity is averaged over the batches that saw a particle.
  EXPECT_NEAR(singles.result(20).mean_vy.mean[3], 1.0, 1e-12);
}

TEST(ParticleProfile, ACheckpointedProfileContinuesExactly) {
  ParticleProfile a(1.0, 0.02, 0.08, 5e-4, kD, 3);
  ParticleArrays p;
  for (int k = 0; k < 50; ++k) p.add(k, 0.0016 * k, 1.0 - 0.005 + 0.0002 * k, 0.0, 0.1 * k - 2.0, 0.0, kD, kRho);
  for (int k = 0; k < 7; ++k) a.sample(p);
  ByteWriter w;
  a.save(w);
  ByteReader r(w.bytes());
  ParticleProfile b = ParticleProfile::restore(r);
  for (int k = 0; k < 5; ++k) {
    a.sample(p);
    b.sample(p);
  }
  EXPECT_EQ(a.csv(4, 1.0), b.csv(4, 1.0));
}

TEST(WallLayer, TheShareWithinReachOfAWallAndItsVelocity) {
  ParticleArrays p;
  p.add(0, 6e-4, 0.5, 0.0, -1.0, 0.0, kD, kRho);         // within 1 mm of the left wall
  p.add(1, 0.08 - 9e-4, 0.5, 0.0, -3.0, 0.0, kD, kRho);  // and of the right
  p.add(2, 0.04, 0.5, 0.0, 2.0, 0.0, kD, kRho);
  p.add(3, 1.1e-3, 0.5, 0.0, 2.0, 0.0, kD, kRho);  // beyond reach
  const WallLayer w = wall_layer(p, 0.08, 1e-3);
  EXPECT_NEAR(w.share, 0.5, 1e-15);
  EXPECT_NEAR(w.mean_vy_m_s, -2.0, 1e-15);
  EXPECT_EQ(wall_layer(ParticleArrays{}, 0.08, 1e-3).share, 0.0);
}

}  // namespace
}  // namespace riser
