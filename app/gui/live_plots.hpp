#pragma once
// The live plots beside the view (Qt Charts): the running lateral solids-fraction profile
// at the chosen height, and the hold-up and pressure-drop time series, computed from the
// snapshots the view draws.
#include <QWidget>

#include "engine/snapshot.hpp"

class QChart;
class QLineSeries;
class QValueAxis;

namespace riser::gui {

class LivePlots : public QWidget {
  Q_OBJECT
 public:
  explicit LivePlots(QWidget* parent = nullptr);
  // Adds a snapshot (new times only); particle_mass_kg and depth_m give the hold-up.
  void add(const Snapshot& s, double particle_mass_kg, double depth_m);
  void set_profile_height(double y_m);
  void clear();
  int profile_samples() const { return profile_samples_; }

 private:
  void redraw_profile();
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
