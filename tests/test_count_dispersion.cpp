// The index of dispersion of the particle counts (count_dispersion.hpp): exact cases, a
// Poisson scatter, the equilibrium hard-disk gas against the structure factor S(0) of
// Henderson's equation of state, and the clustering of a cooling inelastic gas.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "engine/count_dispersion.hpp"
#include "engine/simulation.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

ParticleArrays points(const std::vector<std::pair<double, double>>& xy) {
  ParticleArrays p;
  std::uint64_t id = 0;
  for (const auto& [x, y] : xy) p.add(id++, x, y, 0.0, 0.0, 0.0, 1e-4, 1000.0);
  return p;
}

TEST(CountDispersion, ALatticeWithOneParticlePerCellHasNone) {
  std::vector<std::pair<double, double>> xy;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 5; ++i) xy.emplace_back((i + 0.5) * 0.2, (j + 0.5) * 0.2);
  const CountDispersion d = count_dispersion(points(xy), 1.0, 1.6, 0.2);
  EXPECT_EQ(d.nx, 5);
  EXPECT_EQ(d.ny, 8);
  EXPECT_DOUBLE_EQ(d.mean_count, 1.0);
  EXPECT_DOUBLE_EQ(d.index, 0.0);
}

TEST(CountDispersion, AllInOneCellGivesNTimesOneMinusOneOverM) {
  // Counts N, 0, 0, ...: var = N^2 (M - 1) / M^2 over a mean of N / M.
  const std::vector<std::pair<double, double>> xy(30, {0.05, 0.05});
  const CountDispersion d = count_dispersion(points(xy), 1.0, 1.0, 0.1);
  ASSERT_EQ(d.nx * d.ny, 100);
  EXPECT_NEAR(d.index, 30.0 * 99.0 / 100.0, 1e-12);
}

TEST(CountDispersion, ParticlesOutsideTheDomainAreNotCounted) {
  const CountDispersion d = count_dispersion(points({{0.25, 0.5}, {0.75, 0.5}, {1.5, 0.5}, {0.5, -0.1}}), 1.0, 1.0, 0.5);
  EXPECT_DOUBLE_EQ(d.mean_count, 0.5);  // two of the four, in four cells
  EXPECT_DOUBLE_EQ(d.index, 0.5);       // counts 1, 1, 0, 0 (the rows y < 0.5 and above)
  EXPECT_DOUBLE_EQ(count_dispersion(ParticleArrays{}, 1.0, 1.0, 0.5).index, 0.0);
}

TEST(CountDispersion, APoissonScatterGivesOne) {
  // N points placed independently: multinomial counts, E[index] = 1 - 1/M; one sample's
  // standard error is sqrt((2 + 1/mean) / M) (the variance of a sample variance), 0.029 here.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int m = 2500, per_cell = 25, samples = 8;
  double sum = 0.0;
  for (int s = 0; s < samples; ++s) {
    std::vector<std::pair<double, double>> xy(m * per_cell);
    for (auto& [x, y] : xy) x = u(rng), y = u(rng);
    sum += count_dispersion(points(xy), 1.0, 1.0, 0.02).index;
  }
  const double standard_error = std::sqrt((2.0 + 1.0 / per_cell) / m / samples);
  EXPECT_NEAR(sum / samples, 1.0 - 1.0 / m, 4.0 * standard_error);
}

// Henderson's equation of state for hard disks, Z = (1 + phi^2/8) / (1 - phi)^2 (Mol.
// Phys. 30, 971, 1975), and the structure factor it implies, S(0) = 1 / d(phi Z)/dphi.
double hard_disk_s0(double phi) {
  const double slope = ((1.0 + 3.0 * phi * phi / 8.0) * (1.0 - phi) + 2.0 * (phi + phi * phi * phi / 8.0)) /
                       std::pow(1.0 - phi, 3);
  return 1.0 / slope;
}

TEST(CountDispersion, TheElasticHardDiskGasSpreadsToTheStructureFactorOfItsEquationOfState) {
  const double d = 5e-4, phi = 0.1;
  const double side = 198.0 * d;  // about 5,000 disks
  Scene s = test::periodic_box(side, side);
  test::random_gas(s, phi, 0.5);
  s.particle_collision = {1.0, 0.0, 0.0};
  s.dt_s = 5e-3;  // about four collisions per particle (Enskog: 750 per second)
  Simulation sim(s);
  const auto& p = sim.particles();
  const double phi_actual = static_cast<double>(p.size()) * std::numbers::pi * d * d / 4.0 / (side * side);
  const double cell = 19.8 * d;  // 10 x 10 cells of a hundred disks' worth of area each
  sim.run_until(0.1);            // from the random placement to equilibrium
  // Batch means over 15 batches of 10 samples: neighbouring samples share slow sound modes.
  const int batches = 15, per_batch = 10;
  std::vector<double> means;
  for (int b = 0; b < batches; ++b) {
    double sum = 0.0;
    for (int k = 0; k < per_batch; ++k) {
      sim.step();
      const CountDispersion cd = count_dispersion(p, side, side, cell);
      ASSERT_EQ(cd.nx * cd.ny, 100);
      sum += cd.index;
    }
    means.push_back(sum / per_batch);
  }
  double mean = 0.0, var = 0.0;
  for (double x : means) mean += x / batches;
  for (double x : means) var += (x - mean) * (x - mean) / (batches - 1);
  const double standard_error = std::sqrt(var / batches);
  // The counts of finite cells see the exclusion hole at their edges as well: at most
  // (8/3) n d^2 (d / cell) = 0.017 more than S(0) (the hole's share of the cell's covariance).
  const double edge = 8.0 / 3.0 * (4.0 * phi_actual / std::numbers::pi) * d / cell;
  const double expected = hard_disk_s0(phi_actual) * (1.0 - 1.0 / 100.0);  // fixed N: 1 - 1/M
  EXPECT_LT(standard_error, 0.02) << "too few samples to test S(0)";
  EXPECT_GT(mean, expected - 4.0 * standard_error);
  EXPECT_LT(mean, expected + edge + 4.0 * standard_error);
  EXPECT_LT(mean, 0.85) << "a Poisson scatter would give 1";
}

TEST(CountDispersion, ACoolingInelasticGasClusters) {
  // Goldhirsch & Zanetti (1993): a freely cooling gas of e = 0.8 in a box of some 170
  // mean free paths leaves its homogeneous state; the dense bands it forms hold many times
  // the mean count of their cells, while the dilute space between them is nearly empty.
  const double d = 5e-4, side = 396.0 * d;  // 20,000 disks at area fraction 0.1
  Scene s = test::periodic_box(side, side);
  test::random_gas(s, 0.1, 0.5);
  s.particle_collision = {0.8, 0.0, 0.0};
  s.dt_s = 0.01;
  s.seed = 3;
  Simulation sim(s);
  const double cell = kDispersionCellDiameters * d;
  const double start = count_dispersion(sim.particles(), side, side, cell).index;
  sim.run_until(1.0);  // t/t0 = 70 (Haff's t0 = 4 / ((1 - e^2) omega0), about 14 ms)
  const double later = count_dispersion(sim.particles(), side, side, cell).index;
  EXPECT_LT(start, 1.0);
  EXPECT_GT(later, 5.0) << "five times a Poisson scatter: clusters";
}

}  // namespace
}  // namespace riser
