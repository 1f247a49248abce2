#include "engine/live_runner.hpp"

#include <algorithm>
#include <cmath>

#include "engine/count_dispersion.hpp"
#include "engine/diagnostics.hpp"
#include "engine/event_driver.hpp"
#include "engine/run_recorder.hpp"

namespace riser {
namespace {
// At most this often a new snapshot while running: the screen refreshes at 60 Hz.
constexpr auto kPublishEvery = std::chrono::milliseconds(16);
}  // namespace

LiveRunner::LiveRunner(const Scene& scene) : scene_(scene), sim_(std::make_unique<Simulation>(scene)) {
  status_.parameters = sim_->live_parameters();
  status_.particles = sim_->particles().size();
  publish(true);
  restart_trace();
  thread_ = std::thread([this] { run(); });
}

LiveRunner::~LiveRunner() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void LiveRunner::post(Command c) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(c));
    ++posted_;
  }
  changed_.notify_all();
}

void LiveRunner::play() {
  post([this] {
    running_ = true;
    pace_wall_start_ = std::chrono::steady_clock::now();
    pace_sim_start_ = sim_->time();
  });
}
void LiveRunner::pause() { post([this] { running_ = false; }); }
void LiveRunner::step_once() {
  post([this] {
    running_ = false;
    ++pending_steps_;
  });
}
void LiveRunner::reset() {
  post([this] {
    const Simulation::LiveParameters p = sim_->live_parameters();
    sim_ = std::make_unique<Simulation>(scene_);
    sim_->set_live_parameters(p);
    running_ = false;
    pending_steps_ = 0;
    rate_window_.clear();
    restart_trace();
  });
}
void LiveRunner::load(const Scene& scene) {
  // Placement happens on the engine thread; a scene that cannot be placed leaves the old run.
  post([this, scene] {
    try {
      auto next = std::make_unique<Simulation>(scene);
      sim_ = std::move(next);
      scene_ = scene;
      running_ = false;
      rate_window_.clear();
      restart_trace();
      std::lock_guard lock(mutex_);
      status_.error.clear();
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex_);
      status_.error = e.what();
    }
  });
}
void LiveRunner::set_parameters(const Simulation::LiveParameters& p) {
  post([this, p] { sim_->set_live_parameters(p); });
}
void LiveRunner::set_speed_limit(double limit) {
  post([this, limit] {
    speed_limit_ = std::max(0.0, limit);
    pace_wall_start_ = std::chrono::steady_clock::now();
    pace_sim_start_ = sim_->time();
  });
}
void LiveRunner::set_stop_time(double t_s) { post([this, t_s] { stop_time_ = t_s; }); }

std::shared_ptr<const Snapshot> LiveRunner::latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

RunnerStatus LiveRunner::status() const {
  std::lock_guard lock(mutex_);
  return status_locked();
}

RunnerStatus LiveRunner::status_locked() const {
  RunnerStatus s = status_;
  s.commands_pending = done_ < posted_;
  return s;
}

Trace LiveRunner::trace_since(std::uint64_t run, std::size_t from) const {
  std::lock_guard lock(mutex_);
  Trace out;
  out.run = trace_run_;
  out.first = run == trace_run_ ? std::max(from, trace_first_) : trace_first_;
  const std::size_t end = trace_first_ + trace_.size();
  if (out.first < end) out.points.assign(trace_.begin() + static_cast<std::ptrdiff_t>(out.first - trace_first_), trace_.end());
  out.first = std::min(out.first, end);
  return out;
}

void LiveRunner::restart_trace() {
  {
    std::lock_guard lock(mutex_);
    ++trace_run_;
    trace_first_ = 0;
    trace_.clear();
  }
  next_trace_s_ = sim_->time();
  sample_trace();
}

