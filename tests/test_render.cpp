// The render library, headless through OSMesa (DISPLAY is unset by ctest for these tests):
// pictures compared with baselines in resources/baselines, frames that are not blank, a
// movie with the frame count asked for.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>

#include "render/charts.hpp"
#include "render/frame_pipeline.hpp"
#include "render/image_io.hpp"
#include "render/movie.hpp"
#include "render/osmesa_window.hpp"
#include "render/riser_view.hpp"
#include "render_test_scenes.hpp"

namespace riser::render {
namespace {

namespace fs = std::filesystem;

const fs::path kBaselines = fs::path(RISER_RESOURCES_DIR) / "baselines";

fs::path output_dir() {
  const fs::path d = fs::temp_directory_path() / "riser_render_tests";
  fs::create_directories(d);
  return d;
}

// Compares with the committed baseline; a missing baseline is written (to be reviewed and
// committed) and the test fails.
void expect_matches_baseline(vtkImageData* image, const std::string& name, double threshold) {
  const fs::path baseline = kBaselines / (name + ".png");
  const fs::path actual = output_dir() / (name + ".png");
  write_png(actual, image);
  if (!fs::exists(baseline)) {
    fs::create_directories(kBaselines);
    write_png(baseline, image);
    FAIL() << "no baseline " << baseline << ": saved this image there; look at it and commit it";
  }
  const double error = image_difference(image, read_png(baseline));
  EXPECT_LE(error, threshold) << name << ": differs from " << baseline << "; this run's image is " << actual;
}

TEST(Render, DisplayIsNotNeeded) { EXPECT_EQ(std::getenv("DISPLAY"), nullptr); }

TEST(Render, RiserStripAndZoomMatchTheBaseline) {
  OsmesaWindow window(640, 360);
  RiserView view(window.window());
  ViewOptions o;
  o.zoom_center = 0.5;
  view.set_options(o);
  view.show(test::synthetic_riser());
  window.window()->Render();
  auto image = capture(window.window());
  EXPECT_GT(non_background_fraction(image), 0.2);
  expect_matches_baseline(image, "riser_view_solids", 500.0);
}

TEST(Render, PipelineWritesFramesThatAreNotBlank) {
  const fs::path dir = output_dir() / "pipeline";
  fs::remove_all(dir);
  fs::create_directories(dir);
  FrameSettings settings;
  settings.dir = dir;
  settings.width = 320;
  settings.height = 180;
  int written = 0;
  {
    FramePipeline pipeline(settings);
    for (int k = 0; k < 3; ++k) {
      Snapshot s = test::synthetic_riser(500);
      s.time_s = 0.1 * k;
      pipeline.submit(std::move(s));
    }
    written = pipeline.finish();
  }
  EXPECT_EQ(written, 3);
  for (int k = 0; k < 3; ++k) {
    auto image = read_png(dir / frame_name(k));
    EXPECT_GT(non_background_fraction(image), 0.2) << frame_name(k);
  }
  EXPECT_FALSE(fs::exists(dir / frame_name(3)));
}

TEST(Render, FieldsAndColoursEachDrawSomethingDifferent) {
  // Every field and particle colouring draws, and each changes the picture.
  OsmesaWindow window(320, 180);
  RiserView view(window.window());
  const Snapshot s = test::synthetic_riser(800);
  auto draw = [&](FieldKind f, ParticleColor c, bool arrows) {
    ViewOptions o;
    o.field = f;
    o.color = c;
    o.arrows = arrows;
    o.zoom_center = 0.5;
    view.set_options(o);
    view.show(s);
    window.window()->Render();
    return capture(window.window());
  };
  auto reference = draw(FieldKind::solids_fraction, ParticleColor::vertical_velocity, false);
  for (FieldKind f : {FieldKind::none, FieldKind::gas_speed, FieldKind::gas_u, FieldKind::gas_v, FieldKind::pressure,
                      FieldKind::vorticity})
    EXPECT_GT(image_difference(draw(f, ParticleColor::vertical_velocity, false), reference), 0.0) << name_of(f);
  for (ParticleColor c : {ParticleColor::speed, ParticleColor::spin, ParticleColor::id})
    EXPECT_GT(image_difference(draw(FieldKind::solids_fraction, c, false), reference), 0.0) << name_of(c);
  EXPECT_GT(image_difference(draw(FieldKind::solids_fraction, ParticleColor::vertical_velocity, true), reference), 0.0);
}

TEST(Render, FollowTheDensestRegion) {
  const Snapshot s = test::synthetic_riser();
  // The synthetic cluster is centred at 0.5 m.
  EXPECT_NEAR(densest_height(s, 0.1), 0.5, 0.03);
  Snapshot no_gas = s;
  no_gas.has_gas = false;
  EXPECT_NEAR(densest_height(no_gas, 0.1), 0.5, 0.05);
}

TEST(Render, ProfileChartMatchesTheBaseline) {
  OsmesaWindow window(640, 400);
  ChartSpec spec;
  spec.title = "profile";
  spec.x_label = "x (mm)";
  spec.y_label = "solids fraction";
  for (int run = 0; run < 2; ++run) {
    Curve c;
    c.label = run == 0 ? "core-annulus" : "flat";
    for (int i = 0; i < 16; ++i) {
      const double x = 2.5 + 5.0 * i;
      c.x.push_back(x);
      c.y.push_back(run == 0 ? 0.01 + 0.02 * std::pow((x - 40.0) / 40.0, 2) : 0.012);
      c.error.push_back(0.001);
    }
    spec.curves.push_back(c);
  }
  auto image = chart_image(window.window(), spec);
  EXPECT_GT(non_background_fraction(image), 0.02);
  expect_matches_baseline(image, "profile_chart", 500.0);
}

}  // namespace
}  // namespace riser::render
