// riserlab under Xvfb (ctest runs this through xvfb-run): the window opens and its picture
// matches a baseline, the controls reach the engine by the next step, the run buttons do
// what they say, and closing during a run stops cleanly.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include <sys/wait.h>

#include <QAbstractButton>
#include <QApplication>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QPushButton>
#include <QSlider>
#include <QWheelEvent>
#include <QTest>
#include <vtkImageData.h>

#include "app/gui/live_plots.hpp"
#include "app/gui/main_window.hpp"
#include "engine/scene_loader.hpp"
#include "ffprobe_frames.hpp"
#include "image_baseline.hpp"
#include "render/image_io.hpp"

namespace riser::gui {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

using riser::test::ffprobe_frame_count;

// Lets the event loop run until `done` or the timeout.
template <class F>
bool process_until(F done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    QApplication::processEvents(QEventLoop::AllEvents, 20);
    std::this_thread::sleep_for(2ms);
  }
  return true;
}

QPushButton* button(MainWindow& w, const QString& text) {
  for (QPushButton* b : w.findChildren<QPushButton*>())
    if (b->text() == text) return b;
  return nullptr;
}

TEST(Gui, WindowPictureMatchesTheBaseline) {
  MainWindow w;
  w.resize(1200, 800);
  w.show();
  ASSERT_TRUE(w.open_preset("riser-section"));
  w.runner()->set_stop_time(0.05);
  w.play();
  ASSERT_TRUE(process_until([&] { return !w.runner()->status().running && w.runner()->status().steps == 200; }, 60s));
  process_until([] { return false; }, 200ms);  // the last frame drawn
  // The whole window is saved and must not be blank; the VTK view is compared with its
  // baseline (the status bar's rate and the plots' timing differ from run to run).
  const fs::path window_png = fs::temp_directory_path() / "riserlab_window.png";
  ASSERT_TRUE(w.save_picture(QString::fromStdString(window_png.string())));
  EXPECT_GT(render::non_background_fraction(render::read_png(window_png)), 0.3);
  const fs::path out = fs::temp_directory_path() / "riserlab_view.png";
  ASSERT_TRUE(w.view_image().save(QString::fromStdString(out.string())));
  EXPECT_TRUE(test::matches_baseline(render::read_png(out), "riserlab_view"));
}

TEST(Gui, ControlsReachTheEngineByTheNextStep) {
  MainWindow w;
  w.show();
  ASSERT_TRUE(w.open_preset("riser-section"));
  auto spins = w.findChildren<QDoubleSpinBox*>();
  ASSERT_GE(spins.size(), 5);
  // The order of the panel: pp e, pp mu, wall e, wall mu, gas velocity.
  spins[0]->setValue(0.8);
  spins[3]->setValue(0.5);
  spins[4]->setValue(6.5);
  for (QCheckBox* c : w.findChildren<QCheckBox*>())
    if (c->text() == "Magnus lift") c->setChecked(true);
  const std::uint64_t before = w.runner()->status().steps;
  QTest::mouseClick(button(w, "Step"), Qt::LeftButton);
  const RunnerStatus s = w.runner()->wait_until(before + 1, 5s);
  ASSERT_EQ(s.steps, before + 1);
  EXPECT_DOUBLE_EQ(s.parameters.particle.e, 0.8);
  EXPECT_DOUBLE_EQ(s.parameters.wall.mu, 0.5);
  EXPECT_DOUBLE_EQ(s.parameters.gas_velocity_m_s, 6.5);
  EXPECT_TRUE(s.parameters.magnus_lift);
  EXPECT_LE(s.parameters_step, before);  // applied before that step ran
}

