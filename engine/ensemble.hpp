#pragma once
// Several runs of one case that differ only in their seed (different feed sequences): the
// case's estimate of a quantity from the runs' own estimates, with two error bars
// (issue 30, "Ensembles"):
//   between  the spread of the run means, std / sqrt(n): it holds every source of
//            difference between runs, the seed's included; needs two runs or more;
//   within   the runs' own batch-mean errors combined, sqrt(sum e_i^2) / n: the error
//            the time average of each run would have if the seed did not matter.
// Two cases are honestly different when their means differ by more than their errors,
// the larger of the two for each.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace riser {

struct RunEstimate {
  double mean = 0.0, error = 0.0;
};

struct EnsembleEstimate {
  double mean = 0.0;
  double between_error = 0.0;  // 0 for a single run
  double within_error = 0.0;
  std::size_t runs = 0;
  // The error to compare by: the larger of the two.
  double error() const { return std::max(between_error, within_error); }
};

inline EnsembleEstimate combine(const std::vector<RunEstimate>& runs) {
  EnsembleEstimate e;
  e.runs = runs.size();
  if (runs.empty()) return e;
  const double n = static_cast<double>(runs.size());
  double squares = 0.0;
  for (const RunEstimate& r : runs) {
    e.mean += r.mean / n;
    squares += r.error * r.error;
  }
  e.within_error = std::sqrt(squares) / n;
  if (runs.size() > 1) {
    double var = 0.0;
    for (const RunEstimate& r : runs) var += (r.mean - e.mean) * (r.mean - e.mean);
    e.between_error = std::sqrt(var / (n - 1.0) / n);
  }
  return e;
}

}  // namespace riser
