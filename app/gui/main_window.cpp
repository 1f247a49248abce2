#include "app/gui/main_window.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QImage>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QScrollArea>
#include <QSlider>
#include <QStatusBar>
#include <QTimer>
#include <QVBoxLayout>
#include <fmt/format.h>

#include "app/gui/live_plots.hpp"
#include "app/gui/view_thread.hpp"
#include "app/gui/vtk_view_widget.hpp"
#include "engine/run_recorder.hpp"
#include "engine/scene_loader.hpp"
#include "render/movie.hpp"

namespace riser::gui {
namespace {

constexpr int kRefreshMs = 33;  // the view redraws at up to 30 frames per second

QDoubleSpinBox* spin(double lo, double hi, double step, int decimals) {
  auto* s = new QDoubleSpinBox;
  s->setRange(lo, hi);
  s->setSingleStep(step);
  s->setDecimals(decimals);
  s->setKeyboardTracking(false);  // apply on enter or arrows, not on every keystroke
  return s;
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle("RiserLab");
  build_ui();
  timer_ = new QTimer(this);
  connect(timer_, &QTimer::timeout, this, [this] { refresh_from_engine(); });
  last_tick_ = std::chrono::steady_clock::now();
  timer_->start(kRefreshMs);
}

MainWindow::~MainWindow() {
  timer_->stop();
  runner_.reset();       // stops the engine thread first
  view_thread_.reset();  // then the drawing thread
}

void MainWindow::build_ui() {
  view_widget_ = new VtkViewWidget(this);
  setCentralWidget(view_widget_);
  // Pictures are drawn on their own thread; a finished one is posted back to this thread.
  view_thread_ = std::make_unique<ViewThread>(
      [this] { QMetaObject::invokeMethod(this, [this] { picture_ready(); }, Qt::QueuedConnection); });
  connect(view_widget_, &VtkViewWidget::resized, this, [this] { drawn_serial_ = 0; });
  // Mouse: drag moves the magnified window up and down, the wheel zooms it.
  connect(view_widget_, &VtkViewWidget::dragged, this, [this](double dy) {
    follow_->setChecked(false);
    const double shown = zoom_window_m_ > 0.0 ? zoom_window_m_ : scene_.domain.width * 1.2;
    const double y = view_thread_->zoom_center() + dy * shown;
    zoom_height_->setValue(static_cast<int>(std::lround(1000.0 * y / std::max(scene_.domain.height, 1e-9))));
  });
  connect(view_widget_, &VtkViewWidget::wheel_turned, this, [this](double steps) {
    const double current = zoom_window_m_ > 0.0 ? zoom_window_m_ : scene_.domain.width * 1.2;
    zoom_window_m_ = std::clamp(current * std::pow(0.85, steps), 2.0 * scene_.particles.diameter_m,
                                std::max(scene_.domain.height, scene_.domain.width));
    view_options_changed();
  });

  auto* dock = new QDockWidget("Controls", this);
  dock->setFeatures(QDockWidget::DockWidgetMovable);
  auto* scroll = new QScrollArea;
  scroll->setWidget(build_controls());
  scroll->setWidgetResizable(true);
  scroll->setMinimumWidth(330);
  dock->setWidget(scroll);
  addDockWidget(Qt::RightDockWidgetArea, dock);

  auto* plots_dock = new QDockWidget("Live plots", this);
  plots_dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetClosable);
  plots_ = new LivePlots;
  plots_->setMinimumWidth(340);
  plots_dock->setWidget(plots_);
  addDockWidget(Qt::LeftDockWidgetArea, plots_dock);

