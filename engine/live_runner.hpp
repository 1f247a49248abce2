#pragma once
// A simulation on its own thread, for the desktop app (issue 6). The GUI sends commands
// through one queue, applied by the engine at step boundaries, and reads the newest
// Snapshot, which the engine publishes by swapping a pointer: neither side ever waits for
// the other longer than that swap. Plain C++ (std::thread), so it is tested without Qt,
// including under ThreadSanitizer.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/scene.hpp"
#include "engine/simulation.hpp"
#include "engine/snapshot.hpp"

namespace riser {

struct RunnerStatus {
  double time_s = 0.0;
  std::uint64_t steps = 0;
  std::size_t particles = 0;
  bool running = false;
  double rate = 0.0;          // simulated seconds per wall second, over the last second
  double last_step_ms = 0.0;  // wall time of the latest step
  Simulation::LiveParameters parameters;  // as applied by the engine
  // The step boundary at which the latest commands were applied: step parameters_step + 1
  // was the first to run with them.
  std::uint64_t parameters_step = 0;
  std::string error;          // why the run stopped, if a step failed
  std::uint64_t snapshot_serial = 0;
  // Commands were posted that this status does not show yet (the engine applies them at
  // the next step boundary, and reports after that step): `running` may still be old.
  bool commands_pending = false;
};

// A run sampled by the engine every LiveRunner::kTraceEvery of simulated time, so that the
// live plots' points do not depend on how often the window draws.
struct TracePoint {
  double time_s = 0.0;
  double temperature_m2_s2 = 0.0;  // granular temperature (diagnostics.hpp)
  // Without gas: of the counts in cells of ten diameters (count_dispersion.hpp), and
  // under gravity read_fall (diagnostics.hpp): how the particles fall and settle.
  double dispersion = 0.0;
  double height_m = 0.0;
  double energy_above_floor_j = 0.0;
  // With gas: read_riser (run_recorder.hpp), the numbers of timeseries.csv's columns
  // pressure_drop_pa and solids_holdup_kg_m.
  double pressure_drop_pa = 0.0;
  double solids_holdup_kg_m = 0.0;
  CollisionParams particle;        // as applied when sampled
};
struct Trace {
  std::uint64_t run = 0;   // changes at every reset and load, where the points start again
  std::size_t first = 0;   // the run's index of points[0]
  std::vector<TracePoint> points;
};

class LiveRunner {
 public:
  static constexpr double kTraceEvery = 0.01;        // s of simulated time
  static constexpr std::size_t kTraceKept = 3000;    // the latest 30 s
  // Builds the simulation (PlacementError if the scene cannot be placed), paused.
  explicit LiveRunner(const Scene& scene);
  ~LiveRunner();  // stops the engine at the next step boundary and joins it
  LiveRunner(const LiveRunner&) = delete;
  LiveRunner& operator=(const LiveRunner&) = delete;

  void play();
  void pause();
  void step_once();  // one step, then paused
  void reset();      // back to t = 0 with the scene it was started with and the current parameters
  void load(const Scene& scene);  // a new scene from t = 0, paused
  void set_parameters(const Simulation::LiveParameters& p);
  // At most this many simulated seconds per wall second (slow motion); 0: as fast as it goes.
  void set_speed_limit(double sim_s_per_wall_s);
  // Stop (pause) when the simulated time reaches t_s; negative: never.
  void set_stop_time(double t_s);

  // The newest snapshot (never null after construction) and the engine's state.
  std::shared_ptr<const Snapshot> latest() const;
  RunnerStatus status() const;
  const Scene& initial_scene() const { return scene_; }
  // The trace's points from the run's index `from` on, when `run` is the current run;
  // otherwise all the current run's points that are kept.
  Trace trace_since(std::uint64_t run, std::size_t from) const;

  // Blocks until every command posted so far is applied and the engine has finished
  // `steps` steps in total, or a step has failed, or `timeout` passes; returns the status
  // then. For tests and automation.
  RunnerStatus wait_until(std::uint64_t steps, std::chrono::milliseconds timeout) const;

 private:
  using Command = std::function<void()>;
  void post(Command c);
  void run();
  void publish(bool force);
  RunnerStatus status_locked() const;  // status() with mutex_ held
  // Engine thread: a new run's trace (its t = 0 point), and a point when one is due.
  void restart_trace();
  void sample_trace();

  Scene scene_;  // the scene of the last load (engine thread only after construction)
  std::unique_ptr<Simulation> sim_;
  // Engine-thread state.
  bool running_ = false;
  int pending_steps_ = 0;
  double speed_limit_ = 0.0, stop_time_ = -1.0;
  std::chrono::steady_clock::time_point pace_wall_start_;
  double pace_sim_start_ = 0.0;
  std::chrono::steady_clock::time_point last_publish_;
  std::deque<std::pair<std::chrono::steady_clock::time_point, double>> rate_window_;

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::deque<Command> queue_;
  bool quit_ = false;
  std::uint64_t posted_ = 0, done_ = 0;  // commands posted, and applied with the status updated
  std::shared_ptr<const Snapshot> latest_;
  RunnerStatus status_;
  double next_trace_s_ = 0.0;  // engine thread
  std::uint64_t trace_run_ = 0;
  std::size_t trace_first_ = 0;
  std::deque<TracePoint> trace_;
  std::thread thread_;
};

}  // namespace riser
