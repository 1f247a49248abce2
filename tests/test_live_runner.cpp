// The engine thread of the desktop app: commands reach the engine at the next step
// boundary, pause/step/resume/reset do what they say, and the snapshot handoff never
// blocks (this file also runs under ThreadSanitizer: make test-tsan).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "engine/live_runner.hpp"
#include "engine/run_recorder.hpp"
#include "engine/scene_loader.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

using namespace std::chrono_literals;

Scene mini_riser() {
  return load_scene(std::filesystem::path(RISER_TEST_DATA_DIR) / "mini-riser.toml", {"feed.mass_flux=25"});
}

TEST(LiveRunner, StartsPausedWithASnapshot) {
  LiveRunner runner(mini_riser());
  std::this_thread::sleep_for(20ms);
  const RunnerStatus s = runner.status();
  EXPECT_EQ(s.steps, 0u);
  EXPECT_FALSE(s.running);
  ASSERT_NE(runner.latest(), nullptr);
  EXPECT_EQ(runner.latest()->particles(), 300u);
}

TEST(LiveRunner, ParametersReachTheEngineByTheNextStep) {
  LiveRunner runner(mini_riser());
  Simulation::LiveParameters p = runner.status().parameters;
  p.particle.e = 0.5;
  p.wall.mu = 0.1;
  p.gas_velocity_m_s = 7.5;
  p.magnus_lift = true;
  runner.set_parameters(p);
  runner.step_once();
  const RunnerStatus s = runner.wait_until(1, 5s);
  ASSERT_EQ(s.steps, 1u);
  // Read back from the engine's Simulation, applied before step 1 ran.
  EXPECT_EQ(s.parameters, p);
  EXPECT_EQ(s.parameters_step, 0u);
  EXPECT_EQ(runner.latest()->parameters.gas_velocity_m_s, 7.5);
  EXPECT_TRUE(runner.latest()->parameters.magnus_lift);
}

// A window that shows the state must not take the status of the last step for it while a
// command is on its way (a Play button showed "Play" again for a tick after Play).
TEST(LiveRunner, StatusSaysWhenCommandsAreStillOnTheirWay) {
  LiveRunner runner(mini_riser());
  runner.play();
  const RunnerStatus playing = runner.wait_until(3, 10s);
  ASSERT_TRUE(playing.running);
  EXPECT_FALSE(playing.commands_pending);
  runner.pause();
  // The engine is most likely inside a step, and applies the pause at its end; whenever
  // this call comes, a status that says nothing is pending shows the pause.
  const RunnerStatus on_its_way = runner.status();
  EXPECT_TRUE(on_its_way.commands_pending || !on_its_way.running);
  const RunnerStatus applied = runner.wait_until(0, 5s);
  EXPECT_FALSE(applied.commands_pending);
  EXPECT_FALSE(applied.running);
}

TEST(LiveRunner, AGranularGasIsSampledEveryHundredthOfASecond) {
  // The live plots' points come from the engine at fixed simulated times, not from how
  // often the window draws: 0, 0.01, ..., 0.1 s with dt = 2.5 ms.
  Scene s = test::periodic_box(0.02, 0.02);
  test::random_gas(s, 0.1, 0.5);
  s.particle_collision = {0.9, 0.0, 0.0};
  s.dt_s = 2.5e-3;
  LiveRunner runner(s);
  const Trace start = runner.trace_since(0, 0);
  ASSERT_EQ(start.points.size(), 1u);
  EXPECT_EQ(start.points[0].time_s, 0.0);
  EXPECT_NEAR(start.points[0].temperature_m2_s2, 0.5, 0.05);
  runner.set_stop_time(0.1);
  runner.play();
  ASSERT_EQ(runner.wait_until(40, 20s).steps, 40u);
  const Trace later = runner.trace_since(start.run, 1);
  EXPECT_EQ(later.run, start.run);
  EXPECT_EQ(later.first, 1u);
  ASSERT_EQ(later.points.size(), 10u);
  for (std::size_t k = 0; k < later.points.size(); ++k) {
    EXPECT_NEAR(later.points[k].time_s, 0.01 * static_cast<double>(k + 1), 1e-12);
    EXPECT_EQ(later.points[k].particle.e, 0.9);
  }
  EXPECT_LT(later.points.back().temperature_m2_s2, 0.5 * start.points[0].temperature_m2_s2);  // it cools
  EXPECT_GT(later.points.back().dispersion, 0.0);
  EXPECT_TRUE(runner.trace_since(start.run, 11).points.empty());  // nothing new
  // A reset starts a new run with its t = 0 point; an old reader gets all of it.
  runner.reset();
  runner.wait_until(0, 5s);
  const Trace again = runner.trace_since(start.run, 11);
  EXPECT_NE(again.run, start.run);
  EXPECT_EQ(again.first, 0u);
  ASSERT_EQ(again.points.size(), 1u);
  EXPECT_EQ(again.points[0].time_s, 0.0);
}

