#pragma once
// The live plots beside the view (Qt Charts), computed from the snapshots the view draws:
// with a gas, the running lateral solids-fraction profile at the chosen height and the
// hold-up and pressure-drop time series; without one (a granular gas), the granular
// temperature on a log scale (Haff's law) and the counts' dispersion (clusters).
#include <QWidget>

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
  // Adds a snapshot (new times only); particle_mass_kg and depth_m give the hold-up.
  void add(const Snapshot& s, double particle_mass_kg, double depth_m);
  void set_profile_height(double y_m);
  // A smooth gas in a periodic box without gravity: Haff's law drawn beside the measured
  // temperature, from the first sample and again from each change of e (number density
  // <= 0: none). Kept by clear().
  void set_haff_gas(double diameter_m, double number_density_m2);
  void clear();
  int profile_samples() const { return profile_samples_; }
  // For tests: whether the charts of a gas-less scene show, and their latest points.
  bool showing_granular_gas() const { return granular_; }
  int temperature_points() const;
  double latest_dispersion() const;
  int haff_points() const;
  double latest_temperature() const;
  double latest_haff() const;

 private:
  void redraw_profile();
  void show_granular_gas(bool on);
  void add_granular(const Snapshot& s);
  QChartView *profile_view_, *series_view_, *temperature_view_, *dispersion_view_;
  QChart *temperature_chart_, *dispersion_chart_;
  QLineSeries *temperature_, *dispersion_, *haff_;
  QValueAxis *granular_time_, *dispersion_time_, *dispersion_axis_;
  QLogValueAxis* temperature_axis_;
  bool granular_ = false;
  double temperature_min_ = 1.0, temperature_max_ = 1.0, dispersion_max_ = 1.0;
  // Haff's law: the gas (density <= 0: off) and the segment since the last change of e.
  double haff_diameter_ = 0.0, haff_density_ = 0.0;
  bool haff_started_ = false;
  double haff_e_ = 0.0, haff_t1_ = 0.0, haff_temperature1_ = 0.0, haff_t0_ = 0.0;
  QChart *profile_chart_, *series_chart_;
  QLineSeries *profile_, *holdup_, *pressure_;
  QValueAxis *profile_x_, *profile_y_, *time_axis_, *holdup_axis_, *pressure_axis_;
  std::vector<double> profile_sum_;
  double profile_dx_ = 0.0;
  int profile_samples_ = 0;
  double profile_height_ = 0.2, last_time_ = -1.0, last_series_time_ = -1.0;
  double holdup_max_ = 1e-12, pressure_min_ = 0.0, pressure_max_ = 1e-12;
};

}  // namespace riser::gui
