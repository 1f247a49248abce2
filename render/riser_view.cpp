#include "render/riser_view.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>
#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkCoordinate.h>
#include <vtkDataSetMapper.h>
#include <vtkFloatArray.h>
#include <vtkGlyph3DMapper.h>
#include <vtkGlyphSource2D.h>
#include <vtkImageActor.h>
#include <vtkImageData.h>
#include <vtkImageMapper3D.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointGaussianMapper.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include "render/color_maps.hpp"

namespace riser::render {
namespace {

// A flat disk of the splat's radius: VTK's splat offsets are in units of the scale.
constexpr const char* kDiskShader =
    "//VTK::Color::Impl\n"
    "float dist2 = dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy);\n"
    "if (dist2 > 1.0) { discard; }\n";

constexpr double kBackground[3] = {0.11, 0.12, 0.14};
constexpr double kPanelWidthPx = 250.0;
constexpr double kMarginPx = 8.0;
// Domains taller than this (height / width) get the strip and the magnified window.
constexpr double kTallAspect = 3.0;

ColorMap map_for(ParticleColor c) { return is_diverging(c) ? ColorMap::cool_warm : ColorMap::viridis; }
ColorMap map_for(FieldKind f) {
  if (f == FieldKind::solids_fraction) return ColorMap::solids_on_white;
  return is_diverging(f) ? ColorMap::cool_warm : ColorMap::viridis;
}

void parallel_camera(vtkRenderer* r, double cx, double cy, double half_height) {
  vtkCamera* cam = r->GetActiveCamera();
  cam->ParallelProjectionOn();
  cam->SetFocalPoint(cx, cy, 0.0);
  cam->SetPosition(cx, cy, 1.0);
  cam->SetViewUp(0.0, 1.0, 0.0);
  cam->SetParallelScale(half_height);
  cam->SetClippingRange(0.5, 1.5);
}

void style_bar(vtkScalarBarActor* bar) {
  bar->SetOrientationToHorizontal();
  bar->SetNumberOfLabels(5);
  bar->SetLabelFormat("%-#.3g");
  bar->SetBarRatio(0.35);
  bar->SetTextPositionToPrecedeScalarBar();
  bar->UnconstrainedFontSizeOn();
  for (vtkTextProperty* t : {bar->GetLabelTextProperty(), bar->GetTitleTextProperty()}) {
    t->SetColor(0.92, 0.92, 0.92);
    t->ShadowOff();
    t->ItalicOff();
    t->BoldOff();
    t->SetFontSize(13);
  }
  bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
}

}  // namespace

// A colour map kept while its map and range stay the same: a new lookup table makes VTK
// rebuild colour textures and the scalar bar's labels, which costs more than the frame.
struct CachedMap {
  vtkSmartPointer<vtkColorTransferFunction> lut;
  ColorMap map = ColorMap::viridis;
  Range range{0.0, 0.0};
  bool get(ColorMap m, Range r) {
    if (lut && m == map && r.low == range.low && r.high == range.high) return false;
    lut = make_color_map(m, r.low, r.high);
    map = m;
    range = r;
    return true;
  }
};

struct RiserView::Impl {
  vtkRenderWindow* window;
  ViewOptions options;
  double zoom_center = 0.0, zoom_y0 = 0.0, zoom_y1 = 0.0;
  CachedMap particle_map, field_map;
  std::string last_text;

