#pragma once
// riserlab's main window (issue 6): the riser view in the centre, the controls at the right,
// live plots below, and a status bar. The engine runs on its own thread (LiveRunner); this
// window sends it commands and draws its newest snapshot from a timer, never waiting for it.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <QImage>
#include <QMainWindow>

#include "app/gui/preset_library.hpp"
#include "engine/live_runner.hpp"
#include "engine/scene.hpp"
#include "render/riser_view.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPushButton;
class QSlider;
class QTimer;

namespace riser::gui {

class LivePlots;
class ViewThread;
class VtkViewWidget;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Opens a scene (resets the run). `text`/`source`/`overrides` are kept for saving.
  bool open_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
  bool open_preset(const std::string& name, const std::vector<std::string>& overrides = {});

  // For automation and tests.
  LiveRunner* runner() const { return runner_.get(); }
  const LivePlots* plots() const { return plots_; }
  void play();
  void pause();
  // What the timer does: the newest snapshot drawn, the status and the controls updated.
  void refresh_from_engine();
  // Renders the newest snapshot now and saves the window's picture.
  bool save_picture(const QString& file);
  // The VTK view's latest picture alone (deterministic for a given run: the image baseline).
  QImage view_image() const;
  void set_live(const Simulation::LiveParameters& p);
  // Writes the scene with the live parameters as they are now (a new preset); false on error.
  bool save_scene(const QString& file);
  // Records every drawn frame from now on; stop_recording() encodes them into `file`.
  void start_recording(const QString& file);
  bool stop_recording();
  bool recording() const { return recording_dir_.has_value(); }
  // Frames drawn into the recording so far.
  int recorded_frames() const { return recorded_frames_; }
  // The longest time the GUI's event loop went without running, over the last second (ms).
  double worst_stall_ms() const { return worst_stall_ms_; }
  // Called when the run reaches its stop time (automation).
  std::function<void()> on_stopped;
  // Interactive (the default): an error opens a dialog. Not interactive (automation and
  // tests, where nobody can close a dialog): it is printed to stderr and kept.
  void set_interactive(bool interactive) { interactive_ = interactive; }
  // What windows made from now on start as (a test program makes them all not interactive).
  static void set_interactive_by_default(bool interactive) { interactive_by_default_ = interactive; }
  // The latest error shown or printed, empty if none.
  const QString& last_error() const { return last_error_; }
  // Frames in the movie the last stop_recording() wrote (0 if it failed).
  int last_movie_frames() const { return last_movie_frames_; }

 protected:
  void closeEvent(QCloseEvent* e) override;

 private:
  void build_ui();
  QWidget* build_controls();
  void controls_from_parameters(const Simulation::LiveParameters& p);
  Simulation::LiveParameters parameters_from_controls() const;
  void view_options_changed();
  void update_locked_info();
  void save_scene_as();
  void toggle_recording();
  void show_error(const QString& what);

  std::unique_ptr<LiveRunner> runner_;
  Scene scene_;
  std::string scene_text_, scene_source_;
  std::vector<std::string> scene_overrides_;
  std::filesystem::path scene_dir_;

  VtkViewWidget* view_widget_ = nullptr;
  std::unique_ptr<ViewThread> view_thread_;
  render::ViewOptions view_options_;
  void picture_ready();
  LivePlots* plots_ = nullptr;
  QTimer* timer_ = nullptr;
  std::uint64_t drawn_serial_ = 0;
  bool stopped_reported_ = false;
  // Whether the run plays, as last asked for or, once the runner has applied every
  // command, as it reports: the Play/Pause button shows this.
  bool playing_ = false;
  void show_playing(bool playing);

  // Controls.
  QListWidget* preset_list_ = nullptr;
  QLabel* preset_description_ = nullptr;
  std::vector<PresetEntry> presets_;
  QPushButton *play_button_ = nullptr, *step_button_ = nullptr, *reset_button_ = nullptr;
  QComboBox* speed_ = nullptr;
  QDoubleSpinBox *pp_e_ = nullptr, *pp_mu_ = nullptr, *pw_e_ = nullptr, *pw_mu_ = nullptr, *gas_u_ = nullptr;
  QCheckBox *shear_ = nullptr, *magnus_ = nullptr, *torque_ = nullptr;
  QLabel* locked_ = nullptr;
  QComboBox *field_ = nullptr, *color_ = nullptr;
  QCheckBox *arrows_ = nullptr, *follow_ = nullptr;
  QSlider* zoom_height_ = nullptr;
  double zoom_window_m_ = 0.0;  // 0: fit the width
  bool updating_controls_ = false;
  // Status bar.
  QLabel* status_ = nullptr;
  // Recording.
  std::optional<std::filesystem::path> recording_dir_;
  int recorded_frames_ = 0, last_movie_frames_ = 0;
  QString movie_file_;
  inline static bool interactive_by_default_ = true;
  bool interactive_ = interactive_by_default_;
  QString last_error_;
  // Responsiveness.
  std::chrono::steady_clock::time_point last_tick_;
  double worst_stall_ms_ = 0.0;
};

}  // namespace riser::gui
