// Contact times against a brute-force search, and the round-off rules of MODEL.md 2.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/collision_time.hpp"

namespace riser {
namespace {

// First time the distance reaches sigma, by fine sampling then bisection.
double brute_force_contact(double rx, double ry, double vx, double vy, double sigma, double horizon) {
  auto gap = [&](double t) { return std::hypot(rx + vx * t, ry + vy * t) - sigma; };
  const int samples = 20000;
  double prev = 0.0;
  for (int k = 1; k <= samples; ++k) {
    const double t = horizon * k / samples;
    if (gap(t) <= 0.0) {
      double lo = prev, hi = t;
      for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        (gap(mid) > 0.0 ? lo : hi) = mid;
      }
      return hi;
    }
    prev = t;
  }
  return kNever;
}

TEST(CollisionTime, MatchesBruteForceOnRandomPairs) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0;
  for (int k = 0; k < 2000; ++k) {
    const double sigma = 5e-4;
    double rx = 3e-3 * u(rng), ry = 3e-3 * u(rng);
    if (std::hypot(rx, ry) <= sigma) continue;
    const double vx = u(rng), vy = u(rng);
    const double t = pair_contact_time(rx, ry, vx, vy, sigma);
    const double ref = brute_force_contact(rx, ry, vx, vy, sigma, 0.02);
    if (ref == kNever) {
      // A miss, or a contact beyond the horizon that the brute force did not reach.
      EXPECT_TRUE(t == kNever || t > 0.02 * (1 - 1e-4)) << k;
    } else {
      ++hits;
      EXPECT_NEAR(t, ref, 2e-6 * 0.02) << k;
      EXPECT_NEAR(std::hypot(rx + vx * t, ry + vy * t), sigma, 1e-12);
    }
  }
  EXPECT_GT(hits, 100);
}

TEST(CollisionTime, OverlappingApproachingPairCollidesAtOnce) {
  EXPECT_EQ(pair_contact_time(4.9e-4, 0.0, -1.0, 0.0, 5e-4), 0.0);
  EXPECT_EQ(pair_contact_time(5e-4, 0.0, -1.0, 0.0, 5e-4), 0.0);
}

TEST(CollisionTime, SeparatingOrGrazingPairNeverCollides) {
  EXPECT_EQ(pair_contact_time(4.9e-4, 0.0, 1.0, 0.0, 5e-4), kNever);  // overlapping, separating
  EXPECT_EQ(pair_contact_time(1e-3, 0.0, 0.0, 1.0, 5e-4), kNever);   // parallel paths
  EXPECT_EQ(pair_contact_time(1e-3, 6e-4, -1.0, 0.0, 5e-4), kNever); // passes by
}

TEST(CollisionTime, WallGap) {
  EXPECT_DOUBLE_EQ(wall_contact_time(0.01, -2.0, 2.5e-4, 0.0, false), (0.01 - 2.5e-4) / 2.0);
  EXPECT_DOUBLE_EQ(wall_contact_time(0.01, 2.0, 2.5e-4, 0.02, true), (0.02 - 0.01 - 2.5e-4) / 2.0);
  EXPECT_EQ(wall_contact_time(0.01, 2.0, 2.5e-4, 0.0, false), kNever);
  EXPECT_EQ(wall_contact_time(2.4e-4, -1.0, 2.5e-4, 0.0, false), 0.0);  // already touching
}

}  // namespace
}  // namespace riser