  // The backdrop clears the whole window first: the margins between the viewports
  // would otherwise keep an older frame's pixels after a resize.
  vtkNew<vtkRenderer> backdrop, strip, zoom, panel;
  // Particles: all of them for the strip (which enlarges sub-pixel disks), and only those
  // inside the magnified window for it (a twentieth of a riser's).
  struct ParticleCloud {
    vtkNew<vtkPolyData> data;
    vtkNew<vtkPoints> points;
    vtkNew<vtkFloatArray> radius, value;
  };
  ParticleCloud zoom_cloud;
  vtkNew<vtkPointGaussianMapper> zoom_particle_mapper;
  vtkNew<vtkActor> zoom_particles;
  // In the strip a particle is far smaller than a pixel: the particles are binned into an
  // image at the strip's pixel size, each occupied pixel coloured by its particles' mean
  // value. Its cost does not grow with the number of particles the way splats do.
  vtkNew<vtkImageData> strip_pixels;
  vtkNew<vtkImageActor> strip_particles;
  int strip_px_w = 1, strip_px_h = 1;
  // The gas field as cells of an image.
  vtkNew<vtkImageData> field;
  vtkNew<vtkFloatArray> field_value;
  vtkNew<vtkDataSetMapper> field_mapper;
  vtkNew<vtkActor> zoom_field, strip_field;
  // The domain (white when no field is shown) and its outline; the magnified region.
  vtkNew<vtkPolyData> domain_quad, domain_outline, marker;
  vtkNew<vtkPolyDataMapper> domain_quad_mapper, domain_outline_mapper, marker_mapper;
  vtkNew<vtkActor> zoom_domain, strip_domain, zoom_outline, strip_outline, marker_actor;
  // Gas velocity arrows.
  vtkNew<vtkPolyData> arrows;
  vtkNew<vtkGlyphSource2D> arrow_shape;
  vtkNew<vtkGlyph3DMapper> arrow_mapper;
  vtkNew<vtkActor> arrow_actor;
  // Overlay and legends.
  vtkNew<vtkTextActor> text;
  vtkNew<vtkScalarBarActor> particle_bar, field_bar;

  explicit Impl(vtkRenderWindow* w) : window(w) {
    for (vtkRenderer* r : {backdrop.Get(), strip.Get(), zoom.Get(), panel.Get()}) {
      r->SetBackground(kBackground[0], kBackground[1], kBackground[2]);
      r->InteractiveOff();
      window->AddRenderer(r);
    }
    for (ParticleCloud* c : {&zoom_cloud}) {
      c->radius->SetName("radius");
      c->value->SetName("value");
      c->points->SetDataTypeToFloat();
      c->data->SetPoints(c->points);
      c->data->GetPointData()->AddArray(c->radius);
      c->data->GetPointData()->SetScalars(c->value);
    }
    zoom_particle_mapper->SetInputData(zoom_cloud.data);
    for (vtkPointGaussianMapper* m : {zoom_particle_mapper.Get()}) {
      m->SetScaleArray("radius");
      m->SetSplatShaderCode(kDiskShader);
      m->SetTriangleScale(1.0f);
      m->EmissiveOff();
      m->SetScalarModeToUsePointData();
      m->ScalarVisibilityOn();
    }
    zoom_particles->SetMapper(zoom_particle_mapper);
    strip_particles->GetMapper()->SetInputData(strip_pixels);
    strip_particles->InterpolateOff();

    field_value->SetName("field");
    field->GetCellData()->SetScalars(field_value);
    field_mapper->SetInputData(field);
    field_mapper->SetScalarModeToUseCellData();
    zoom_field->SetMapper(field_mapper);
    strip_field->SetMapper(field_mapper);

    domain_quad_mapper->SetInputData(domain_quad);
    domain_outline_mapper->SetInputData(domain_outline);
    marker_mapper->SetInputData(marker);
    for (vtkActor* a : {zoom_domain.Get(), strip_domain.Get()}) {
      a->SetMapper(domain_quad_mapper);
      a->GetProperty()->SetColor(1.0, 1.0, 1.0);
      a->GetProperty()->LightingOff();
    }
    for (vtkActor* a : {zoom_outline.Get(), strip_outline.Get()}) {
      a->SetMapper(domain_outline_mapper);
      a->GetProperty()->SetColor(0.55, 0.58, 0.62);
      a->GetProperty()->LightingOff();
    }
    marker_actor->SetMapper(marker_mapper);
    marker_actor->GetProperty()->SetColor(1.0, 0.72, 0.1);
    marker_actor->GetProperty()->SetLineWidth(2.0f);
    marker_actor->GetProperty()->LightingOff();

    arrow_shape->SetGlyphTypeToArrow();
    arrow_shape->FilledOff();
    arrow_shape->SetCenter(0.5, 0.0, 0.0);  // the arrow starts at its cell centre
    arrow_mapper->SetInputData(arrows);
    arrow_mapper->SetSourceConnection(arrow_shape->GetOutputPort());
    arrow_mapper->SetOrientationArray("velocity");
    arrow_mapper->SetScaleArray("velocity");
    arrow_mapper->SetScaleModeToScaleByMagnitude();
    arrow_mapper->ScalarVisibilityOff();
    arrow_actor->SetMapper(arrow_mapper);
    arrow_actor->GetProperty()->SetColor(0.1, 0.1, 0.1);
    arrow_actor->GetProperty()->LightingOff();

    strip->AddActor(strip_domain);
    strip->AddActor(strip_field);
    strip->AddActor(strip_particles);
    strip->AddActor(strip_outline);
    strip->AddActor(marker_actor);
    zoom->AddActor(zoom_domain);
    zoom->AddActor(zoom_field);
    zoom->AddActor(zoom_particles);
    zoom->AddActor(arrow_actor);
    zoom->AddActor(zoom_outline);

    vtkTextProperty* tp = text->GetTextProperty();
    tp->SetFontFamilyToCourier();
    tp->SetFontSize(14);
    tp->SetColor(0.92, 0.92, 0.92);
    tp->SetVerticalJustificationToTop();
    tp->SetLineSpacing(1.15);
    text->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    text->SetPosition(0.05, 0.975);
    panel->AddActor2D(text);
    style_bar(particle_bar);
    style_bar(field_bar);
    // Stacked under the text: the particles' colours, then the field's.
    particle_bar->SetPosition(0.05, 0.22);
    particle_bar->SetPosition2(0.9, 0.15);
    field_bar->SetPosition(0.05, 0.03);
    field_bar->SetPosition2(0.9, 0.15);
    panel->AddActor2D(particle_bar);
    panel->AddActor2D(field_bar);
    // Shown once show() has given them colour maps.
    particle_bar->VisibilityOff();
    field_bar->VisibilityOff();
  }

