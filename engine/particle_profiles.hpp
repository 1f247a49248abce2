#pragma once
// Lateral profiles finer than a gas cell, from the particle centres (issue 30's
// instruments): at a height y0, the particles within a band of height h around it, counted
// in bins of width b across the riser, sampled through the averaging window with batch-mean
// error bars (batch_means.hpp). Per bin:
//   number density       n = N / (b h)                      (particles per m^2 of the plane)
//   solids fraction      phi = sum V_p / (b h D)            (of the slab of depth D = d_p, MODEL.md 1)
//   upward flux          G+ = sum_{v > 0} m v / (b h D)     (kg/m^2 s, the solids crossing up)
//   downward flux        G- = sum_{v < 0} m |v| / (b h D)
//   mean vertical velocity  sum v / N, its error from the batches' own ratios.
#include <string>
#include <vector>

#include "engine/batch_means.hpp"
#include "engine/checkpoint_io.hpp"
#include "engine/particles.hpp"

namespace riser {

class ParticleProfile {
 public:
  // The band [y0 - h/2, y0 + h/2] over [0, width] in bins of about `bin` (the width divided
  // into a whole number of them), slab depth D; samples summed in units of samples_per_unit.
  ParticleProfile(double y0_m, double band_height_m, double width_m, double bin_m, double slab_depth_m,
                  std::size_t samples_per_unit);

  void sample(const ParticleArrays& p);

  std::size_t bins() const { return bins_; }
  double bin_width() const { return width_ / static_cast<double>(bins_); }
  double height() const { return y0_; }

  struct Column {
    std::vector<double> mean, error;
  };
  struct Result {
    std::vector<double> x_m;
    Column number_density, solids_fraction, flux_up, flux_down, mean_vy;
    std::size_t batches = 0;
  };
  Result result(std::size_t batches) const;

  // The wall strips (the bins within `strip` of either wall) against the core (the bins
  // whose centres lie in [core_lo, core_hi]), each quantity taken per batch and then
  // averaged, so that the error bars are those of the ratio itself:
  //   wall_core_ratio   the strips' number density over the core's
  //   wall_vy, core_vy  the mean vertical velocity of the strips' and the core's particles
  //   wall_down_share   the share of the strips' particles moving down
  struct Estimate {
    double mean = 0.0, error = 0.0;
  };
  struct WallCore {
    Estimate wall_core_ratio, wall_vy, core_vy, wall_down_share;
    std::size_t batches = 0;
  };
  WallCore wall_core(std::size_t batches, double strip_m, double core_lo_m, double core_hi_m) const;
  // The CSV of result(batches), with a comment line naming the band and the window.
  std::string csv(std::size_t batches, double averaging_start_s) const;

  void save(ByteWriter& w) const;
  static ParticleProfile restore(ByteReader& r);

 private:
  ParticleProfile(double y0, double h, double width, std::size_t bins, double depth, BatchMeans sums);
  // The quantities summed per bin, in this order in the accumulator: count, volume, upward
  // momentum, downward momentum, vertical velocity, count moving down.
  static constexpr std::size_t kQuantities = 6;
  double y0_, h_, width_;
  std::size_t bins_;
  double depth_;
  BatchMeans sums_;
  std::vector<double> scratch_;
};

// The share of the particles whose centre is within `reach` of a side wall (x < reach or
// x > width - reach) and their mean vertical velocity (0 when there are none).
struct WallLayer {
  double share = 0.0;
  double mean_vy_m_s = 0.0;
};
WallLayer wall_layer(const ParticleArrays& p, double width_m, double reach_m);

}  // namespace riser