  status_ = new QLabel;
  statusBar()->addPermanentWidget(status_, 1);

  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("&Open scene...", QKeySequence::Open, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, "Open scene", QString::fromStdString(scene_dir_.string()),
                                                   "Scenes (*.toml)");
    if (!f.isEmpty()) open_scene(f.toStdString());
  });
  file->addAction("&Save scene as...", QKeySequence::SaveAs, this, [this] { save_scene_as(); });
  file->addSeparator();
  file->addAction("Save &picture...", this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, "Save picture", "riserlab.png", "PNG (*.png)");
    if (!f.isEmpty()) save_picture(f);
  });
  QAction* record = file->addAction("&Record movie", this, [this] { toggle_recording(); });
  record->setCheckable(true);
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, [this] { close(); });
  resize(1400, 900);
}

QWidget* MainWindow::build_controls() {
  auto* panel = new QWidget;
  auto* layout = new QVBoxLayout(panel);

  auto* presets_box = new QGroupBox("Presets");
  auto* pl = new QVBoxLayout(presets_box);
  preset_list_ = new QListWidget;
  preset_list_->setMinimumHeight(140);
  presets_ = list_presets(presets_dir());
  for (const PresetEntry& p : presets_) preset_list_->addItem(QString::fromStdString(p.title));
  preset_description_ = new QLabel;
  preset_description_->setWordWrap(true);
  auto* open_button = new QPushButton("Open preset (resets the run)");
  pl->addWidget(preset_list_);
  pl->addWidget(preset_description_);
  pl->addWidget(open_button);
  connect(preset_list_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row < 0 || row >= static_cast<int>(presets_.size())) return;
    const PresetEntry& p = presets_[row];
    preset_description_->setText(QString::fromStdString(p.error.empty() ? p.description : p.error));
  });
  auto open_selected = [this] {
    const int row = preset_list_->currentRow();
    if (row >= 0 && row < static_cast<int>(presets_.size())) open_scene(presets_[row].file);
  };
  connect(open_button, &QPushButton::clicked, this, open_selected);
  connect(preset_list_, &QListWidget::itemDoubleClicked, this, open_selected);
  layout->addWidget(presets_box);

  auto* run_box = new QGroupBox("Run");
  auto* rl = new QHBoxLayout(run_box);
  play_button_ = new QPushButton("Play");
  step_button_ = new QPushButton("Step");
  reset_button_ = new QPushButton("Reset");
  speed_ = new QComboBox;
  speed_->addItem("full speed", 0.0);
  speed_->addItem("real time", 1.0);
  speed_->addItem("1/10 real time", 0.1);
  speed_->addItem("1/100 real time", 0.01);
  rl->addWidget(play_button_);
  rl->addWidget(step_button_);
  rl->addWidget(reset_button_);
  rl->addWidget(speed_);
  connect(play_button_, &QPushButton::clicked, this, [this] {
    if (playing_) pause(); else play();
  });
  // Step and Reset leave the run paused, and the button says so at once.
  connect(step_button_, &QPushButton::clicked, this, [this] {
    if (!runner_) return;
    runner_->step_once();
    show_playing(false);
  });
  connect(reset_button_, &QPushButton::clicked, this, [this] {
    if (!runner_) return;
    runner_->reset();
    show_playing(false);
    plots_->clear();
    stopped_reported_ = false;
  });
  connect(speed_, &QComboBox::currentIndexChanged, this, [this](int) {
    if (runner_) runner_->set_speed_limit(speed_->currentData().toDouble());
  });
  layout->addWidget(run_box);

  auto* collisions = new QGroupBox("Collisions (live)");
  auto* cl = new QFormLayout(collisions);
  pp_e_ = spin(0.0, 1.0, 0.01, 3);
  pp_mu_ = spin(0.0, 2.0, 0.01, 3);
  pw_e_ = spin(0.0, 1.0, 0.01, 3);
  pw_mu_ = spin(0.0, 2.0, 0.01, 3);
  cl->addRow("particle-particle e", pp_e_);
  cl->addRow("particle-particle mu", pp_mu_);
  cl->addRow("particle-wall e", pw_e_);
  cl->addRow("particle-wall mu", pw_mu_);
  layout->addWidget(collisions);

  auto* gas = new QGroupBox("Gas (live)");
  auto* gl = new QFormLayout(gas);
  gas_u_ = spin(0.0, 30.0, 0.25, 2);
  gas_u_->setSuffix(" m/s");
  shear_ = new QCheckBox("shear lift (Saffman)");
  magnus_ = new QCheckBox("Magnus lift");
  torque_ = new QCheckBox("fluid torque");
  gl->addRow("superficial velocity", gas_u_);
  gl->addRow(shear_);
  gl->addRow(magnus_);
  gl->addRow(torque_);
  layout->addWidget(gas);
  for (QDoubleSpinBox* s : {pp_e_, pp_mu_, pw_e_, pw_mu_, gas_u_})
    connect(s, &QDoubleSpinBox::valueChanged, this, [this](double) {
      if (!updating_controls_ && runner_) runner_->set_parameters(parameters_from_controls());
    });
  for (QCheckBox* c : {shear_, magnus_, torque_})
    connect(c, &QCheckBox::toggled, this, [this](bool) {
      if (!updating_controls_ && runner_) runner_->set_parameters(parameters_from_controls());
    });

  auto* locked_box = new QGroupBox("Fixed for this run");
  auto* ll = new QVBoxLayout(locked_box);
  locked_ = new QLabel;
  locked_->setWordWrap(true);
  locked_->setEnabled(false);  // greyed: these need a new scene
  ll->addWidget(locked_);
  layout->addWidget(locked_box);

  auto* view_box = new QGroupBox("View");
  auto* vl = new QFormLayout(view_box);
  field_ = new QComboBox;
  for (const std::string& f : render::field_list()) field_->addItem(QString::fromStdString(f));
  field_->setCurrentText("solids_fraction");  // as riser render draws by default
  color_ = new QComboBox;
  for (const std::string& c : render::particle_color_list()) color_->addItem(QString::fromStdString(c));
  arrows_ = new QCheckBox("gas velocity arrows");
  follow_ = new QCheckBox("follow the densest region");
  follow_->setChecked(true);
  zoom_height_ = new QSlider(Qt::Horizontal);
  zoom_height_->setRange(0, 1000);
  zoom_height_->setValue(100);
  vl->addRow("field", field_);
  vl->addRow("particles by", color_);
  vl->addRow(arrows_);
  vl->addRow(follow_);
  vl->addRow("window height", zoom_height_);
  connect(field_, &QComboBox::currentIndexChanged, this, [this](int) { view_options_changed(); });
  connect(color_, &QComboBox::currentIndexChanged, this, [this](int) { view_options_changed(); });
  connect(arrows_, &QCheckBox::toggled, this, [this](bool) { view_options_changed(); });
  connect(follow_, &QCheckBox::toggled, this, [this](bool) { view_options_changed(); });
  connect(zoom_height_, &QSlider::valueChanged, this, [this](int) {
    follow_->setChecked(false);
    view_options_changed();
  });
  layout->addWidget(view_box);
  layout->addStretch(1);
  return panel;
}