  void update_domain(double w, double h) {
    vtkNew<vtkPoints> pts;
    for (auto [x, y] : {std::pair{0.0, 0.0}, {w, 0.0}, {w, h}, {0.0, h}}) pts->InsertNextPoint(x, y, -0.003);
    vtkNew<vtkCellArray> quad, loop;
    const vtkIdType q[4] = {0, 1, 2, 3};
    quad->InsertNextCell(4, q);
    const vtkIdType l[5] = {0, 1, 2, 3, 0};
    loop->InsertNextCell(5, l);
    domain_quad->SetPoints(pts);
    domain_quad->SetPolys(quad);
    vtkNew<vtkPoints> outline_pts;
    for (auto [x, y] : {std::pair{0.0, 0.0}, {w, 0.0}, {w, h}, {0.0, h}}) outline_pts->InsertNextPoint(x, y, 0.003);
    domain_outline->SetPoints(outline_pts);
    domain_outline->SetLines(loop);
  }

  void update_marker(double w, double y0, double y1) {
    vtkNew<vtkPoints> pts;
    for (auto [x, y] : {std::pair{0.0, y0}, {w, y0}, {w, y1}, {0.0, y1}}) pts->InsertNextPoint(x, y, 0.004);
    vtkNew<vtkCellArray> loop;
    const vtkIdType l[5] = {0, 1, 2, 3, 0};
    loop->InsertNextCell(5, l);
    marker->SetPoints(pts);
    marker->SetLines(loop);
  }

  // Fills `cloud` with the particles whose disks reach into [y0, y1].
  static void fill(ParticleCloud& cloud, const Snapshot& s, const std::vector<double>& values, double y0, double y1) {
    const auto n = static_cast<vtkIdType>(s.particles());
    cloud.points->SetNumberOfPoints(n);
    cloud.radius->SetNumberOfValues(n);
    cloud.value->SetNumberOfValues(n);
    auto* xyz = static_cast<float*>(cloud.points->GetVoidPointer(0));
    float* rad = cloud.radius->GetPointer(0);
    float* val = cloud.value->GetPointer(0);
    vtkIdType kept = 0;
    for (vtkIdType i = 0; i < n; ++i) {
      if (s.y[i] + s.radius[i] < y0 || s.y[i] - s.radius[i] > y1) continue;
      xyz[3 * kept] = static_cast<float>(s.x[i]);
      xyz[3 * kept + 1] = static_cast<float>(s.y[i]);
      xyz[3 * kept + 2] = 0.0f;
      rad[kept] = static_cast<float>(s.radius[i]);
      val[kept] = static_cast<float>(values[i]);
      ++kept;
    }
    cloud.points->SetNumberOfPoints(kept);
    cloud.radius->SetNumberOfValues(kept);
    cloud.value->SetNumberOfValues(kept);
    cloud.points->Modified();
    cloud.radius->Modified();
    cloud.value->Modified();
    cloud.data->Modified();
  }