TEST(LiveRunner, ABouncingBallKeepsRestitutionSquaredOfItsEnergyAtEachBounce) {
  // The preset's bead (e = 0.9 on the wall) dropped from 10 cm: its energy above the floor
  // stays put in flight and keeps e^2 = 0.81 of itself at each bounce (MODEL.md 9), which
  // the live plots show as equal steps on a log axis. Bounces are 0.13 s or more apart
  // until 1.5 s, so each falls between two samples 0.01 s apart. In flight the force step
  // moves the energy by about v dt / h relative (v <= 1.4 m/s, dt = 10 us, h >= 2 cm:
  // 7e-4), so a ratio of two samples is good to about 1.2e-3.
  LiveRunner runner(load_scene(std::filesystem::path(RISER_PRESETS_DIR) / "bouncing-ball.toml"));
  runner.set_stop_time(1.5);
  runner.play();
  ASSERT_EQ(runner.wait_until(150000, 60s).steps, 150000u);
  const Trace trace = runner.trace_since(0, 0);
  ASSERT_EQ(trace.points.size(), 151u);
  EXPECT_NEAR(trace.points[0].height_m, 0.1, 1e-12);
  std::vector<double> drops;
  for (std::size_t k = 1; k < trace.points.size(); ++k) {
    const double ratio = trace.points[k].energy_above_floor_j / trace.points[k - 1].energy_above_floor_j;
    if (ratio < 0.95) {
      drops.push_back(ratio);
    } else {
      EXPECT_NEAR(ratio, 1.0, 1.2e-3) << "in flight at t = " << trace.points[k].time_s;
    }
  }
  // Fall time sqrt(2 h0 / g) = 0.143 s, then flights of 0.286 s times e^n (n = 1, 2, ...):
  // bounces at 0.143, 0.400, 0.631, 0.839, 1.03, 1.20, 1.35 and 1.48 s.
  ASSERT_EQ(drops.size(), 8u);
  for (double ratio : drops) EXPECT_NEAR(ratio, 0.81, 1.2e-3);
}

TEST(LiveRunner, ARiserIsSampledWithTheNumbersOfItsTimeseries) {
  // The hold-up and pressure-drop plots get what riser run writes to timeseries.csv
  // (read_riser, between the scene's probes), every 0.01 s of simulated time: the same
  // scene stepped here gives the same numbers at the same steps.
  Scene s = mini_riser();
  s.output.pressure_probes = std::array<double, 2>{0.02, 0.08};  // not the file's
  LiveRunner runner(s);  // dt = 0.1 ms
  runner.set_stop_time(0.03);
  runner.play();
  ASSERT_EQ(runner.wait_until(300, 30s).steps, 300u);
  const Trace trace = runner.trace_since(0, 0);
  ASSERT_EQ(trace.points.size(), 4u);  // t = 0, 0.01, 0.02, 0.03 s
  Simulation same(s);
  for (std::size_t k = 0; k < trace.points.size(); ++k) {
    const TracePoint& p = trace.points[k];
    if (k > 0)
      for (int step = 0; step < 100; ++step) same.step();
    EXPECT_NEAR(p.time_s, 0.01 * static_cast<double>(k), 1e-12);
    const RiserReading r = read_riser(same);
    EXPECT_EQ(p.pressure_drop_pa, r.section.pressure_drop_pa) << "t = " << p.time_s;
    EXPECT_EQ(p.solids_holdup_kg_m, r.solids_holdup_kg_m) << "t = " << p.time_s;
  }
  // Hold-up: the 300 beads of 0.5 mm glass per diameter of depth at the start.
  EXPECT_NEAR(trace.points[0].solids_holdup_kg_m, 300 * sphere_mass(5e-4, 2620.0) / 5e-4, 1e-12);
  EXPECT_GT(trace.points.back().pressure_drop_pa, 0.0);  // the gas carries the beads' weight
}