bool MainWindow::open_preset(const std::string& name, const std::vector<std::string>& overrides) {
  const auto it = std::find_if(presets_.begin(), presets_.end(), [&](const PresetEntry& p) { return p.name == name; });
  if (it == presets_.end()) {
    std::string names;
    for (const PresetEntry& p : presets_) names += (names.empty() ? "" : ", ") + p.name;
    show_error(QString::fromStdString(fmt::format("no preset '{}' in {}; there are: {}", name,
                                                  presets_dir().string(), names)));
    return false;
  }
  preset_list_->setCurrentRow(static_cast<int>(it - presets_.begin()));
  return open_scene(it->file, overrides);
}

bool MainWindow::open_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  try {
    const std::string text = read_file(file);
    Scene scene = parse_scene(text, file.string(), file.parent_path(), overrides);
    auto runner = std::make_unique<LiveRunner>(scene);
    runner_ = std::move(runner);  // the old engine stops here
    scene_ = std::move(scene);
    scene_text_ = text;
    scene_source_ = file.string();
    scene_overrides_ = overrides;
    scene_dir_ = file.parent_path();
  } catch (const SceneError& e) {
    QString msg;
    for (const auto& p : e.problems()) msg += QString::fromStdString(p) + "\n";
    show_error(msg);
    return false;
  } catch (const std::exception& e) {
    show_error(QString::fromStdString(fmt::format("{}: {}", file.string(), e.what())));
    return false;
  }
  setWindowTitle(QString::fromStdString("RiserLab - " + scene_.title));
  runner_->set_speed_limit(speed_->currentData().toDouble());
  controls_from_parameters(runner_->status().parameters);
  update_locked_info();
  // A gas-less scene of many particles cools far below the riser's colour range (half the
  // inlet velocity, at least 0.5 m/s), so its default colouring is the speed over the rms
  // speed; a choice other than the two defaults is the user's and stays.
  const bool granular = !scene_.gas.enabled && runner_->status().particles > 1;
  if (color_->currentText() == (granular ? "vertical_velocity" : "relative_speed"))
    color_->setCurrentText(granular ? "relative_speed" : "vertical_velocity");
  plots_->clear();
  plots_->set_profile_height(scene_.statistics.profile_heights_m.empty() ? 0.1 * scene_.domain.height
                                                                         : scene_.statistics.profile_heights_m.front());
  using PlotKind = LivePlots::PlotKind;
  const PlotKind kind =
      scene_.gas.enabled ? PlotKind::riser : scene_.has_gravity() ? PlotKind::falling : PlotKind::granular_gas;
  // Haff's law (MODEL.md 9) where it applies: a free gas in a periodic box.
  const bool periodic_box =
      kind == PlotKind::granular_gas && scene_.domain.periodic_x() && scene_.domain.periodic_y();
  const double particles = static_cast<double>(runner_->status().particles);
  plots_->configure(kind, scene_.particles.diameter_m,
                    periodic_box && particles > 1 ? particles / scene_.domain.area() : 0.0, pressure_probes(scene_));
  drawn_serial_ = 0;
  stopped_reported_ = false;
  show_playing(false);
  return true;
}

