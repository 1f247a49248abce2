// Batch means on synthetic data with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/batch_means.hpp"

namespace riser {
namespace {

TEST(BatchMeans, ExactMeanAndErrorOfKnownBatches) {
  // Batches of 2 samples: (1, 3) -> 2, (5, 7) -> 6, (2, 2) -> 2. Mean 10/3; batch std
  // sqrt(((2-10/3)^2 + (6-10/3)^2 + (2-10/3)^2)/2) = sqrt(16/3); error sqrt(16/3)/sqrt(3).
  BatchMeans b(1, 2);
  for (double v : {1.0, 3.0, 5.0, 7.0, 2.0, 2.0, 100.0}) b.add({v});  // 100: a partial batch
  EXPECT_EQ(b.batches(3), 3u);
  EXPECT_NEAR(b.mean(3)[0], 10.0 / 3.0, 1e-14);
  EXPECT_NEAR(b.standard_error(3)[0], std::sqrt(16.0 / 3.0) / std::sqrt(3.0), 1e-14);
}

TEST(BatchMeans, UnitsAreGroupedIntoEqualBatchesWhenRead) {
  // Units of one sample 0..9, three batches asked for: (0,1,2), (3,4,5), (6,7,8); 9 is left
  // out. Means 1, 4, 7: mean 4, batch std 3, error 3/sqrt(3).
  BatchMeans b(1, 1);
  for (int v = 0; v < 10; ++v) b.add({double(v)});
  EXPECT_EQ(b.units(), 10u);
  EXPECT_EQ(b.batches(3), 3u);
  EXPECT_NEAR(b.mean(3)[0], 4.0, 1e-14);
  EXPECT_NEAR(b.standard_error(3)[0], 3.0 / std::sqrt(3.0), 1e-14);
  // Fewer units than batches asked: one batch per unit.
  EXPECT_EQ(b.batches(50), 10u);
  EXPECT_NEAR(b.mean(50)[0], 4.5, 1e-14);
}

TEST(BatchMeans, ErrorOfUncorrelatedNoiseIsSigmaOverRootN) {
  // Gaussian noise of sigma 1 around a profile: the error estimate converges to 1/sqrt(N).
  std::mt19937_64 rng(8);
  std::normal_distribution<double> noise(0.0, 1.0);
  const std::size_t n = 100000;
  BatchMeans b(3, 1000);
  for (std::size_t k = 0; k < n; ++k) b.add({1.0 + noise(rng), 2.0 + noise(rng), noise(rng)});
  const auto m = b.mean(100), e = b.standard_error(100);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(m[k], k == 0 ? 1.0 : (k == 1 ? 2.0 : 0.0), 5.0 / std::sqrt(n));
    EXPECT_NEAR(e[k] * std::sqrt(n), 1.0, 0.25);  // 100 batches: the estimate is good to ~7 %
  }
}

TEST(BatchMeans, CorrelatedNoiseGetsTheHonestLargerError) {
  // An AR(1) series with correlation time 50 samples: the true error of the mean is
  // sigma sqrt((1 + phi)/(1 - phi) / N); long batches recover it.
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double phi = std::exp(-1.0 / 50.0);
  const std::size_t n = 400000;
  BatchMeans b(1, 4000);
  double x = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    x = phi * x + std::sqrt(1 - phi * phi) * noise(rng);
    b.add({x});
  }
  const double expected = std::sqrt((1 + phi) / (1 - phi) / static_cast<double>(n));
  EXPECT_NEAR(b.standard_error(100)[0] / expected, 1.0, 0.3);
}

}  // namespace
}  // namespace riser