TEST(Gui, PauseStepResumeReset) {
  MainWindow w;
  w.show();
  ASSERT_TRUE(w.open_preset("riser-section"));
  QTest::mouseClick(button(w, "Step"), Qt::LeftButton);
  QTest::mouseClick(button(w, "Step"), Qt::LeftButton);
  EXPECT_EQ(w.runner()->wait_until(2, 5s).steps, 2u);
  QTest::mouseClick(button(w, "Play"), Qt::LeftButton);
  // A refresh before the runner has applied Play and reported a step keeps the label the
  // click gave it (it used to follow the runner's old status back to "Play" for a tick).
  w.refresh_from_engine();
  EXPECT_NE(button(w, "Pause"), nullptr);
  EXPECT_TRUE(process_until([&] { return w.runner()->status().steps > 20; }, 20s));
  ASSERT_NE(button(w, "Pause"), nullptr);
  QTest::mouseClick(button(w, "Pause"), Qt::LeftButton);
  ASSERT_TRUE(process_until([&] { return !w.runner()->status().running; }, 5s));
  const std::uint64_t paused_at = w.runner()->status().steps;
  process_until([] { return false; }, 100ms);
  EXPECT_EQ(w.runner()->status().steps, paused_at);
  // Step while playing pauses after one step: the button says "Play" at once.
  QTest::mouseClick(button(w, "Play"), Qt::LeftButton);
  ASSERT_TRUE(process_until([&] { return w.runner()->status().steps > paused_at + 5; }, 20s));
  QTest::mouseClick(button(w, "Step"), Qt::LeftButton);
  w.refresh_from_engine();
  EXPECT_NE(button(w, "Play"), nullptr);
  ASSERT_TRUE(process_until([&] { return !w.runner()->status().running; }, 5s));
  EXPECT_NE(button(w, "Play"), nullptr);
  QTest::mouseClick(button(w, "Reset"), Qt::LeftButton);
  EXPECT_EQ(w.runner()->wait_until(0, 5s).steps, 0u);
  EXPECT_DOUBLE_EQ(w.runner()->status().time_s, 0.0);
}

TEST(Gui, SaveTheChangedSceneAsANewPreset) {
  MainWindow w;
  w.show();
  ASSERT_TRUE(w.open_preset("riser-section"));
  Simulation::LiveParameters p = w.runner()->status().parameters;
  p.particle.e = 1.0;
  p.particle.mu = 0.0;
  p.gas_velocity_m_s = 7.5;
  w.set_live(p);
  w.runner()->step_once();
  w.runner()->wait_until(1, 5s);
  const fs::path file = fs::temp_directory_path() / "riserlab_saved.toml";
  ASSERT_TRUE(w.save_scene(QString::fromStdString(file.string())));
  const Scene saved = load_scene(file);
  EXPECT_EQ(saved.particle_collision.e, 1.0);
  EXPECT_EQ(saved.particle_collision.mu, 0.0);
  EXPECT_EQ(saved.gas.inflow_velocity_m_s, 7.5);
  EXPECT_EQ(saved.domain.height, 0.4);  // the rest of the scene as it was
  EXPECT_NE(saved.title.find("(changed)"), std::string::npos);
}

TEST(Gui, RecordAMovieOfTheRunningView) {
  MainWindow w;
  w.show();
  ASSERT_TRUE(w.open_preset("riser-section"));
  const fs::path movie = fs::temp_directory_path() / "riserlab_movie.mp4";
  fs::remove(movie);
  w.start_recording(QString::fromStdString(movie.string()));
  w.play();
  // Twenty frames, however long the software renderer takes for them (a second when the
  // machine is free, several under ThreadSanitizer).
  EXPECT_TRUE(process_until([&] { return w.recorded_frames() >= 20; }, 120s)) << w.recorded_frames() << " frames";
  w.pause();
  EXPECT_TRUE(w.stop_recording()) << w.last_error().toStdString();
  ASSERT_TRUE(fs::exists(movie));
  // Every frame drawn while recording is in the movie.
  EXPECT_GE(w.last_movie_frames(), 20);
  EXPECT_EQ(ffprobe_frame_count(movie), w.last_movie_frames());
  EXPECT_FALSE(fs::exists(movie.string() + ".frames"));
}

