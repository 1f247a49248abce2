#pragma once
// Progress of a long run on stderr: a redrawn bar with simulated time, rate and ETA on a
// terminal; plain lines every tenth of the run otherwise (logs, CI).
#include <chrono>
#include <cstdio>
#include <string>

namespace riser::app {

class Progress {
 public:
  Progress(double start_s, double end_s, bool enabled);
  void update(double sim_time_s, std::size_t particles);
  void finish(double sim_time_s, std::size_t particles);

 private:
  std::string line(double sim_time_s, std::size_t particles) const;
  double start_s_, end_s_;
  bool enabled_, tty_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point wall_start_, last_draw_;
};

}  // namespace riser::app
