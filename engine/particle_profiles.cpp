#include "engine/particle_profiles.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace riser {

namespace {

ParticleProfile::Estimate mean_and_error(const std::vector<double>& values) {
  ParticleProfile::Estimate e;
  if (values.empty()) return e;
  const double n = static_cast<double>(values.size());
  for (double v : values) e.mean += v / n;
  double var = 0.0;
  for (double v : values) var += (v - e.mean) * (v - e.mean);
  e.error = values.size() > 1 ? std::sqrt(var / (n - 1.0) / n) : 0.0;
  return e;
}

}  // namespace

ParticleProfile::ParticleProfile(double y0, double h, double width, double bin, double depth,
                                 std::size_t samples_per_unit)
    : ParticleProfile(y0, h, width, static_cast<std::size_t>(std::max(1.0, std::round(width / bin))), depth,
                      BatchMeans(kQuantities * static_cast<std::size_t>(std::max(1.0, std::round(width / bin))),
                                 samples_per_unit)) {}

ParticleProfile::ParticleProfile(double y0, double h, double width, std::size_t bins, double depth, BatchMeans sums)
    : y0_(y0), h_(h), width_(width), bins_(bins), depth_(depth), sums_(std::move(sums)), scratch_(kQuantities * bins) {}

void ParticleProfile::sample(const ParticleArrays& p) {
  std::fill(scratch_.begin(), scratch_.end(), 0.0);
  const double lo = y0_ - 0.5 * h_, hi = y0_ + 0.5 * h_;
  const double per_bin = static_cast<double>(bins_) / width_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.y[i] < lo || p.y[i] >= hi) continue;
    const auto b = static_cast<std::size_t>(std::clamp(p.x[i] * per_bin, 0.0, static_cast<double>(bins_) - 0.5));
    double* q = &scratch_[kQuantities * b];
    const double vy = p.vy[i], r = p.radius[i];
    q[0] += 1.0;
    q[1] += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    q[2] += vy > 0.0 ? p.mass[i] * vy : 0.0;
    q[3] += vy < 0.0 ? -p.mass[i] * vy : 0.0;
    q[4] += vy;
    q[5] += vy < 0.0 ? 1.0 : 0.0;
  }
  sums_.add(scratch_);
}

ParticleProfile::Result ParticleProfile::result(std::size_t batches) const {
  Result r;
  r.batches = sums_.batches(batches);
  const std::vector<double> mean = sums_.mean(batches), error = sums_.standard_error(batches);
  const double area = width_ / static_cast<double>(bins_) * h_, volume = area * depth_;
  auto column = [&](std::size_t q, double scale) {
    Column c;
    for (std::size_t b = 0; b < bins_; ++b) {
      c.mean.push_back(mean[kQuantities * b + q] * scale);
      c.error.push_back(error[kQuantities * b + q] * scale);
    }
    return c;
  };
  for (std::size_t b = 0; b < bins_; ++b) r.x_m.push_back((static_cast<double>(b) + 0.5) * width_ / static_cast<double>(bins_));
  r.number_density = column(0, 1.0 / area);
  r.solids_fraction = column(1, 1.0 / volume);
  r.flux_up = column(2, 1.0 / volume);
  r.flux_down = column(3, 1.0 / volume);
  // The mean velocity is a ratio of sums: each batch's own ratio, then their mean and spread.
  const std::vector<std::vector<double>> per_batch = sums_.batch_values(batches);
  r.mean_vy.mean.assign(bins_, 0.0);
  r.mean_vy.error.assign(bins_, 0.0);
  for (std::size_t b = 0; b < bins_; ++b) {
    std::vector<double> ratios;
    for (const std::vector<double>& batch : per_batch)
      if (batch[kQuantities * b] > 0.0) ratios.push_back(batch[kQuantities * b + 4] / batch[kQuantities * b]);
    const Estimate e = mean_and_error(ratios);
    r.mean_vy.mean[b] = e.mean;
    r.mean_vy.error[b] = e.error;
  }
  return r;
}