void LiveRunner::sample_trace() {
  // A hair of slack: a step's end time is a sum of dt's, not a multiple of the interval.
  if (sim_->time() < next_trace_s_ - 1e-9 * kTraceEvery) return;
  // A granular gas of no particles has nothing to plot; a riser starts from its empty tube.
  if (!sim_->gas() && sim_->particles().empty()) return;
  TracePoint p;
  p.time_s = sim_->time();
  p.temperature_m2_s2 = measure_energy_momentum(sim_->particles()).temperature_m2_s2;
  if (sim_->gas()) {
    const RiserReading r = read_riser(*sim_);
    p.pressure_drop_pa = r.section.pressure_drop_pa;
    p.solids_holdup_kg_m = r.solids_holdup_kg_m;
  } else {
    const Scene& scene = sim_->scene();
    p.dispersion = count_dispersion(sim_->particles(), scene).index;
    if (scene.has_gravity()) {
      const FallReading fall = read_fall(sim_->particles(), scene.gravity_m_s2, scene.domain);
      p.height_m = fall.height_m;
      p.energy_above_floor_j = fall.energy_above_floor_j;
    }
  }
  p.particle = sim_->live_parameters().particle;
  next_trace_s_ = (std::floor(p.time_s / kTraceEvery + 1e-6) + 1.0) * kTraceEvery;
  std::lock_guard lock(mutex_);
  trace_.push_back(p);
  if (trace_.size() > kTraceKept) {
    trace_.pop_front();
    ++trace_first_;
  }
}

RunnerStatus LiveRunner::wait_until(std::uint64_t steps, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  const std::uint64_t posted = posted_;
  changed_.wait_for(lock, timeout, [&] {
    return (done_ >= posted && status_.steps >= steps) || !status_.error.empty();
  });
  return status_locked();
}

void LiveRunner::publish(bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_publish_ < kPublishEvery) return;
  last_publish_ = now;
  // The copy is made outside the lock; only the pointer swap is inside.
  auto snapshot = std::make_shared<const Snapshot>(take_snapshot(*sim_));
  std::lock_guard lock(mutex_);
  latest_ = std::move(snapshot);
  ++status_.snapshot_serial;
}

void LiveRunner::run() {
  for (;;) {
    std::deque<Command> commands;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return quit_ || !queue_.empty() || running_ || pending_steps_ > 0; });
      if (quit_) return;
      commands.swap(queue_);
    }
    // Step boundary: every queued command applies before the next step.
    for (Command& c : commands) c();
    const std::uint64_t boundary = sim_->steps();
    bool stepped = false;
    if (running_ || pending_steps_ > 0) {
      const auto start = std::chrono::steady_clock::now();
      try {
        sim_->step();
        stepped = true;
        sample_trace();
      } catch (const StepFailure& e) {
        running_ = false;
        std::lock_guard lock(mutex_);
        status_.error = e.what();
      }
      const auto end = std::chrono::steady_clock::now();
      const double step_ms = std::chrono::duration<double, std::milli>(end - start).count();
      if (pending_steps_ > 0) --pending_steps_;
      if (stop_time_ >= 0.0 && sim_->time() >= stop_time_ - 0.5 * sim_->scene().dt_s) running_ = false;
      rate_window_.emplace_back(end, sim_->time());
      while (rate_window_.size() > 2 && end - rate_window_.front().first > std::chrono::seconds(1))
        rate_window_.pop_front();
      std::lock_guard lock(mutex_);
      status_.last_step_ms = step_ms;
      if (rate_window_.size() >= 2) {
        const double wall = std::chrono::duration<double>(rate_window_.back().first - rate_window_.front().first).count();
        status_.rate = wall > 0.0 ? (rate_window_.back().second - rate_window_.front().second) / wall : 0.0;
      }
    }
    publish(!commands.empty() || !running_ || !stepped);
    {
      std::lock_guard lock(mutex_);
      const Simulation::LiveParameters p = sim_->live_parameters();
      if (!(p == status_.parameters) || !commands.empty()) status_.parameters_step = boundary;
      status_.parameters = p;
      status_.time_s = sim_->time();
      status_.steps = sim_->steps();
      status_.particles = sim_->particles().size();
      status_.running = running_;
      done_ += commands.size();
    }
    changed_.notify_all();
    if (running_ && speed_limit_ > 0.0) {
      // Slow motion: sleep until the wall clock catches up with the simulated time.
      const double ahead = (sim_->time() - pace_sim_start_) / speed_limit_;
      const auto due = pace_wall_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                              std::chrono::duration<double>(ahead));
      std::unique_lock lock(mutex_);
      changed_.wait_until(lock, due, [&] { return quit_ || !queue_.empty(); });
    }
  }
}

}  // namespace riser
