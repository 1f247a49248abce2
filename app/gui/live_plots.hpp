#pragma once
// The live plots beside the view (Qt Charts). The time series come from the engine's trace
// (LiveRunner), a point every 0.01 s of simulated time however often the window draws:
// with a gas the hold-up and the pressure drop across the scene's probes, the numbers of
// timeseries.csv; without one (a granular gas) the granular temperature on a log scale,
// with Haff's law, and the counts' dispersion (clusters). The running lateral
// solids-fraction profile at the chosen height comes from the snapshots the view draws.
// Without a gas but under gravity (a bouncing ball, a settling bed): the centre of mass's
// height and the energy left to lose, on a log scale.
#include <array>

#include <QList>
#include <QPointF>
#include <QWidget>

#include "engine/live_runner.hpp"
#include "engine/snapshot.hpp"

class QChart;
class QChartView;
class QLineSeries;
class QLogValueAxis;
class QValueAxis;

namespace riser::gui {

class LivePlots : public QWidget {
  Q_OBJECT
 public:
  explicit LivePlots(QWidget* parent = nullptr);
  // Adds a snapshot to the running profile (new times only; with gas).
  void add(const Snapshot& s);
  void set_profile_height(double y_m);
  // Which charts a scene gets (the kind_of its scene). In a periodic box without gravity
  // (haff_number_density_m2 > 0) Haff's law is drawn beside a granular gas's measured
  // temperature, from the first point and again from each change of e. A riser's pressure
  // drop is read between the heights pressure_probes_m (the scene's). Kept by clear().
  enum class PlotKind {
    riser,         // with gas: the profile, hold-up and pressure drop
    granular_gas,  // no gas, no gravity: temperature (Haff) and dispersion (clusters)
    falling,       // no gas, under gravity: height and energy left (a bouncing ball, a bed)
  };
  void configure(PlotKind kind, double diameter_m, double haff_number_density_m2,
                 std::array<double, 2> pressure_probes_m);
  PlotKind kind() const { return kind_; }
  // The trace's new points; trace_run() and trace_next() say what to ask for.
  void add_trace(const Trace& t);
  std::uint64_t trace_run() const { return trace_run_; }
  std::size_t trace_next() const { return trace_next_; }
  void clear();
  int profile_samples() const { return profile_samples_; }
  // For tests: whether the charts of a gas-less scene show, and their latest points.
  bool showing_granular_gas() const { return kind_ == PlotKind::granular_gas; }
  QList<QPointF> energy_points() const;
  QList<QPointF> height_points() const;  // mm
  int series_points() const;  // the riser's hold-up (and pressure drop) points
  double latest_holdup() const;
  double latest_pressure_drop() const;
  QString pressure_drop_name() const;
  int temperature_points() const;
  double latest_dispersion() const;
  int haff_points() const;
  double latest_temperature() const;
  double latest_haff() const;

 private:
  void redraw_profile();
  void clear_trace();  // the series the trace feeds, from a new run's start
  void add_granular_point(const TracePoint& p);
  void add_falling_point(const TracePoint& p);
  std::array<QLineSeries*, 7> trace_series() const {
    return {temperature_, dispersion_, haff_, holdup_, pressure_, height_, energy_};
  }
  void add_riser_point(const TracePoint& p);
  std::uint64_t trace_run_ = ~0ULL;  // none yet
  std::size_t trace_next_ = 0;
  QChartView *profile_view_, *series_view_, *temperature_view_, *dispersion_view_;
  QChart *temperature_chart_, *dispersion_chart_;
  QLineSeries *temperature_, *dispersion_, *haff_;
  QValueAxis *granular_time_, *dispersion_time_, *dispersion_axis_;
  QLogValueAxis* temperature_axis_;
  PlotKind kind_ = PlotKind::riser;
  QChartView *height_view_, *energy_view_;
  QChart *height_chart_, *energy_chart_;
  QLineSeries *height_, *energy_;
  QValueAxis *height_time_, *height_axis_, *energy_time_;
  QLogValueAxis* energy_axis_;
  double height_max_ = 1e-12, energy_min_ = 1.0, energy_max_ = 1.0;
  double temperature_min_ = 1.0, temperature_max_ = 1.0, dispersion_max_ = 1.0;
  // Haff's law: the gas (density <= 0: off) and the segment since the last change of e.
  double diameter_ = 0.0, haff_density_ = 0.0;
  bool haff_started_ = false;
  double haff_e_ = 0.0, haff_t1_ = 0.0, haff_temperature1_ = 0.0, haff_t0_ = 0.0;
  QChart *profile_chart_, *series_chart_;
  QLineSeries *profile_, *holdup_, *pressure_;
  QValueAxis *profile_x_, *profile_y_, *time_axis_, *holdup_axis_, *pressure_axis_;
  std::vector<double> profile_sum_;
  double profile_dx_ = 0.0;
  int profile_samples_ = 0;
  double profile_height_ = 0.2, last_time_ = -1.0;
  double holdup_max_ = 1e-12, pressure_min_ = 0.0, pressure_max_ = 1e-12;
};

}  // namespace riser::gui
