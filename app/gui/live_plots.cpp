#include "app/gui/live_plots.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "engine/haff.hpp"

#include <QChart>
#include <QChartView>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QValueAxis>
#include <QVBoxLayout>

namespace riser::gui {
namespace {
constexpr int kSeriesPoints = 3000;  // the latest 30 s of the trace's points

QChartView* make_view(QChart* chart) {
  auto* v = new QChartView(chart);
  v->setRenderHint(QPainter::Antialiasing, false);
  v->setMinimumHeight(170);
  chart->legend()->setAlignment(Qt::AlignBottom);
  chart->setMargins(QMargins(2, 2, 2, 2));
  return v;
}

QLineSeries* named_series(const QString& name) {
  auto* series = new QLineSeries;
  series->setName(name);
  return series;
}

QChart* chart_of(const QString& title, std::initializer_list<QLineSeries*> series) {
  auto* chart = new QChart;
  chart->setTitle(title.toHtmlEscaped());  // the title is rich text: "<v>" is no tag
  for (QLineSeries* s : series) chart->addSeries(s);
  return chart;
}

template <class Axis>
Axis* axis_with(const QString& title, const char* label_format) {
  auto* axis = new Axis;
  axis->setTitleText(title);
  if (label_format) axis->setLabelFormat(label_format);
  return axis;
}

// The range from lo to hi widened to round numbers, with ticks at round steps (Qt's nice
// numbers), so that a reader sees 0.1, 0.2, 0.3 and not 0.0797, 0.159, 0.239. Qt aims at
// the axis's tick count and leaves the count it found, so the aim is set anew each time
// (about five steps), or the ticks would thin out with every update.
void set_round_range(QValueAxis* axis, double lo, double hi) {
  axis->setRange(lo, hi);
  axis->setTickCount(6);
  axis->applyNiceNumbers();
}

// Whole decades around lo to hi (both > 0), so that a log axis labels its ends.
void set_decades(QLogValueAxis* axis, double lo, double hi) {
  axis->setRange(std::pow(10.0, std::floor(std::log10(lo))), std::pow(10.0, std::ceil(std::log10(hi * 1.0001))));
}

// Puts the axis on the chart's side `where` and measures the series along it.
void attach(QChart* chart, QAbstractAxis* axis, Qt::Alignment where, std::initializer_list<QLineSeries*> series) {
  chart->addAxis(axis, where);
  for (QLineSeries* s : series) s->attachAxis(axis);
}
// A chart of one series against time: the time along the bottom, the value on the left.
template <class ValueAxis>
QChart* chart_against_time(const QString& title, QLineSeries* series, const char* value_format,
                           QValueAxis*& time_axis, ValueAxis*& value_axis) {
  QChart* chart = chart_of(title, {series});
  time_axis = axis_with<QValueAxis>("t (s)", "%g");
  value_axis = axis_with<ValueAxis>("", value_format);
  attach(chart, time_axis, Qt::AlignBottom, {series});
  attach(chart, value_axis, Qt::AlignLeft, {series});
  return chart;
}
}  // namespace

LivePlots::LivePlots(QWidget* parent) : QWidget(parent) {
  profile_ = named_series("1 - eps");
  profile_chart_ = chart_of("solids fraction across the riser (running mean)", {profile_});
  profile_x_ = axis_with<QValueAxis>("x (mm)", "%g");
  profile_y_ = axis_with<QValueAxis>("", "%.3g");
  attach(profile_chart_, profile_x_, Qt::AlignBottom, {profile_});
  attach(profile_chart_, profile_y_, Qt::AlignLeft, {profile_});

  holdup_ = named_series("hold-up (kg/m)");
  pressure_ = named_series("\u0394p (Pa)");
  series_chart_ = chart_of("hold-up and pressure drop", {holdup_, pressure_});
  time_axis_ = axis_with<QValueAxis>("t (s)", "%g");
  holdup_axis_ = axis_with<QValueAxis>("", "%.3g");
  pressure_axis_ = axis_with<QValueAxis>("", "%.3g");
  attach(series_chart_, time_axis_, Qt::AlignBottom, {holdup_, pressure_});
  attach(series_chart_, holdup_axis_, Qt::AlignLeft, {holdup_});
  attach(series_chart_, pressure_axis_, Qt::AlignRight, {pressure_});
  pressure_axis_->setGridLineVisible(false);  // its round steps are not the hold-up's

  // Without a gas: Haff's law is a straight line on log axes at late times, and the
  // dispersion's rise is the clustering instability.
  temperature_ = named_series("T (m^2/s^2)");
  haff_ = named_series("Haff's law");
  QPen dashed = haff_->pen();
  dashed.setStyle(Qt::DashLine);
  haff_->setPen(dashed);
  temperature_chart_ = chart_of("granular temperature <|v - <v>|^2> / 2", {temperature_, haff_});
  granular_time_ = axis_with<QValueAxis>("t (s)", "%g");
  temperature_axis_ = axis_with<QLogValueAxis>("", "%.0e");
  attach(temperature_chart_, granular_time_, Qt::AlignBottom, {temperature_, haff_});
  attach(temperature_chart_, temperature_axis_, Qt::AlignLeft, {temperature_, haff_});

  dispersion_ = named_series("var(N) / mean(N)  (1: random scatter)");
  dispersion_chart_ = chart_against_time("clustering: count dispersion in cells of 10 d", dispersion_, "%.3g",
                                         dispersion_time_, dispersion_axis_);

  // Under gravity without a gas: a bouncing ball's flights, and its energy, which keeps
  // e^2 of itself at each bounce: equal steps on a log axis.
  height_ = named_series("centre of mass above the floor (mm)");
  height_chart_ = chart_against_time("height", height_, "%.3g", height_time_, height_axis_);
  energy_ = named_series("kinetic + potential above the floor (J)");
  energy_chart_ = chart_against_time("energy left to lose", energy_, "%.0e", energy_time_, energy_axis_);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  profile_view_ = make_view(profile_chart_);
  series_view_ = make_view(series_chart_);
  temperature_view_ = make_view(temperature_chart_);
  dispersion_view_ = make_view(dispersion_chart_);
  height_view_ = make_view(height_chart_);
  energy_view_ = make_view(energy_chart_);
  for (QChartView* v : {profile_view_, series_view_, temperature_view_, dispersion_view_, height_view_, energy_view_})
    layout->addWidget(v, 1);
  // The riser's two until configure() says otherwise: six charts at once would ask the
  // window for more height than a laptop's screen has.
  for (QChartView* v : {temperature_view_, dispersion_view_, height_view_, energy_view_}) v->setVisible(false);
  clear();
}

void LivePlots::configure(PlotKind kind, double diameter_m, double haff_number_density_m2,
                          std::array<double, 2> pressure_probes_m) {
  kind_ = kind;
  diameter_ = diameter_m;
  haff_density_ = haff_number_density_m2;
  pressure_->setName(QString("\u0394p %1-%2 m (Pa)")
                         .arg(pressure_probes_m[0], 0, 'g', 3)
                         .arg(pressure_probes_m[1], 0, 'g', 3));
  profile_view_->setVisible(kind == PlotKind::riser);
  series_view_->setVisible(kind == PlotKind::riser);
  temperature_view_->setVisible(kind == PlotKind::granular_gas);
  dispersion_view_->setVisible(kind == PlotKind::granular_gas);
  height_view_->setVisible(kind == PlotKind::falling);
  energy_view_->setVisible(kind == PlotKind::falling);
  clear_trace();
  trace_run_ = ~0ULL;  // a new runner numbers its runs from the start again
  trace_next_ = 0;
}

int LivePlots::temperature_points() const { return static_cast<int>(temperature_->count()); }
int LivePlots::haff_points() const { return static_cast<int>(haff_->count()); }
double LivePlots::latest_temperature() const {
  return temperature_->count() > 0 ? temperature_->at(temperature_->count() - 1).y() : 0.0;
}
double LivePlots::latest_haff() const { return haff_->count() > 0 ? haff_->at(haff_->count() - 1).y() : 0.0; }
double LivePlots::latest_dispersion() const {
  return dispersion_->count() > 0 ? dispersion_->at(dispersion_->count() - 1).y() : 0.0;
}
int LivePlots::series_points() const { return static_cast<int>(holdup_->count()); }
double LivePlots::latest_holdup() const { return holdup_->count() > 0 ? holdup_->at(holdup_->count() - 1).y() : 0.0; }
double LivePlots::latest_pressure_drop() const {
  return pressure_->count() > 0 ? pressure_->at(pressure_->count() - 1).y() : 0.0;
}
QString LivePlots::pressure_drop_name() const { return pressure_->name(); }
QList<QPointF> LivePlots::energy_points() const { return energy_->points(); }
QList<QPointF> LivePlots::height_points() const { return height_->points(); }

void LivePlots::clear_trace() {
  for (QLineSeries* series : trace_series()) series->clear();
  energy_min_ = energy_max_ = 1.0;
  height_max_ = 1e-12;
  haff_started_ = false;
  temperature_min_ = temperature_max_ = dispersion_max_ = 1.0;
  holdup_max_ = 1e-12;
  pressure_min_ = 0.0;
  pressure_max_ = 1e-12;
}

void LivePlots::add_trace(const Trace& t) {
  if (t.run != trace_run_) clear_trace();  // a reset or a new scene: from its t = 0
  trace_run_ = t.run;
  for (const TracePoint& p : t.points) {
    switch (kind_) {
      case PlotKind::riser: add_riser_point(p); break;
      case PlotKind::granular_gas: add_granular_point(p); break;
      case PlotKind::falling: add_falling_point(p); break;
    }
  }
  trace_next_ = t.first + t.points.size();
  if (t.points.empty()) return;
  for (QLineSeries* series : trace_series())
    if (series->count() > kSeriesPoints) series->removePoints(0, series->count() - kSeriesPoints);
  // The axes once per fetch (up to 3,000 points after a reset), not once per point.
  const double t1 = t.points.back().time_s;
  auto set_time = [&](QLineSeries* first, QValueAxis* axis) {
    const double t0 = first->at(0).x();
    set_round_range(axis, t0, std::max(t1, t0 + 0.1));
  };
  switch (kind_) {
    case PlotKind::riser:
      set_time(holdup_, time_axis_);
      set_round_range(holdup_axis_, 0.0, 1.05 * holdup_max_);
      set_round_range(pressure_axis_, std::min(0.0, pressure_min_), 1.05 * pressure_max_);
      break;
    case PlotKind::granular_gas:
      set_time(dispersion_, granular_time_);
      set_time(dispersion_, dispersion_time_);
      set_decades(temperature_axis_, temperature_min_, temperature_max_);
      set_round_range(dispersion_axis_, 0.0, 1.05 * dispersion_max_);
      break;
    case PlotKind::falling:
      set_time(height_, height_time_);
      set_time(height_, energy_time_);
      set_round_range(height_axis_, 0.0, 1.05 * height_max_);
      set_decades(energy_axis_, energy_min_, energy_max_);
      break;
  }
}

void LivePlots::add_falling_point(const TracePoint& p) {
  height_->append(p.time_s, 1e3 * p.height_m);
  height_max_ = std::max(height_max_, 1e3 * p.height_m);
  const double energy = p.energy_above_floor_j;
  if (energy > 0.0) {  // a log axis has no place for zero
    energy_->append(p.time_s, energy);
    energy_min_ = energy_->count() == 1 ? energy : std::min(energy_min_, energy);
    energy_max_ = energy_->count() == 1 ? energy : std::max(energy_max_, energy);
  }
}

void LivePlots::add_riser_point(const TracePoint& p) {
  holdup_->append(p.time_s, p.solids_holdup_kg_m);
  holdup_max_ = std::max(holdup_max_, p.solids_holdup_kg_m);
  pressure_->append(p.time_s, p.pressure_drop_pa);
  pressure_min_ = std::min(pressure_min_, p.pressure_drop_pa);
  pressure_max_ = std::max(pressure_max_, p.pressure_drop_pa);
}

void LivePlots::add_granular_point(const TracePoint& p) {
  const double temperature = p.temperature_m2_s2;
  // Haff's law holds for smooth disks: with friction (a live mu > 0) it is not drawn.
  const bool smooth = p.particle.mu == 0.0;
  if (haff_density_ > 0.0 && smooth && temperature > 0.0 && (!haff_started_ || p.particle.e != haff_e_)) {
    haff_started_ = true;
    haff_e_ = p.particle.e;
    haff_t1_ = p.time_s;
    haff_temperature1_ = temperature;
    haff_t0_ = haff_time_s(diameter_, haff_density_, haff_e_, temperature);
  }
  if (!smooth) haff_started_ = false;
  if (temperature > 0.0) {  // a log axis has no place for zero
    temperature_->append(p.time_s, temperature);
    temperature_min_ = temperature_->count() == 1 ? temperature : std::min(temperature_min_, temperature);
    temperature_max_ = temperature_->count() == 1 ? temperature : std::max(temperature_max_, temperature);
  }
  if (haff_started_) {
    const double haff = haff_temperature(haff_temperature1_, p.time_s - haff_t1_, haff_t0_);
    haff_->append(p.time_s, haff);
    temperature_min_ = std::min(temperature_min_, haff);  // the theory below a gas that clusters
  }
  dispersion_->append(p.time_s, p.dispersion);
  dispersion_max_ = std::max(dispersion_max_, p.dispersion);
}

void LivePlots::clear() {
  profile_sum_.clear();
  profile_samples_ = 0;
  last_time_ = -1.0;
  profile_->clear();
  time_axis_->setRange(0.0, 1.0);
  clear_trace();
}

void LivePlots::set_profile_height(double y_m) {
  if (y_m == profile_height_) return;
  profile_height_ = y_m;
  profile_sum_.clear();
  profile_samples_ = 0;
  profile_->clear();
  profile_chart_->setTitle(QString("solids fraction at y = %1 m (running mean)").arg(y_m, 0, 'g', 3).toHtmlEscaped());
}

void LivePlots::add(const Snapshot& s) {
  if (kind_ != PlotKind::riser || !s.has_gas || s.time_s <= last_time_) return;
  last_time_ = s.time_s;
  const SnapshotGas& g = s.gas;
  const int j = std::clamp(static_cast<int>(profile_height_ / g.dy), 0, g.ny - 1);
  if (static_cast<int>(profile_sum_.size()) != g.nx) profile_sum_.assign(g.nx, 0.0);
  for (int i = 0; i < g.nx; ++i) profile_sum_[i] += g.solids_fraction[static_cast<std::size_t>(j) * g.nx + i];
  profile_dx_ = g.dx;
  ++profile_samples_;
  redraw_profile();
}

void LivePlots::redraw_profile() {
  QList<QPointF> points;
  double high = 1e-6;
  for (std::size_t i = 0; i < profile_sum_.size(); ++i) {
    const double v = profile_sum_[i] / profile_samples_;
    points.append(QPointF(1e3 * (static_cast<double>(i) + 0.5) * profile_dx_, v));
    high = std::max(high, v);
  }
  profile_->replace(points);
  set_round_range(profile_x_, 0.0, 1e3 * profile_dx_ * static_cast<double>(profile_sum_.size()));
  set_round_range(profile_y_, 0.0, 1.05 * high);
}

}  // namespace riser::gui
