#pragma once
// Time averages with error bars from batch means: the averaging window is cut into equal
// batches, and the standard error is the spread of the batch means over sqrt(batches).
// Correlated samples (a riser's solids fraction) make the naive standard error too small;
// batches longer than the correlation time do not.
//
// Samples are summed into small units of a fixed number of samples, and the units are
// grouped into batches only when the result is read. So the batches do not depend on how
// long the run was planned to be: a run resumed to a later end gets exactly the batches of
// an uninterrupted run over the same window.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/checkpoint_io.hpp"

namespace riser {

class BatchMeans {
 public:
  // `width` quantities per sample, summed in units of `samples_per_unit` samples.
  BatchMeans(std::size_t width, std::size_t samples_per_unit)
      : width_(width), per_unit_(std::max<std::size_t>(1, samples_per_unit)), current_(width, 0.0) {}

  void add(const std::vector<double>& sample) {
    for (std::size_t k = 0; k < width_; ++k) current_[k] += sample[k];
    if (++in_current_ == per_unit_) {
      for (double v : current_) sums_.push_back(v);
      current_.assign(width_, 0.0);
      in_current_ = 0;
    }
  }
  std::size_t width() const { return width_; }
  std::size_t units() const { return sums_.size() / width_; }
  // The number of batches actually formed when `wanted` are asked for: at most one per unit.
  std::size_t batches(std::size_t wanted) const { return std::min(wanted, units()); }

  // Mean over `wanted` equal batches of whole units (units left over at the end are left out).
  std::vector<double> mean(std::size_t wanted) const {
    const auto bm = batch_means(wanted);
    std::vector<double> m(width_, 0.0);
    for (const auto& b : bm)
      for (std::size_t k = 0; k < width_; ++k) m[k] += b[k] / static_cast<double>(bm.size());
    return m;
  }
  // Standard error of the mean: std of the batch means / sqrt(batches); 0 with < 2 batches.
  std::vector<double> standard_error(std::size_t wanted) const {
    const auto bm = batch_means(wanted);
    std::vector<double> e(width_, 0.0);
    const std::size_t n = bm.size();
    if (n < 2) return e;
    const std::vector<double> m = mean(wanted);
    for (const auto& b : bm)
      for (std::size_t k = 0; k < width_; ++k) e[k] += (b[k] - m[k]) * (b[k] - m[k]);
    for (double& v : e) v = std::sqrt(v / static_cast<double>(n - 1) / static_cast<double>(n));
    return e;
  }

  // The batch means themselves (batches x width), for quantities derived per batch, such
  // as a ratio of two summed quantities.
  std::vector<std::vector<double>> batch_values(std::size_t wanted) const { return batch_means(wanted); }

  void save(ByteWriter& w) const {
    w.put<std::uint64_t>(width_);
    w.put<std::uint64_t>(per_unit_);
    w.put_vector(current_);
    w.put<std::uint64_t>(in_current_);
    w.put_vector(sums_);
  }
  static BatchMeans restore(ByteReader& r) {
    const auto width = r.get<std::uint64_t>("a batch-means width");
    const auto per_unit = r.get<std::uint64_t>("a batch unit size");
    if (width == 0 || width > (1u << 20) || per_unit == 0) r.fail("batch means", "impossible sizes");
    BatchMeans m(static_cast<std::size_t>(width), static_cast<std::size_t>(per_unit));
    m.current_ = r.get_vector<double>("a partial unit");
    m.in_current_ = static_cast<std::size_t>(r.get<std::uint64_t>("a partial unit count"));
    m.sums_ = r.get_vector<double>("the unit sums");
    if (m.current_.size() != width || m.in_current_ >= per_unit || m.sums_.size() % width != 0)
      r.fail("batch means", "sizes that do not agree");
    return m;
  }

 private:
  std::vector<std::vector<double>> batch_means(std::size_t wanted) const {
    const std::size_t nb = batches(wanted);
    std::vector<std::vector<double>> out;
    if (nb == 0) return out;
    const std::size_t per_batch = units() / nb;
    const double samples = static_cast<double>(per_batch * per_unit_);
    for (std::size_t b = 0; b < nb; ++b) {
      std::vector<double> m(width_, 0.0);
      for (std::size_t u = b * per_batch; u < (b + 1) * per_batch; ++u)
        for (std::size_t k = 0; k < width_; ++k) m[k] += sums_[u * width_ + k];
      for (double& v : m) v /= samples;
      out.push_back(std::move(m));
    }
    return out;
  }

  std::size_t width_, per_unit_;
  std::vector<double> current_;
  std::size_t in_current_ = 0;
  std::vector<double> sums_;  // units x width
};

}  // namespace riser