  void update_particles(const Snapshot& s, const std::vector<double>& values, double y0, double y1) {
    fill(zoom_cloud, s, values, y0, y1);
    const Range r = particle_range(s, options.color);
    if (particle_map.get(map_for(options.color), r)) {
      for (vtkPointGaussianMapper* m : {zoom_particle_mapper.Get()}) {
        m->SetLookupTable(particle_map.lut);
        m->SetScalarRange(r.low, r.high);
      }
      particle_bar->SetLookupTable(particle_map.lut);
      particle_bar->VisibilityOn();
      particle_bar->SetTitle(label_of(options.color).c_str());
    }
  }

  void update_strip_pixels(const Snapshot& s, const std::vector<double>& values) {
    const int w = strip_px_w, h = strip_px_h;
    std::vector<float> sum(static_cast<std::size_t>(w) * h, 0.0f);
    std::vector<int> count(sum.size(), 0);
    const double sx = w / std::max(s.width_m, 1e-12), sy = h / std::max(s.height_m, 1e-12);
    for (std::size_t i = 0; i < s.particles(); ++i) {
      const int px = std::clamp(static_cast<int>(s.x[i] * sx), 0, w - 1);
      const int py = std::clamp(static_cast<int>(s.y[i] * sy), 0, h - 1);
      const auto k = static_cast<std::size_t>(py) * w + px;
      sum[k] += static_cast<float>(values[i]);
      ++count[k];
    }
    strip_pixels->SetDimensions(w, h, 1);
    strip_pixels->SetSpacing(s.width_m / w, s.height_m / h, 1.0);
    // Pixel centres: the image's points sit at the middle of each pixel's square.
    strip_pixels->SetOrigin(0.5 * s.width_m / w, 0.5 * s.height_m / h, 0.001);
    strip_pixels->AllocateScalars(VTK_UNSIGNED_CHAR, 4);
    auto* rgba = static_cast<unsigned char*>(strip_pixels->GetScalarPointer());
    double rgb[3];
    for (std::size_t k = 0; k < sum.size(); ++k) {
      unsigned char* px = rgba + 4 * k;
      if (count[k] == 0) {
        px[0] = px[1] = px[2] = px[3] = 0;  // transparent: the field shows through
        continue;
      }
      particle_map.lut->GetColor(sum[k] / static_cast<float>(count[k]), rgb);
      for (int c = 0; c < 3; ++c) px[c] = static_cast<unsigned char>(std::lround(255.0 * rgb[c]));
      px[3] = 255;
    }
    strip_pixels->Modified();
  }

  void update_field(const Snapshot& s) {
    const bool shown = s.has_gas && options.field != FieldKind::none;
    zoom_field->SetVisibility(shown);
    strip_field->SetVisibility(shown);
    field_bar->SetVisibility(shown);
    if (!shown) return;
    const SnapshotGas& g = s.gas;
    field->SetDimensions(g.nx + 1, g.ny + 1, 1);
    field->SetSpacing(g.dx, g.dy, 1.0);
    field->SetOrigin(0.0, 0.0, -0.002);
    const std::vector<double> values = field_values(s, options.field);
    field_value->SetNumberOfValues(static_cast<vtkIdType>(values.size()));
    for (std::size_t k = 0; k < values.size(); ++k)
      field_value->SetValue(static_cast<vtkIdType>(k), static_cast<float>(values[k]));
    field_value->Modified();
    field->Modified();
    const Range r = field_range(s, options.field);
    if (field_map.get(map_for(options.field), r)) {
      field_mapper->SetLookupTable(field_map.lut);
      field_mapper->SetScalarRange(r.low, r.high);
      field_bar->SetLookupTable(field_map.lut);
      field_bar->SetTitle(label_of(options.field).c_str());
    }
  }

