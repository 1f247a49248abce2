#pragma once
// Time averages with error bars from batch means: the averaging window is cut into equal
// batches, and the standard error is the spread of the batch means over sqrt(batches).
// Correlated samples (a riser's solids fraction) make the naive standard error too small;
// batches longer than the correlation time do not.
#include <cmath>
#include <cstddef>
#include <vector>

namespace riser {

class BatchMeans {
 public:
  // `width` quantities per sample, `samples_per_batch` samples in each batch.
  BatchMeans(std::size_t width, std::size_t samples_per_batch)
      : width_(width), per_batch_(samples_per_batch), current_(width, 0.0) {}

  void add(const std::vector<double>& sample) {
    for (std::size_t k = 0; k < width_; ++k) current_[k] += sample[k];
    if (++in_current_ == per_batch_) {
      for (double& v : current_) v /= static_cast<double>(per_batch_);
      batches_.push_back(current_);
      current_.assign(width_, 0.0);
      in_current_ = 0;
    }
  }

  std::size_t batches() const { return batches_.size(); }
  // Mean over the complete batches (a partial last batch is left out).
  std::vector<double> mean() const {
    std::vector<double> m(width_, 0.0);
    for (const auto& b : batches_)
      for (std::size_t k = 0; k < width_; ++k) m[k] += b[k] / static_cast<double>(batches_.size());
    return m;
  }
  // Standard error of the mean: std of the batch means / sqrt(batches); 0 with < 2 batches.
  std::vector<double> standard_error() const {
    std::vector<double> e(width_, 0.0);
    const std::size_t n = batches_.size();
    if (n < 2) return e;
    const std::vector<double> m = mean();
    for (const auto& b : batches_)
      for (std::size_t k = 0; k < width_; ++k) e[k] += (b[k] - m[k]) * (b[k] - m[k]);
    for (double& v : e) v = std::sqrt(v / static_cast<double>(n - 1) / static_cast<double>(n));
    return e;
  }

 private:
  std::size_t width_, per_batch_;
  std::vector<double> current_;
  std::size_t in_current_ = 0;
  std::vector<std::vector<double>> batches_;
};

}  // namespace riser