ParticleProfile::WallCore ParticleProfile::wall_core(std::size_t batches, double strip_m, double core_lo_m,
                                                     double core_hi_m) const {
  const double bin = width_ / static_cast<double>(bins_);
  std::vector<double> ratio, wall_vy, core_vy, down;
  for (const std::vector<double>& batch : sums_.batch_values(batches)) {
    double wall_n = 0.0, wall_v = 0.0, wall_down = 0.0, core_n = 0.0, core_v = 0.0;
    std::size_t wall_bins = 0, core_bins = 0;
    for (std::size_t b = 0; b < bins_; ++b) {
      const double x = (static_cast<double>(b) + 0.5) * bin;
      const double* q = &batch[kQuantities * b];
      if (x < strip_m || x > width_ - strip_m) {
        wall_n += q[0];
        wall_v += q[4];
        wall_down += q[5];
        ++wall_bins;
      } else if (x >= core_lo_m && x <= core_hi_m) {
        core_n += q[0];
        core_v += q[4];
        ++core_bins;
      }
    }
    if (wall_bins == 0 || core_bins == 0) continue;
    if (core_n > 0.0)
      ratio.push_back((wall_n / static_cast<double>(wall_bins)) / (core_n / static_cast<double>(core_bins)));
    if (wall_n > 0.0) {
      wall_vy.push_back(wall_v / wall_n);
      down.push_back(wall_down / wall_n);
    }
    if (core_n > 0.0) core_vy.push_back(core_v / core_n);
  }
  WallCore w;
  w.batches = ratio.size();
  w.wall_core_ratio = mean_and_error(ratio);
  w.wall_vy = mean_and_error(wall_vy);
  w.core_vy = mean_and_error(core_vy);
  w.wall_down_share = mean_and_error(down);
  return w;
}

std::string ParticleProfile::csv(std::size_t batches, double averaging_start_s) const {
  const Result r = result(batches);
  std::string out = fmt::format(
      "# lateral profile of the particle centres within {} m <= y < {} m in {} bins of {} mm; {} batches from t = {} "
      "s\n",
      y0_ - 0.5 * h_, y0_ + 0.5 * h_, bins_, 1e3 * width_ / static_cast<double>(bins_), r.batches, averaging_start_s);
  out += "x_m,number_density_m2,number_density_error,solids_fraction,solids_fraction_error,flux_up_kg_m2_s,"
         "flux_up_error,flux_down_kg_m2_s,flux_down_error,mean_vy_m_s,mean_vy_error\n";
  for (std::size_t b = 0; b < bins_; ++b)
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", r.x_m[b], r.number_density.mean[b],
                       r.number_density.error[b], r.solids_fraction.mean[b], r.solids_fraction.error[b],
                       r.flux_up.mean[b], r.flux_up.error[b], r.flux_down.mean[b], r.flux_down.error[b],
                       r.mean_vy.mean[b], r.mean_vy.error[b]);
  return out;
}

void ParticleProfile::save(ByteWriter& w) const {
  w.put(y0_);
  w.put(h_);
  w.put(width_);
  w.put<std::uint64_t>(bins_);
  w.put(depth_);
  sums_.save(w);
}

ParticleProfile ParticleProfile::restore(ByteReader& r) {
  const double y0 = r.get<double>("a profile height"), h = r.get<double>("a profile band");
  const double width = r.get<double>("a profile width");
  const auto bins = r.get<std::uint64_t>("a profile's bins");
  const double depth = r.get<double>("a profile's slab depth");
  if (!(h > 0.0) || !(width > 0.0) || bins == 0 || bins > (1u << 16) || !(depth > 0.0))
    r.fail("a particle profile", "impossible sizes");
  BatchMeans sums = BatchMeans::restore(r);
  if (sums.width() != kQuantities * bins) r.fail("a particle profile", "sizes that do not agree");
  return ParticleProfile(y0, h, width, static_cast<std::size_t>(bins), depth, std::move(sums));
}

WallLayer wall_layer(const ParticleArrays& p, double width_m, double reach_m) {
  WallLayer w;
  if (p.size() == 0) return w;
  std::size_t near = 0;
  double vy = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.x[i] < reach_m || p.x[i] > width_m - reach_m) {
      ++near;
      vy += p.vy[i];
    }
  w.share = static_cast<double>(near) / static_cast<double>(p.size());
  w.mean_vy_m_s = near > 0 ? vy / static_cast<double>(near) : 0.0;
  return w;
}

}  // namespace riser
