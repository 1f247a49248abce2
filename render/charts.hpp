#pragma once
// Line charts with error bands, drawn with VTK's charts (vtkChartXY), for the paper's
// figures: lateral solids-fraction profiles of several runs on one chart, time series of
// hold-up and pressure drop. Headless or in a window: the caller gives the render window.
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

class vtkImageData;
class vtkRenderWindow;

namespace riser::render {

struct Curve {
  std::string label;
  std::vector<double> x, y;
  std::vector<double> error;  // one standard error per point, drawn as a band; empty: none
};

struct ChartSpec {
  std::string title, x_label, y_label;
  std::vector<Curve> curves;
  // Curves on a second y axis at the right (a time series of another quantity).
  std::string right_label;
  std::vector<Curve> right_curves;
  bool y_from_zero = true;  // the left axis starts at 0 (fractions, masses)
  bool log_y = false;       // the left axis on a log scale instead (a cooling temperature)
  // The legend's corner: where the data leave room.
  enum class Corner { top_right, top_left, bottom_left, bottom_right };
  Corner legend = Corner::top_right;
};

// Draws the chart in `window` and returns its picture; the window is left as it was.
vtkSmartPointer<vtkImageData> chart_image(vtkRenderWindow* window, const ChartSpec& spec);

}  // namespace riser::render