TEST(Gui, AnErrorIsPrintedAndKeptNotShownInADialog) {
  // This program's windows are not interactive (main): a bad preset fails at once, with the
  // message kept for the test, instead of waiting for someone to close a dialog.
  MainWindow w;
  w.show();
  EXPECT_FALSE(w.open_preset("no-such-preset"));
  EXPECT_NE(w.last_error().indexOf("no preset 'no-such-preset'"), -1) << w.last_error().toStdString();
}

// The riserlab executable with the automation flags, as docs/user-guide.md uses them
// (the display is this program's Xvfb).
struct AppRun {
  int status;
  std::string output;
};
AppRun run_app(const std::string& args) {
  const std::string cmd = std::string(RISERLAB_APP) + " " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (pipe && std::fgets(buf, sizeof buf, pipe)) out += buf;
  const int raw = pipe ? ::pclose(pipe) : -1;
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, out};
}

TEST(Gui, TheAutomationFlagsRunSaveThePictureAndQuit) {
  const fs::path png = fs::temp_directory_path() / "riserlab_automation.png";
  fs::remove(png);
  const AppRun r = run_app("--preset riser-section --run-for 0.05 --size 1200x800 --screenshot " + png.string() + " --quit");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("wrote " + png.string()), std::string::npos) << r.output;
  const auto image = render::read_png(png);
  int dims[3];
  image->GetDimensions(dims);
  EXPECT_EQ(dims[0], 1200);
  EXPECT_EQ(dims[1], 800);
  EXPECT_EQ(r.output.find("below what the window"), std::string::npos) << r.output;
  // The window with its view, controls and plots: far from one flat colour.
  EXPECT_GT(render::non_background_fraction(image), 0.3);
}

TEST(Gui, TheAutomationFlagsReportABadPresetAndExitWithoutADialog) {
  const AppRun r = run_app("--preset no-such-preset --quit");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("riserlab: error: no preset 'no-such-preset'"), std::string::npos) << r.output;
}

