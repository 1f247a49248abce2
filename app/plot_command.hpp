#pragma once
// `riser plot`: the paper's figures from run outputs, as PNG through OSMesa (issue 5).
//   riser plot profile RUN... [--height 0.2] --out FILE.png      lateral solids profiles
//   riser plot timeseries RUN... [--left COL] [--right COL] --out FILE.png
//   riser plot profile RUN... --quantity flux_down --out FILE.png  a profile from the particle centres
//   riser plot axial RUN... --out FILE.png                        axial solids profiles
//   riser plot histogram RUN... --out FILE.png                    wall-cluster velocities
//   riser plot snapshot RUN [--index N] --out FILE.png           a particle snapshot (Fig. 1)
//   riser plot table FILE.csv... --x COL --y COL... --out FILE.png  columns of any numeric CSV
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace riser::app {

struct PlotOptions {
  std::string kind;  // profile, timeseries, axial, snapshot, table
  int index = -1;     // snapshot: particles_NNNNN.csv to draw; -1: the last
  std::vector<std::string> runs;  // run directories; for a table, CSV files
  std::vector<std::string> labels;
  std::string out;
  std::string title;
  std::string size = "1000x650";
  double height_m = 0.2;
  std::string quantity = "cells";  // profile: the gas cells' 1 - eps, or a particle profile's column
  // Empty: chosen by the first run (timeseries_chart): a riser's hold-up and pressure drop,
  // a granular gas's temperature and count dispersion.
  std::string left, right;
  bool log_left = false;  // timeseries: the left axis on a log scale (set with the gas's defaults)
  std::string field = "solids_fraction", color = "vertical_velocity";
  double zoom_at = -1.0;  // snapshot: height of the magnified window; < 0: the densest region
  // table: the column along x, the columns drawn against it (one curve each per file), and
  // the axis titles (default: the column names).
  std::string x;
  std::vector<std::string> y;
  std::string x_label, y_label;
  std::string legend = "top-right";  // the legend's corner: top-right, top-left, bottom-left, bottom-right
};

CLI::App* add_plot_command(CLI::App& app, PlotOptions& o);
int run_plot(const PlotOptions& o);

}  // namespace riser::app
