#pragma once
// Wall time spent in each stage of the step, accumulated over a run (Box2D's b2Profile).
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace riser {

class StageProfile {
 public:
  // The slot of the stage called `name`, added if new (a rebuilt stage list keeps its times).
  int add_stage(std::string name) {
    for (std::size_t k = 0; k < names_.size(); ++k)
      if (names_[k] == name) return static_cast<int>(k);
    names_.push_back(std::move(name));
    seconds_.push_back(0.0);
    return static_cast<int>(names_.size()) - 1;
  }
  void add(int stage, double seconds) { seconds_[stage] += seconds; }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<double>& seconds() const { return seconds_; }
  double total() const {
    double s = 0.0;
    for (double v : seconds_) s += v;
    return s;
  }

 private:
  std::vector<std::string> names_;
  std::vector<double> seconds_;
};

// Adds the lifetime of the scope to one stage.
class StageTimer {
 public:
  StageTimer(StageProfile& profile, int stage)
      : profile_(profile), stage_(stage), start_(std::chrono::steady_clock::now()) {}
  ~StageTimer() {
    const auto d = std::chrono::steady_clock::now() - start_;
    profile_.add(stage_, std::chrono::duration<double>(d).count());
  }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  StageProfile& profile_;
  int stage_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace riser