TEST(Gui, DragAndWheelMoveAndZoomTheMagnifiedWindow) {
  MainWindow w;
  w.resize(1200, 800);
  w.show();
  ASSERT_TRUE(w.open_preset("riser-non-ideal"));
  process_until([] { return false; }, 300ms);
  QWidget* view = w.centralWidget();
  QSlider* height = w.findChild<QSlider*>();
  QCheckBox* follow = nullptr;
  for (QCheckBox* c : w.findChildren<QCheckBox*>())
    if (c->text() == "follow the densest region") follow = c;
  ASSERT_TRUE(height && follow);
  const int before = height->value();
  // Drag downwards: the window moves up the riser, and stops following the clusters.
  QTest::mousePress(view, Qt::LeftButton, {}, QPoint(200, 200));
  QMouseEvent move(QEvent::MouseMove, QPointF(200, 600), view->mapToGlobal(QPointF(200, 600)), Qt::NoButton,
                   Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(view, &move);
  QTest::mouseRelease(view, Qt::LeftButton, {}, QPoint(200, 600));
  EXPECT_FALSE(follow->isChecked());
  EXPECT_NE(height->value(), before);
  // The wheel zooms: a picture taken before and after differs.
  process_until([] { return false; }, 300ms);
  const QImage a = w.view_image();
  QWheelEvent wheel(QPointF(200, 200), view->mapToGlobal(QPointF(200, 200)), QPoint(), QPoint(0, 360), Qt::NoButton,
                    Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(view, &wheel);
  EXPECT_TRUE(process_until([&] { return w.view_image() != a; }, 30s)) << "the zoomed picture was never drawn";
}

TEST(Gui, ARiserPlotsTheHoldUpAndPressureDropOfItsTimeseries) {
  // The riser's series come from the engine's trace, a point every 0.01 s of simulated
  // time however often the window draws, with the pressure drop across the scene's probes
  // (0.05 and 0.35 m in this preset), as timeseries.csv has them.
  MainWindow w;
  w.show();
  ASSERT_TRUE(w.open_preset("riser-section"));
  EXPECT_TRUE(w.plots()->pressure_drop_name().contains("0.05-0.35 m")) << w.plots()->pressure_drop_name().toStdString();
  w.runner()->set_stop_time(0.05);
  w.play();
  ASSERT_TRUE(process_until([&] { return !w.runner()->status().running && w.runner()->status().steps == 200; }, 60s));
  ASSERT_TRUE(process_until([&] { w.refresh_from_engine(); return w.plots()->series_points() == 6; }, 5s))
      << "one point every 0.01 s from 0 to 0.05 s: " << w.plots()->series_points();
  const Trace trace = w.runner()->trace_since(0, 0);
  ASSERT_FALSE(trace.points.empty());
  EXPECT_EQ(w.plots()->latest_pressure_drop(), trace.points.back().pressure_drop_pa);
  EXPECT_EQ(w.plots()->latest_holdup(), trace.points.back().solids_holdup_kg_m);
  EXPECT_GT(w.plots()->latest_holdup(), 0.0);
}

TEST(Gui, ABouncingBallPlotsItsHeightAndTheEnergyItKeepsAtEachBounce) {
  // Under gravity without a gas the plots show the flights and the energy left to lose,
  // which keeps e^2 = 0.81 of itself at the first bounce (t = 0.143 s; LiveRunner's test
  // explains the tolerance).
  MainWindow w;
  w.show();
  ASSERT_TRUE(w.open_preset("bouncing-ball"));
  EXPECT_EQ(w.plots()->kind(), LivePlots::PlotKind::falling);
  w.runner()->set_stop_time(0.5);
  w.play();
  ASSERT_TRUE(process_until([&] { return !w.runner()->status().running && w.runner()->status().steps == 50000; }, 60s));
  ASSERT_TRUE(process_until([&] { w.refresh_from_engine(); return w.plots()->energy_points().size() == 51; }, 5s))
      << "one point every 0.01 s from 0 to 0.5 s: " << w.plots()->energy_points().size();
  const QList<QPointF> height = w.plots()->height_points(), energy = w.plots()->energy_points();
  EXPECT_NEAR(height.front().y(), 100.0, 1e-9);  // mm: dropped from 10 cm
  EXPECT_LT(height[14].y(), 5.0);                 // t = 0.14 s: about to bounce
  EXPECT_NEAR(energy[14].y() / energy[0].y(), 1.0, 1.2e-3);
  EXPECT_NEAR(energy[15].y() / energy[14].y(), 0.81, 1.2e-3);
}

TEST(Gui, AGranularGasPlotsItsTemperatureAndClustering) {
  // Without a gas the riser's profile and hold-up say nothing: the plots switch to the
  // cooling (Haff) and the counts' dispersion, which rises as clusters form.
  MainWindow w;
  w.show();
  ASSERT_TRUE(w.open_preset("riser-section"));
  QTest::mouseClick(button(w, "Step"), Qt::LeftButton);
  ASSERT_TRUE(process_until([&] { w.refresh_from_engine(); return w.plots()->profile_samples() > 0; }, 10s));
  EXPECT_FALSE(w.plots()->showing_granular_gas());
  ASSERT_TRUE(w.open_preset("granular-gas-clusters"));
  w.runner()->set_stop_time(0.3);
  w.play();
  ASSERT_TRUE(process_until([&] { return !w.runner()->status().running && w.runner()->status().steps == 300; }, 60s));
  ASSERT_TRUE(process_until([&] { w.refresh_from_engine(); return w.plots()->latest_dispersion() > 1.5; }, 5s))
      << "count dispersion at t = 0.3 s: " << w.plots()->latest_dispersion() << " (2.3 in riser run)";
  EXPECT_TRUE(w.plots()->showing_granular_gas());
  EXPECT_EQ(w.plots()->temperature_points(), 31) << "one point every 0.01 s from 0 to 0.3 s, at full speed";
}

TEST(Gui, TheHaffPresetPlotsHaffsLawBesideItsTemperature) {
  // MODEL.md 9: within a few percent up to about 3 t0 (t0 = 61 ms for this preset); the
  // curve starts again from the measured temperature when e changes.
  MainWindow w;
  w.show();
  ASSERT_TRUE(w.open_preset("granular-gas"));
  w.runner()->set_stop_time(0.18);
  w.play();
  ASSERT_TRUE(process_until([&] { return !w.runner()->status().running && w.runner()->status().steps == 180; }, 60s));
  ASSERT_TRUE(process_until([&] { w.refresh_from_engine(); return w.plots()->haff_points() >= 19; }, 5s))
      << "one point every 0.01 s from 0 to 0.18 s: " << w.plots()->haff_points();
  ASSERT_GT(w.plots()->latest_haff(), 0.0);
  EXPECT_NEAR(w.plots()->latest_temperature() / w.plots()->latest_haff(), 1.0, 0.05)
      << "T = " << w.plots()->latest_temperature() << ", Haff " << w.plots()->latest_haff();
  EXPECT_LT(w.plots()->latest_haff(), 0.5 * 0.5) << "it has cooled to below half T0";
  // e = 0.7 from here (1.1 of its t0 by t = 0.28 s): the old curve would end 2.3 times
  // above the gas.
  Simulation::LiveParameters p = w.runner()->status().parameters;
  p.particle.e = 0.7;
  w.set_live(p);
  w.runner()->set_stop_time(0.28);
  w.play();
  ASSERT_TRUE(process_until([&] { return !w.runner()->status().running && w.runner()->status().steps == 280; }, 60s));
  ASSERT_TRUE(process_until([&] { w.refresh_from_engine(); return w.plots()->latest_temperature() < 0.02; }, 5s));
  EXPECT_NEAR(w.plots()->latest_temperature() / w.plots()->latest_haff(), 1.0, 0.1)
      << "T = " << w.plots()->latest_temperature() << ", Haff " << w.plots()->latest_haff();
  // The riser section is no free gas: no Haff curve.
  ASSERT_TRUE(w.open_preset("riser-section"));
  EXPECT_EQ(w.plots()->haff_points(), 0);
}

TEST(Gui, ClosingDuringARunStopsCleanly) {
  auto w = std::make_unique<MainWindow>();
  w->show();
  ASSERT_TRUE(w->open_preset("riser-section"));
  w->play();
  ASSERT_TRUE(process_until([&] { return w->runner()->status().steps > 10; }, 10s));
  ASSERT_TRUE(w->runner()->status().running);
  const auto start = std::chrono::steady_clock::now();
  w->close();
  w.reset();
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);
}

TEST(Gui, TheEventLoopKeepsUpWhileTheEngineRunsFlatOut) {
  MainWindow w;
  w.show();
  ASSERT_TRUE(w.open_preset("riser-section"));
  w.play();
  process_until([] { return false; }, 3s);
  // The worst gap between two view refreshes beyond the 33 ms period, decayed over time.
  // Not a timing assertion on the machine's speed: a stall means the GUI waited for the engine.
  EXPECT_LT(w.worst_stall_ms(), 50.0);  // issue 6: no stall over 50 ms
  RecordProperty("worst_stall_ms", std::to_string(w.worst_stall_ms()));
}

}  // namespace
}  // namespace riser::gui

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  // Nobody can close a dialog here: an error must fail a test with its message, not hang it.
  riser::gui::MainWindow::set_interactive_by_default(false);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