  void update_arrows(const Snapshot& s, double y0, double y1) {
    const bool shown = s.has_gas && options.arrows;
    arrow_actor->SetVisibility(shown);
    if (!shown) return;
    const SnapshotGas& g = s.gas;
    // About eight arrows across; rows at the same spacing.
    const int step_i = std::max(1, g.nx / 8);
    const double spacing = step_i * g.dx;
    const int step_j = std::max(1, static_cast<int>(std::lround(spacing / g.dy)));
    vtkNew<vtkPoints> pts;
    vtkNew<vtkFloatArray> vel;
    vel->SetName("velocity");
    vel->SetNumberOfComponents(3);
    for (int j = step_j / 2; j < g.ny; j += step_j) {
      const double y = (j + 0.5) * g.dy;
      if (y < y0 || y > y1) continue;
      for (int i = step_i / 2; i < g.nx; i += step_i) {
        const auto k = static_cast<std::size_t>(j) * g.nx + i;
        pts->InsertNextPoint((i + 0.5) * g.dx, y, 0.002);
        const float v[3] = {static_cast<float>(g.u[k]), static_cast<float>(g.v[k]), 0.0f};
        vel->InsertNextTypedTuple(v);
      }
    }
    arrows->SetPoints(pts);
    arrows->GetPointData()->AddArray(vel);
    arrows->Modified();
    // An arrow as long as the spacing at twice the inlet velocity.
    arrow_mapper->SetScaleFactor(spacing / (2.0 * std::max(1.0, std::abs(s.parameters.gas_velocity_m_s))));
  }

  void update_text(const Snapshot& s) {
    const SnapshotParameters& p = s.parameters;
    auto on = [](bool b) { return b ? "on" : "off"; };
    // The title wrapped at word boundaries to fit the panel.
    std::string title, line;
    std::istringstream words(s.title);
    for (std::string w; words >> w;) {
      if (!line.empty() && line.size() + 1 + w.size() > 22) {
        title += line + "\n";
        line.clear();
      }
      line += (line.empty() ? "" : " ") + w;
    }
    title += line;
    std::string t = fmt::format("{}\n\nt = {:.3f} s\n{} particles\n\nparticle-particle\n  e = {:.3g}  mu = {:.3g}\n",
                                title, s.time_s, s.particles(), p.particle.e, p.particle.mu);
    if (p.walls) t += fmt::format("particle-wall\n  e = {:.3g}  mu = {:.3g}\n", p.wall.e, p.wall.mu);
    if (s.has_gas)
      t += fmt::format("\ngas inlet {:.2f} m/s\nshear lift  {}\nMagnus lift {}\nfluid torque {}\n", p.gas_velocity_m_s,
                       on(p.shear_lift), on(p.magnus_lift), on(p.fluid_torque));
    if (t != last_text) text->SetInput(t.c_str());
    last_text = t;
  }

