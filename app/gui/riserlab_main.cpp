// riserlab: the RiserLab desktop app (Qt 6 + VTK).
//   riserlab [--preset NAME | --scene FILE] [--set key=value]... [--run-for SECONDS]
//            [--screenshot OUT.png] [--quit] [--size WxH]
// The automation flags open a scene, run it for a while, save the window's picture and
// exit: for tests and for the screenshots in docs/user-guide.md.
#include <cstdio>

#include <CLI/CLI.hpp>
#include <QApplication>
#include <QTimer>

#include "app/gui/main_window.hpp"
#include "app/size_option.hpp"
#include "engine/version.hpp"

int main(int argc, char** argv) {
  QApplication qt(argc, argv);  // takes Qt's own options (-platform, ...) out of argv
  QApplication::setApplicationName("RiserLab");

  CLI::App cli{"riserlab: the RiserLab desktop app"};
  cli.set_version_flag("--version", std::string("riserlab ") + riser::kVersion);
  std::string preset = "riser-section", scene, screenshot, size = "1400x900";
  std::vector<std::string> overrides;
  double run_for = 0.0;
  bool quit = false;
  auto* preset_opt = cli.add_option("--preset", preset, "Preset to open (a file name in presets/ without .toml)");
  cli.add_option("--scene", scene, "Scene file to open")->check(CLI::ExistingFile)->excludes(preset_opt);
  cli.add_option("--set", overrides, "Override a scene key: --set collision.e=0.9 (repeatable)")->take_all();
  cli.add_option("--run-for", run_for, "Play for this many simulated seconds, then pause")->check(CLI::PositiveNumber);
  cli.add_option("--screenshot", screenshot, "Save the window's picture here when the run pauses");
  cli.add_flag("--quit", quit, "Exit after the screenshot (or after --run-for)");
  cli.add_option("--size", size, "Window size WIDTHxHEIGHT");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : 2;
  }
  const auto window_size = riser::app::parse_size(size, 320, 240);
  if (!window_size) {
    std::fprintf(stderr, "riserlab: error: --size '%s': expected WIDTHxHEIGHT, 320x240 to 8192x8192\n", size.c_str());
    return 2;
  }
  const auto [w, h] = *window_size;

  riser::gui::MainWindow window;
  // With the automation flags nobody is there to close a dialog: errors go to stderr, and
  // a run that stops on one exits with status 1.
  const bool automated = run_for > 0.0 || !screenshot.empty() || quit;
  window.set_interactive(!automated);
  window.resize(w, h);
  window.show();
  if (window.width() != w || window.height() != h)
    std::fprintf(stderr, "riserlab: note: --size %dx%d is below what the window's controls need; it is %dx%d\n", w, h,
                 window.width(), window.height());
  const bool opened = scene.empty() ? window.open_preset(preset, overrides) : window.open_scene(scene, overrides);
  if (!opened) return 2;

  int status = 0;
  auto finish = [&] {
    if (!window.runner()->status().error.empty()) {
      std::fprintf(stderr, "riserlab: error: the run stopped: %s\n", window.runner()->status().error.c_str());
      status = 1;
    }
    if (!screenshot.empty() && !window.save_picture(QString::fromStdString(screenshot))) status = 1;
    if (!screenshot.empty()) std::fprintf(stderr, "riserlab: wrote %s\n", screenshot.c_str());
    if (quit) qt.exit(status);
  };
  if (run_for > 0.0) {
    window.on_stopped = finish;
    window.runner()->set_stop_time(run_for);
    window.play();
  } else if (!screenshot.empty() || quit) {
    // Nothing to run: the first picture, once the view has drawn it.
    QTimer::singleShot(1500, &window, finish);
  }
  const int code = qt.exec();
  return code != 0 ? code : status;
}