void MainWindow::play() {
  if (!runner_) return;
  runner_->play();
  show_playing(true);
}

void MainWindow::pause() {
  if (!runner_) return;
  runner_->pause();
  show_playing(false);
}

void MainWindow::show_playing(bool playing) {
  playing_ = playing;
  play_button_->setText(playing ? "Pause" : "Play");
}

void MainWindow::set_live(const Simulation::LiveParameters& p) {
  controls_from_parameters(p);
  if (runner_) runner_->set_parameters(p);
}

void MainWindow::controls_from_parameters(const Simulation::LiveParameters& p) {
  updating_controls_ = true;
  pp_e_->setValue(p.particle.e);
  pp_mu_->setValue(p.particle.mu);
  pw_e_->setValue(p.wall.e);
  pw_mu_->setValue(p.wall.mu);
  gas_u_->setValue(p.gas_velocity_m_s);
  shear_->setChecked(p.shear_lift);
  magnus_->setChecked(p.magnus_lift);
  torque_->setChecked(p.fluid_torque);
  const bool gas = scene_.gas.enabled;
  for (QWidget* w : std::initializer_list<QWidget*>{gas_u_, shear_, magnus_, torque_}) w->setEnabled(gas);
  updating_controls_ = false;
}

Simulation::LiveParameters MainWindow::parameters_from_controls() const {
  Simulation::LiveParameters p = runner_ ? runner_->status().parameters : Simulation::LiveParameters{};
  p.particle.e = pp_e_->value();
  p.particle.mu = pp_mu_->value();
  p.wall.e = pw_e_->value();
  p.wall.mu = pw_mu_->value();
  p.gas_velocity_m_s = gas_u_->value();
  p.shear_lift = shear_->isChecked();
  p.magnus_lift = magnus_->isChecked();
  p.fluid_torque = torque_->isChecked();
  return p;
}