  void layout(const Snapshot& s) {
    const int* size = window->GetSize();
    const double W = std::max(size[0], 64), H = std::max(size[1], 64);
    // Text that fits a small window too (the image baselines are 640 x 360).
    const int font = std::clamp(static_cast<int>(H / 48.0), 8, 15);
    text->GetTextProperty()->SetFontSize(font);
    for (vtkScalarBarActor* bar : {particle_bar.Get(), field_bar.Get()})
      for (vtkTextProperty* t : {bar->GetLabelTextProperty(), bar->GetTitleTextProperty()}) t->SetFontSize(font - 1);
    const double wd = std::max(s.width_m, 1e-9), hd = std::max(s.height_m, 1e-9);
    const double panel_x = std::max(0.5 * W, W - kPanelWidthPx);
    panel->SetViewport(panel_x / W, 0.0, 1.0, 1.0);
    const double usable_h = H - 2.0 * kMarginPx;
    const bool tall = hd / wd > kTallAspect;
    double zoom_x0 = kMarginPx;
    if (tall) {
      const double strip_w = std::max(12.0, usable_h * wd / (hd * 1.02));
      strip->SetViewport(kMarginPx / W, kMarginPx / H, (kMarginPx + strip_w) / W, (H - kMarginPx) / H);
      strip->DrawOn();
      parallel_camera(strip, 0.5 * wd, 0.5 * hd, 0.51 * hd);
      // The particle image has the strip's pixels (the camera shows 1.02 times the height).
      strip_px_w = std::max(1, static_cast<int>(std::lround(strip_w * 1.0)));
      strip_px_h = std::max(1, static_cast<int>(std::lround(usable_h / 1.02)));
      zoom_x0 = kMarginPx + strip_w + 2.0 * kMarginPx;
      strip_particles->VisibilityOn();
    } else {
      strip->SetViewport(0.0, 0.0, 1e-3, 1e-3);
      strip->DrawOff();
    }
    const double zoom_x1 = panel_x - kMarginPx;
    const double zoom_w = std::max(16.0, zoom_x1 - zoom_x0);
    zoom->SetViewport(zoom_x0 / W, kMarginPx / H, (zoom_x0 + zoom_w) / W, (H - kMarginPx) / H);
    // Fit the width (with a margin) unless a height is asked for; never more than the domain.
    double shown_h = options.zoom_height_m > 0.0 ? options.zoom_height_m : 1.04 * wd * usable_h / zoom_w;
    if (!tall) shown_h = std::max(shown_h, 1.04 * hd);
    const double half = 0.5 * shown_h;
    double cy = options.zoom_center.value_or(densest_height(s, std::min(shown_h, hd)));
    cy = shown_h >= hd ? 0.5 * hd : std::clamp(cy, half, hd - half);
    zoom_center = cy;
    zoom_y0 = cy - half;
    zoom_y1 = cy + half;
    parallel_camera(zoom, 0.5 * wd, cy, half);
    update_marker(wd, cy - half, cy + half);
    marker_actor->SetVisibility(tall);
    zoom_particle_mapper->SetScaleFactor(1.0);
    update_arrows(s, cy - half, cy + half);
  }
};

RiserView::RiserView(vtkRenderWindow* window) : impl_(std::make_unique<Impl>(window)) {}
RiserView::~RiserView() = default;

void RiserView::set_options(const ViewOptions& options) { impl_->options = options; }
const ViewOptions& RiserView::options() const { return impl_->options; }
double RiserView::zoom_center() const { return impl_->zoom_center; }

void RiserView::show(const Snapshot& snapshot) {
  impl_->update_domain(snapshot.width_m, snapshot.height_m);
  impl_->layout(snapshot);
  // The colouring values once per frame, for the magnified window and the strip.
  const std::vector<double> values = particle_values(snapshot, impl_->options.color);
  impl_->update_particles(snapshot, values, impl_->zoom_y0, impl_->zoom_y1);
  if (impl_->strip->GetDraw()) impl_->update_strip_pixels(snapshot, values);
  impl_->update_field(snapshot);
  impl_->update_text(snapshot);
}

double densest_height(const Snapshot& s, double band_m) {
  // Solids per row: from the gas field when there is one, else counted from the particles.
  std::vector<double> rows;
  double dy = 0.0;
  if (s.has_gas) {
    rows.assign(s.gas.ny, 0.0);
    dy = s.gas.dy;
    for (int j = 0; j < s.gas.ny; ++j)
      for (int i = 0; i < s.gas.nx; ++i) rows[j] += s.gas.solids_fraction[static_cast<std::size_t>(j) * s.gas.nx + i];
  } else {
    const int n = std::max(1, static_cast<int>(std::ceil(s.height_m / std::max(band_m / 4.0, 1e-9))));
    rows.assign(std::min(n, 100000), 0.0);
    dy = s.height_m / static_cast<double>(rows.size());
    for (double y : s.y) {
      const auto j = std::clamp(static_cast<long>(y / dy), 0L, static_cast<long>(rows.size()) - 1);
      rows[j] += 1.0;
    }
  }
  if (rows.empty() || dy <= 0.0) return 0.5 * s.height_m;
  const auto k = std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(band_m / dy)), 1, rows.size());
  double sum = 0.0, best = -1.0;
  std::size_t best_start = 0;
  for (std::size_t j = 0; j < rows.size(); ++j) {
    sum += rows[j];
    if (j >= k) sum -= rows[j - k];
    if (j + 1 >= k && sum > best) {
      best = sum;
      best_start = j + 1 - k;
    }
  }
  return (static_cast<double>(best_start) + 0.5 * static_cast<double>(k)) * dy;
}

}  // namespace riser::render
