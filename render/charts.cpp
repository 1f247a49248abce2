#include "render/charts.hpp"

#include "render/image_io.hpp"

#include <algorithm>
#include <limits>

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotArea.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

namespace riser::render {
namespace {

// Tableau's ten colours: distinct, and kind to colour-blind readers.
constexpr unsigned char kPalette[10][3] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},
                                           {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127},
                                           {188, 189, 34},  {23, 190, 207}};

vtkSmartPointer<vtkTable> table_of(const Curve& c) {
  auto table = vtkSmartPointer<vtkTable>::New();
  const char* names[4] = {"x", "y", "low", "high"};
  for (const char* n : names) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(n);
    table->AddColumn(a);
  }
  const auto n = static_cast<vtkIdType>(std::min(c.x.size(), c.y.size()));
  table->SetNumberOfRows(n);
  for (vtkIdType k = 0; k < n; ++k) {
    const double e = k < static_cast<vtkIdType>(c.error.size()) ? c.error[k] : 0.0;
    table->SetValue(k, 0, c.x[k]);
    table->SetValue(k, 1, c.y[k]);
    table->SetValue(k, 2, c.y[k] - e);
    table->SetValue(k, 3, c.y[k] + e);
  }
  return table;
}

void style_axis(vtkAxis* axis, const std::string& title) {
  axis->SetTitle(title);
  axis->GetTitleProperties()->SetFontSize(16);
  axis->GetTitleProperties()->BoldOff();
  axis->GetLabelProperties()->SetFontSize(14);
  axis->SetGridVisible(true);
}

void add_curves(vtkChartXY* chart, const std::vector<Curve>& curves, int corner, int& colour, bool dashed) {
  for (const Curve& c : curves) {
    const unsigned char* rgb = kPalette[colour++ % 10];
    auto table = table_of(c);
    if (!c.error.empty()) {
      // The error band under the line: mean +- one standard error.
      auto* band = vtkPlotArea::SafeDownCast(chart->AddPlot(vtkChart::AREA));
      band->SetInputData(table);
      band->SetInputArray(0, "x");
      band->SetInputArray(1, "low");
      band->SetInputArray(2, "high");
      band->GetBrush()->SetColor(rgb[0], rgb[1], rgb[2], 70);
      band->GetPen()->SetOpacity(0);
      band->SetLegendVisibility(false);
      chart->SetPlotCorner(band, corner);
    }
    vtkPlot* line = chart->AddPlot(vtkChart::LINE);
    line->SetInputData(table, 0, 1);
    line->SetColor(rgb[0], rgb[1], rgb[2], 255);
    line->SetWidth(2.0f);
    if (dashed) line->GetPen()->SetLineType(vtkPen::DASH_LINE);
    line->SetLabel(c.label);
    chart->SetPlotCorner(line, corner);
  }
}

}  // namespace

vtkSmartPointer<vtkImageData> chart_image(vtkRenderWindow* window, const ChartSpec& spec) {
  vtkNew<vtkContextView> view;
  view->SetRenderWindow(window);
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  chart->SetTitle(spec.title);
  chart->GetTitleProperties()->SetFontSize(18);
  chart->SetShowLegend(true);
  using Corner = ChartSpec::Corner;
  const bool left = spec.legend == Corner::top_left || spec.legend == Corner::bottom_left;
  const bool bottom = spec.legend == Corner::bottom_left || spec.legend == Corner::bottom_right;
  chart->GetLegend()->SetHorizontalAlignment(left ? vtkChartLegend::LEFT : vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(bottom ? vtkChartLegend::BOTTOM : vtkChartLegend::TOP);
  chart->GetLegend()->GetLabelProperties()->SetFontSize(14);
  if (spec.log_y) chart->GetAxis(vtkAxis::LEFT)->SetLogScale(true);
  int colour = 0;
  add_curves(chart, spec.curves, 0, colour, false);
  add_curves(chart, spec.right_curves, 1, colour, true);
  style_axis(chart->GetAxis(vtkAxis::BOTTOM), spec.x_label);
  style_axis(chart->GetAxis(vtkAxis::LEFT), spec.y_label);
  if (spec.log_y) {
    // A fixed range from the data: left to choose its own, VTK 9.1's log axis drew its
    // labels but none of the lines.
    double low = std::numeric_limits<double>::infinity(), high = 0.0;
    for (const Curve& c : spec.curves)
      for (double y : c.y)
        if (y > 0.0) low = std::min(low, y), high = std::max(high, y);
    if (high > 0.0) {
      vtkAxis* axis = chart->GetAxis(vtkAxis::LEFT);
      axis->SetBehavior(vtkAxis::FIXED);
      axis->SetUnscaledRange(0.8 * low, 1.25 * high);
    }
  } else if (spec.y_from_zero) {
    double high = 0.0;
    for (const Curve& c : spec.curves)
      for (std::size_t k = 0; k < c.y.size(); ++k)
        high = std::max(high, c.y[k] + (k < c.error.size() ? c.error[k] : 0.0));
    if (high > 0.0) {
      chart->GetAxis(vtkAxis::LEFT)->SetBehavior(vtkAxis::FIXED);
      chart->GetAxis(vtkAxis::LEFT)->SetRange(0.0, 1.1 * high);
    }
  }
  if (!spec.right_curves.empty()) style_axis(chart->GetAxis(vtkAxis::RIGHT), spec.right_label);
  window->Render();
  auto image = capture(window);
  window->RemoveRenderer(view->GetRenderer());
  return image;
}

}  // namespace riser::render
