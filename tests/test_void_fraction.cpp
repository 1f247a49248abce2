// Void fraction from particle positions (MODEL.md 6): exact disk-cell areas, and the 3-D
// conversion.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "engine/void_fraction.hpp"

namespace riser {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(VoidFraction, DiskInsideACellHasItsWholeArea) {
  EXPECT_NEAR(disk_rectangle_overlap(0.5, 0.5, 0.1, 0.0, 0.0, 1.0, 1.0), kPi * 0.01, 1e-15);
  EXPECT_EQ(disk_rectangle_overlap(3.0, 3.0, 0.1, 0.0, 0.0, 1.0, 1.0), 0.0);
  // Centred on an edge: half; on a corner: a quarter.
  EXPECT_NEAR(disk_rectangle_overlap(1.0, 0.5, 0.1, 0.0, 0.0, 1.0, 1.0), 0.5 * kPi * 0.01, 1e-15);
  EXPECT_NEAR(disk_rectangle_overlap(1.0, 1.0, 0.1, 0.0, 0.0, 1.0, 1.0), 0.25 * kPi * 0.01, 1e-15);
}

TEST(VoidFraction, AreasOverTheCellsAroundADiskSumToItsArea) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double h = 1.0, r = 0.3;
  for (int k = 0; k < 1000; ++k) {
    const double cx = 1.0 + u(rng), cy = 1.0 + u(rng);
    double sum = 0.0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) sum += disk_rectangle_overlap(cx, cy, r, i * h, j * h, (i + 1) * h, (j + 1) * h);
    EXPECT_NEAR(sum, kPi * r * r, 1e-14);
  }
}

TEST(VoidFraction, SegmentBelowALineIsTheOverlapWithAHalfPlane) {
  // The half plane x <= a as a rectangle far larger than the disk.
  const double r = 0.25;
  for (int k = -100; k <= 100; ++k) {
    const double a = r * k / 100.0;
    const double reference = disk_rectangle_overlap(0.0, 0.0, r, -10.0, -10.0, a, 10.0);
    EXPECT_NEAR(disk_area_below(a, r), reference, 1e-15) << "a = " << a;
  }
  EXPECT_EQ(disk_area_below(-r, r), 0.0);
  EXPECT_NEAR(disk_area_below(r, r), kPi * r * r, 1e-16);
  EXPECT_NEAR(disk_area_below(0.0, r), 0.5 * kPi * r * r, 1e-16);
}

TEST(VoidFraction, AgreesWithMonteCarlo) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r = 1.0;
  for (const auto& rect : {std::array<double, 4>{-0.3, -2.0, 0.5, 0.2}, std::array<double, 4>{0.2, 0.4, 3.0, 3.0},
                           std::array<double, 4>{-2.0, -0.9, 2.0, -0.5}}) {
    const int samples = 400000;
    int hits = 0;
    for (int k = 0; k < samples; ++k) {
      const double x = u(rng), y = u(rng);
      if (x * x + y * y <= r * r && x >= rect[0] && x <= rect[2] && y >= rect[1] && y <= rect[3]) ++hits;
    }
    const double mc = 4.0 * hits / samples;
    const double sigma = 4.0 * std::sqrt(static_cast<double>(hits)) / samples;
    EXPECT_NEAR(disk_rectangle_overlap(0, 0, r, rect[0], rect[1], rect[2], rect[3]), mc, 4 * sigma);
  }
}

TEST(VoidFraction, ConversionMapsDensestPackings) {
  // Hexagonal disks (area fraction pi/(2 sqrt 3)) onto close-packed spheres (pi/(3 sqrt 2)).
  const double eps2 = 1.0 - kPi / (2.0 * std::sqrt(3.0));
  EXPECT_NEAR(void_fraction_3d(eps2, PorosityModel::hoomans3d), 1.0 - kPi / (3.0 * std::sqrt(2.0)), 1e-12);
  EXPECT_DOUBLE_EQ(void_fraction_3d(1.0, PorosityModel::hoomans3d), 1.0);
  EXPECT_DOUBLE_EQ(void_fraction_3d(0.7, PorosityModel::two_d), 0.7);
  // Monotone: more solids, less void.
  EXPECT_LT(void_fraction_3d(0.8, PorosityModel::hoomans3d), void_fraction_3d(0.9, PorosityModel::hoomans3d));
}

}  // namespace
}  // namespace riser