TEST(LiveRunner, PauseStepResumeAndReset) {
  LiveRunner runner(mini_riser());
  runner.step_once();
  EXPECT_EQ(runner.wait_until(1, 5s).steps, 1u);
  runner.step_once();
  runner.step_once();
  EXPECT_EQ(runner.wait_until(3, 5s).steps, 3u);
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(runner.status().steps, 3u);  // paused: no more steps
  runner.play();
  const RunnerStatus going = runner.wait_until(20, 10s);
  EXPECT_GE(going.steps, 20u);
  EXPECT_TRUE(going.running);
  runner.pause();
  std::this_thread::sleep_for(50ms);
  const std::uint64_t stopped = runner.status().steps;
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(runner.status().steps, stopped);
  EXPECT_FALSE(runner.status().running);
  runner.reset();
  runner.step_once();
  EXPECT_EQ(runner.wait_until(1, 5s).steps, 1u);
  std::this_thread::sleep_for(20ms);
  EXPECT_EQ(runner.status().steps, 1u);  // from t = 0 again
}

TEST(LiveRunner, SpeedLimitSlowsTheRun) {
  LiveRunner runner(mini_riser());
  runner.set_speed_limit(0.01);  // 0.01 simulated s per wall s: 100 steps of 1e-4 s per s
  runner.play();
  std::this_thread::sleep_for(300ms);
  runner.pause();
  const RunnerStatus s = runner.status();
  // About 30 steps in 0.3 s; never the hundreds an unlimited run makes.
  EXPECT_LE(s.steps, 45u);
  EXPECT_GE(s.steps, 5u);
}

TEST(LiveRunner, StopTimeAndSnapshotsWhileRunning) {
  LiveRunner runner(mini_riser());
  runner.set_stop_time(0.005);
  runner.play();
  std::uint64_t serial = 0;
  int fresh = 0;
  for (int k = 0; k < 200 && runner.status().steps < 50; ++k) {
    const auto snap = runner.latest();  // the GUI's side of the handoff
    ASSERT_NE(snap, nullptr);
    if (runner.status().snapshot_serial != serial) ++fresh;
    serial = runner.status().snapshot_serial;
    std::this_thread::sleep_for(5ms);
  }
  const RunnerStatus s = runner.wait_until(50, 10s);
  EXPECT_EQ(s.steps, 50u);
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(runner.status().steps, 50u);  // stopped at 0.005 s
  EXPECT_NEAR(runner.latest()->time_s, 0.005, 1e-9);
  EXPECT_GT(fresh, 0);
}

TEST(LiveRunner, ClosingDuringARunStopsCleanly) {
  auto runner = std::make_unique<LiveRunner>(mini_riser());
  runner->play();
  const RunnerStatus s = runner->wait_until(5, 10s);
  ASSERT_GE(s.steps, 5u);
  ASSERT_TRUE(runner->status().running) << "the engine must still be stepping when it is closed";
  // The destructor stops the engine at the next step boundary: a step of the mini riser
  // takes well under a millisecond, so a second is ample and a hang fails here.
  const auto start = std::chrono::steady_clock::now();
  runner.reset();
  EXPECT_LT(std::chrono::steady_clock::now() - start, 1s);
}

}  // namespace
}  // namespace riser