void MainWindow::update_locked_info() {
  const Scene& s = scene_;
  std::string t = fmt::format("domain {:g} x {:g} m\nparticles d = {:g} mm, {:g} kg/m^3\n", s.domain.width,
                              s.domain.height, 1e3 * s.particles.diameter_m, s.particles.density_kg_m3);
  if (s.gas.enabled) t += fmt::format("gas grid {} x {}\n", s.gas.cells_x, s.gas.cells_y);
  t += fmt::format("dt = {:g} s\nTo change these, edit the scene file and open it.", s.dt_s);
  locked_->setText(QString::fromStdString(t));
}

void MainWindow::view_options_changed() {
  render::ViewOptions o;
  o.field = *render::field_from_name(field_->currentText().toStdString());
  o.color = *render::particle_color_from_name(color_->currentText().toStdString());
  o.arrows = arrows_->isChecked();
  o.zoom_height_m = zoom_window_m_;
  if (!follow_->isChecked()) o.zoom_center = scene_.domain.height * zoom_height_->value() / 1000.0;
  view_options_ = o;
  drawn_serial_ = 0;  // redraw with the new options
}

void MainWindow::refresh_from_engine() {
  const auto now = std::chrono::steady_clock::now();
  const double gap = std::chrono::duration<double, std::milli>(now - last_tick_).count() - kRefreshMs;
  last_tick_ = now;
  worst_stall_ms_ = std::max(worst_stall_ms_ * 0.97, gap);
  if (!runner_) return;
  const RunnerStatus st = runner_->status();
  // Until the runner has applied every command, its `running` can be the old state: a
  // Play on its way would show "Play" and "(paused)" again for a tick.
  if (!st.commands_pending) show_playing(st.running);
  status_->setText(QString::fromStdString(
      fmt::format("t = {:.3f} s   {:.3g} sim-s/s   {} particles   last step {:.2f} ms{}{}", st.time_s, st.rate,
                  st.particles, st.last_step_ms, playing_ ? "" : "   (paused)",
                  st.error.empty() ? "" : "   STOPPED: " + st.error)));
  // The time series' points, sampled by the engine (every 0.01 s of simulated time, however
  // often this runs); the engine samples before it publishes the step's snapshot.
  plots_->add_trace(runner_->trace_since(plots_->trace_run(), plots_->trace_next()));
  if (!st.commands_pending && !st.running && !stopped_reported_ && st.steps > 0 && on_stopped &&
      st.snapshot_serial == drawn_serial_) {
    stopped_reported_ = true;
    on_stopped();
    return;
  }
  if (st.snapshot_serial == drawn_serial_) return;
  const auto snapshot = runner_->latest();
  drawn_serial_ = st.snapshot_serial;
  view_thread_->request(snapshot, view_options_, view_widget_->width(), view_widget_->height());
  plots_->add(*snapshot);
}

void MainWindow::picture_ready() {
  view_widget_->set_image(view_thread_->image());
  if (recording_dir_) {
    view_widget_->image().save(
        QString::fromStdString((*recording_dir_ / render::frame_name(recorded_frames_++)).string()));
  }
}

bool MainWindow::save_picture(const QString& file) {
  if (runner_) {
    // The newest state, drawn now.
    view_thread_->request(runner_->latest(), view_options_, view_widget_->width(), view_widget_->height());
    view_thread_->wait_idle();
    view_widget_->set_image(view_thread_->image());
  }
  const QImage image = grab().toImage();
  if (!image.save(file)) {
    show_error("cannot write " + file);
    return false;
  }
  return true;
}

QImage MainWindow::view_image() const { return view_widget_->image(); }

