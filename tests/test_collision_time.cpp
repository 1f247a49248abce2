// Contact times against a brute-force search, and the round-off rules of MODEL.md 2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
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

TEST(CollisionTime, SelectedVersionEqualsTheBranchingOneBitForBit) {
  // Every case of the branching version: apart and approaching, hitting or missing;
  // separating; touching and overlapping, approaching at speed or at round-off speed
  // (resting); the pair of a particle with itself.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double sigma = 5e-4;
  auto same = [&](double rx, double ry, double vx, double vy) {
    const double a = pair_contact_time(rx, ry, vx, vy, sigma);
    const double b = pair_contact_time_selected(rx, ry, vx, vy, sigma);
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << rx << " " << ry << " " << vx << " " << vy << ": " << a << " vs " << b;
    return a;
  };
  int hits = 0, misses = 0, touching = 0;
  for (int k = 0; k < 20000; ++k) {
    const double scale = k % 3 == 0 ? 5.2e-4 : 3e-3;  // a third near contact or inside it
    const double t = same(scale * u(rng), scale * u(rng), u(rng), u(rng));
    hits += t > 0.0 && t < kNever;
    misses += t == kNever;
    touching += t == 0.0;
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(misses, 1000);
  EXPECT_GT(touching, 100);
  EXPECT_EQ(same(0.0, 0.0, 0.0, 0.0), kNever);              // itself
  EXPECT_EQ(same(4.9e-4, 0.0, -1e-14, 0.0), kNever);        // resting contact
  EXPECT_EQ(same(4.9e-4, 0.0, -1.0, 0.0), 0.0);             // overlapping, approaching
  EXPECT_EQ(same(1e-3, 6e-4, -1.0, 0.0), kNever);           // passes by
}

TEST(CollisionTime, WallGap) {
  EXPECT_DOUBLE_EQ(wall_contact_time(0.01, -2.0, 2.5e-4, 0.0, false), (0.01 - 2.5e-4) / 2.0);
  EXPECT_DOUBLE_EQ(wall_contact_time(0.01, 2.0, 2.5e-4, 0.02, true), (0.02 - 0.01 - 2.5e-4) / 2.0);
  EXPECT_EQ(wall_contact_time(0.01, 2.0, 2.5e-4, 0.0, false), kNever);
  EXPECT_EQ(wall_contact_time(2.4e-4, -1.0, 2.5e-4, 0.0, false), 0.0);  // already touching
}

}  // namespace
}  // namespace riser