void MainWindow::save_scene_as() {
  const QString f = QFileDialog::getSaveFileName(this, "Save scene as a preset", "my-preset.toml", "Scenes (*.toml)");
  if (!f.isEmpty()) save_scene(f);
}

bool MainWindow::save_scene(const QString& file) {
  if (!runner_) return false;
  const Simulation::LiveParameters p = runner_->status().parameters;
  std::vector<std::string> o = scene_overrides_;
  auto add = [&](const std::string& k, const std::string& v) { o.push_back(k + "=" + v); };
  add("collision.e", fmt::format("{}", p.particle.e));
  add("collision.mu", fmt::format("{}", p.particle.mu));
  add("collision.wall.e", fmt::format("{}", p.wall.e));
  add("collision.wall.mu", fmt::format("{}", p.wall.mu));
  if (scene_.gas.enabled) {
    add("gas.inflow_velocity", fmt::format("{}", p.gas_velocity_m_s));
    add("forces.shear_lift", p.shear_lift ? "true" : "false");
    add("forces.magnus_lift", p.magnus_lift ? "true" : "false");
    add("forces.fluid_torque", p.fluid_torque ? "true" : "false");
  }
  if (!(p == Simulation::LiveParameters{scene_.particle_collision, scene_.wall_collision,
                                        scene_.gas.inflow_velocity_m_s, scene_.forces.shear_lift,
                                        scene_.forces.magnus_lift, scene_.forces.fluid_torque}))
    add("title", fmt::format("\"{} (changed)\"", scene_.title));
  try {
    const std::string text = scene_text_with_overrides(scene_text_, scene_source_, scene_dir_, o);
    std::ofstream out(file.toStdString());
    out << text;
    if (!out) throw std::runtime_error("cannot write " + file.toStdString());
    statusBar()->showMessage("scene saved: " + file, 5000);
    return true;
  } catch (const SceneError& e) {
    show_error(QString::fromStdString(e.problems().empty() ? "cannot save" : e.problems().front()));
  } catch (const std::exception& e) {
    show_error(e.what());
  }
  return false;
}

void MainWindow::toggle_recording() {
  if (recording_dir_) {
    stop_recording();
    return;
  }
  const QString f = QFileDialog::getSaveFileName(this, "Record movie to", "riserlab.mp4", "MP4 (*.mp4)");
  if (!f.isEmpty()) start_recording(f);
}

void MainWindow::start_recording(const QString& file) {
  movie_file_ = file;
  recording_dir_ = std::filesystem::path(file.toStdString() + ".frames");
  std::error_code ec;
  std::filesystem::remove_all(*recording_dir_, ec);
  std::filesystem::create_directories(*recording_dir_, ec);
  recorded_frames_ = 0;
  statusBar()->showMessage("recording to " + file, 3000);
}

bool MainWindow::stop_recording() {
  if (!recording_dir_) return false;
  bool ok = false;
  try {
    if (recorded_frames_ == 0) throw std::runtime_error("no frames were drawn while recording");
    last_movie_frames_ = 0;
    render::encode_movie(*recording_dir_, 1000.0 / kRefreshMs, movie_file_.toStdString());
    last_movie_frames_ = recorded_frames_;
    std::filesystem::remove_all(*recording_dir_);
    statusBar()->showMessage("movie saved: " + movie_file_, 5000);
    ok = true;
  } catch (const std::exception& e) {
    show_error(e.what());
  }
  recording_dir_.reset();
  return ok;
}

void MainWindow::show_error(const QString& what) {
  last_error_ = what;
  if (!interactive_ || QApplication::platformName() == "offscreen" || !isVisible()) {
    std::fprintf(stderr, "riserlab: error: %s\n", what.toStdString().c_str());
    return;
  }
  QMessageBox::warning(this, "RiserLab", what);
}

void MainWindow::closeEvent(QCloseEvent* e) {
  timer_->stop();
  runner_.reset();  // the engine stops at its next step boundary
  e->accept();
}

}  // namespace riser::gui
