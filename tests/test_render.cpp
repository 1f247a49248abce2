// The render library, headless through OSMesa (DISPLAY is unset by ctest for these tests):
// pictures compared with baselines in resources/baselines, frames that are not blank, a
// movie with the frame count asked for.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <vector>
#include <string>
#include <cstdio>
#include <sstream>
#include <fstream>
#include <map>

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>

#include "render/charts.hpp"
#include "render/frame_pipeline.hpp"
#include "render/image_io.hpp"
#include "render/movie.hpp"
#include "render/osmesa_window.hpp"
#include "render/paraview_export.hpp"
#include "render/riser_view.hpp"
#include "image_baseline.hpp"
#include "render_test_scenes.hpp"

namespace riser::render {
namespace {

namespace fs = std::filesystem;

fs::path output_dir() {
  const fs::path d = fs::temp_directory_path() / "riser_render_tests";
  fs::create_directories(d);
  return d;
}

TEST(Render, DrawsWithNoDisplayAtAll) {
  // Whatever the environment the test was started in: with DISPLAY gone from this very
  // process, OSMesa still draws (no X connection is tried).
  ::unsetenv("DISPLAY");
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr);
  OsmesaWindow window(160, 90);
  RiserView view(window.window());
  view.show(test::synthetic_riser(200));
  window.window()->Render();
  EXPECT_GT(non_background_fraction(capture(window.window())), 0.2);
}

vtkSmartPointer<vtkImageData> draw_riser_strip(const Snapshot& s) {
  OsmesaWindow window(640, 360);
  RiserView view(window.window());
  ViewOptions o;
  o.zoom_center = 0.5;
  view.set_options(o);
  view.show(s);
  window.window()->Render();
  return capture(window.window());
}

TEST(Render, RiserStripAndZoomMatchTheBaseline) {
  auto image = draw_riser_strip(test::synthetic_riser());
  EXPECT_GT(non_background_fraction(image), 0.2);
  EXPECT_TRUE(test::matches_baseline(image, "riser_view_solids"));
}

TEST(Render, TheBaselineCheckCatchesAMissingLayerAndAShiftedColourMap) {
  // The comparison is only worth its tolerance if it fails on the mistakes it guards
  // against: the same picture without its particles, with its gas field a little brighter,
  // or with every colour 20 levels off.
  const auto baseline = read_png(test::baseline_path("riser_view_solids"));
  auto fails = [&](vtkImageData* image) {
    return !test::within_baseline_tolerance(compare_pixels(image, baseline, test::kBaselineToleranceLevels));
  };
  ASSERT_FALSE(fails(draw_riser_strip(test::synthetic_riser())));
  Snapshot no_particles = test::synthetic_riser();
  for (auto* v : {&no_particles.x, &no_particles.y, &no_particles.vx, &no_particles.vy, &no_particles.omega,
                  &no_particles.radius})
    v->clear();
  no_particles.id.clear();
  EXPECT_TRUE(fails(draw_riser_strip(no_particles))) << "the particle layer is missing";
  Snapshot denser = test::synthetic_riser();
  for (double& f : denser.gas.solids_fraction) f *= 1.3;  // the colour map's range is fixed
  EXPECT_TRUE(fails(draw_riser_strip(denser))) << "the solids fraction drawn 30 % higher";
  auto shifted = draw_riser_strip(test::synthetic_riser());
  auto* px = static_cast<unsigned char*>(shifted->GetScalarPointer());
  const long n = static_cast<long>(shifted->GetNumberOfPoints()) * shifted->GetNumberOfScalarComponents();
  for (long k = 0; k < n; k += shifted->GetNumberOfScalarComponents()) px[k] = static_cast<unsigned char>(std::min(255, px[k] + 20));
  EXPECT_TRUE(fails(shifted)) << "the red channel 20 levels up";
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
  for (ParticleColor c : {ParticleColor::speed, ParticleColor::relative_speed, ParticleColor::spin, ParticleColor::id})
    EXPECT_GT(image_difference(draw(FieldKind::solids_fraction, c, false), reference), 0.0) << name_of(c);
  EXPECT_GT(image_difference(draw(FieldKind::solids_fraction, ParticleColor::vertical_velocity, true), reference), 0.0);
}

TEST(Render, RelativeSpeedIsTheSpeedOverTheFramesRmsSpeed) {
  Snapshot s;
  s.vx = {3.0, 0.0, 0.0};
  s.vy = {4.0, 0.0, 0.0};  // speeds 5, 0, 0: rms 5 / sqrt(3)
  s.x = s.y = s.omega = s.radius = {0.0, 0.0, 0.0};
  s.id = {0, 1, 2};
  const std::vector<double> v = particle_values(s, ParticleColor::relative_speed);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_NEAR(v[0], std::sqrt(3.0), 1e-12);
  EXPECT_EQ(v[1], 0.0);
  // The same for a gas a thousand times colder: the colours do not fade as it cools.
  for (double& c : s.vx) c *= 1e-3;
  for (double& c : s.vy) c *= 1e-3;
  EXPECT_NEAR(particle_values(s, ParticleColor::relative_speed)[0], std::sqrt(3.0), 1e-12);
  s.vx = s.vy = {0.0, 0.0, 0.0};  // at rest: all zero, not a division by zero
  EXPECT_EQ(particle_values(s, ParticleColor::relative_speed)[0], 0.0);
  EXPECT_EQ(particle_range(s, ParticleColor::relative_speed).high, 2.0);
  EXPECT_NE(particle_color_names().find("relative_speed"), std::string::npos);
}

TEST(Render, FollowTheDensestRegion) {
  const Snapshot s = test::synthetic_riser();
  // The synthetic cluster is centred at 0.5 m.
  EXPECT_NEAR(densest_height(s, 0.1), 0.5, 0.03);
  Snapshot no_gas = s;
  no_gas.has_gas = false;
  EXPECT_NEAR(densest_height(no_gas, 0.1), 0.5, 0.05);
}

TEST(Render, ALogAxisDrawsTheCoolingCurve) {
  // Haff's decay over three decades: on a log axis it is no longer a spike at t = 0.
  OsmesaWindow window(320, 200);
  ChartSpec spec;
  Curve c;
  for (int k = 0; k <= 50; ++k) {
    c.x.push_back(0.02 * k);
    c.y.push_back(0.5 / std::pow(1.0 + 0.02 * k / 0.03, 2));
  }
  spec.curves.push_back(c);
  auto linear = chart_image(window.window(), spec);
  spec.log_y = true;
  auto log = chart_image(window.window(), spec);
  EXPECT_GT(image_difference(log, linear), 0.0);
  // The line itself, in the first colour of the palette (VTK 9.1 drew a log axis without
  // its lines until the axis had a fixed range).
  auto line_pixels = [](vtkImageData* image) {
    int d[3];
    image->GetDimensions(d);
    const int comps = image->GetNumberOfScalarComponents();
    const auto* px = static_cast<const unsigned char*>(image->GetScalarPointer());
    long count = 0;
    for (long k = 0; k < static_cast<long>(d[0]) * d[1]; ++k)
      count += std::abs(px[k * comps] - 31) < 30 && std::abs(px[k * comps + 1] - 119) < 30 &&
               std::abs(px[k * comps + 2] - 180) < 30;
    return count;
  };
  EXPECT_GT(line_pixels(log), 100) << "the curve is drawn on the log axis";
  EXPECT_GT(line_pixels(linear), 100);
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
  EXPECT_TRUE(test::matches_baseline(image, "profile_chart"));
}

TEST(ParaView, ParticlesAndGasReadBackWithTheirArrays) {
  const fs::path dir = output_dir() / "paraview";
  fs::create_directories(dir);
  const Snapshot s = test::synthetic_riser(300, 8, 40);
  write_particles_vtp(dir / "p.vtp", s);
  write_gas_vti(dir / "g.vti", s);

  vtkNew<vtkXMLPolyDataReader> pr;
  pr->SetFileName((dir / "p.vtp").c_str());
  pr->Update();
  vtkPolyData* p = pr->GetOutput();
  ASSERT_EQ(p->GetNumberOfPoints(), 300);
  vtkDataArray* velocity = p->GetPointData()->GetArray("velocity");
  ASSERT_NE(velocity, nullptr);
  EXPECT_EQ(velocity->GetNumberOfComponents(), 3);
  EXPECT_EQ(velocity->GetComponent(17, 1), s.vy[17]);  // full precision
  EXPECT_EQ(p->GetPointData()->GetArray("spin")->GetComponent(5, 0), s.omega[5]);
  EXPECT_EQ(p->GetPointData()->GetArray("id")->GetComponent(299, 0), 299.0);
  EXPECT_EQ(p->GetPoint(42)[0], s.x[42]);

  vtkNew<vtkXMLImageDataReader> gr;
  gr->SetFileName((dir / "g.vti").c_str());
  gr->Update();
  vtkImageData* g = gr->GetOutput();
  EXPECT_EQ(g->GetNumberOfCells(), 8 * 40);
  vtkDataArray* solids = g->GetCellData()->GetArray("solids_fraction");
  ASSERT_NE(solids, nullptr);
  EXPECT_EQ(solids->GetComponent(8 * 10 + 3, 0), s.gas.solids_fraction[8 * 10 + 3]);  // row 10, column 3
  for (const char* a : {"gas_velocity", "pressure", "vorticity"}) EXPECT_NE(g->GetCellData()->GetArray(a), nullptr) << a;
}

// --- ParaView output through the CLI: a run and a resumed one, read back with VTK's own
// readers and checked against the run's CSV snapshots of the same instants.

struct PvdEntry {
  double time_s;
  std::string file;
};

std::vector<PvdEntry> read_pvd(const fs::path& pvd) {
  std::ifstream in(pvd);
  std::vector<PvdEntry> out;
  for (std::string line; std::getline(in, line);) {
    const auto t = line.find("timestep=\""), f = line.find("file=\"");
    if (t == std::string::npos || f == std::string::npos) continue;
    out.push_back({std::stod(line.substr(t + 10)), line.substr(f + 6, line.find('"', f + 6) - f - 6)});
  }
  return out;
}

// The rows of a CSV snapshot (after its "# t = " line and its header), as numbers.
std::vector<std::vector<double>> read_csv_rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::vector<std::vector<double>> rows;
  std::string line;
  std::getline(in, line);  // # t = ...
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) row.push_back(std::stod(c));
    rows.push_back(row);
  }
  return rows;
}

int run_cli(const std::string& args) {
  const std::string cmd = std::string(RISER_CLI) + " " + args + " > /dev/null 2>&1";
  return std::system(cmd.c_str());
}

void expect_matches_csv_snapshots(const fs::path& dir, std::size_t k, double time_s) {
  SCOPED_TRACE(dir.string() + ", snapshot " + std::to_string(k));
  char index[16];
  std::snprintf(index, sizeof index, "%05zu", k);
  const auto particles = read_csv_rows(dir / (std::string("particles_") + index + ".csv"));  // id,x,y,vx,vy,omega
  vtkNew<vtkXMLPolyDataReader> pr;
  pr->SetFileName((dir / (std::string("particles_") + index + ".vtp")).c_str());
  pr->Update();
  vtkPolyData* p = pr->GetOutput();
  ASSERT_EQ(static_cast<std::size_t>(p->GetNumberOfPoints()), particles.size());
  ASSERT_GT(particles.size(), 100u);
  vtkDataArray* id = p->GetPointData()->GetArray("id");
  vtkDataArray* velocity = p->GetPointData()->GetArray("velocity");
  vtkDataArray* spin = p->GetPointData()->GetArray("spin");
  ASSERT_TRUE(id && velocity && spin);
  std::map<long, std::size_t> row_of;
  for (std::size_t r = 0; r < particles.size(); ++r) row_of[std::lround(particles[r][0])] = r;
  for (vtkIdType i = 0; i < p->GetNumberOfPoints(); ++i) {
    const auto found = row_of.find(std::lround(id->GetComponent(i, 0)));
    ASSERT_NE(found, row_of.end()) << "particle " << id->GetComponent(i, 0) << " is not in the CSV";
    const std::vector<double>& row = particles[found->second];
    EXPECT_EQ(p->GetPoint(i)[0], row[1]);
    EXPECT_EQ(p->GetPoint(i)[1], row[2]);
    EXPECT_EQ(velocity->GetComponent(i, 0), row[3]);
    EXPECT_EQ(velocity->GetComponent(i, 1), row[4]);
    EXPECT_EQ(spin->GetComponent(i, 0), row[5]);
  }
  const auto gas = read_csv_rows(dir / (std::string("gas_") + index + ".csv"));  // i,j,x,y,eps,u,v,p
  vtkNew<vtkXMLImageDataReader> gr;
  gr->SetFileName((dir / (std::string("gas_") + index + ".vti")).c_str());
  gr->Update();
  vtkImageData* g = gr->GetOutput();
  ASSERT_EQ(static_cast<std::size_t>(g->GetNumberOfCells()), gas.size());
  vtkDataArray* solids = g->GetCellData()->GetArray("solids_fraction");
  vtkDataArray* u = g->GetCellData()->GetArray("gas_velocity");
  vtkDataArray* pressure = g->GetCellData()->GetArray("pressure");
  ASSERT_TRUE(solids && u && pressure);
  double solids_sum = 0.0;
  for (std::size_t c = 0; c < gas.size(); ++c) {
    const auto cell = static_cast<vtkIdType>(c);  // both row by row from the bottom
    EXPECT_EQ(solids->GetComponent(cell, 0), 1.0 - gas[c][4]) << "cell " << c;
    EXPECT_EQ(u->GetComponent(cell, 0), gas[c][5]) << "cell " << c;
    EXPECT_EQ(u->GetComponent(cell, 1), gas[c][6]) << "cell " << c;
    // The .vti holds the pressure above the outlet's, the CSV the solver's own.
    EXPECT_NEAR(pressure->GetComponent(cell, 0) - pressure->GetComponent(0, 0), gas[c][7] - gas[0][7], 1e-8);
    solids_sum += solids->GetComponent(cell, 0);
  }
  EXPECT_GT(solids_sum, 0.0) << "the particles are in the gas field";
  std::ifstream header(dir / (std::string("particles_") + index + ".csv"));
  std::string first;
  std::getline(header, first);
  EXPECT_NEAR(std::stod(first.substr(first.find('=') + 1)), time_s, 1e-12) << first;
}

TEST(ParaView, ARunAndItsResumeWriteSeriesThatMatchTheCsvSnapshots) {
  const fs::path whole = output_dir() / "cli_whole", part = output_dir() / "cli_part";
  fs::remove_all(whole);
  fs::remove_all(part);
  const std::string scene = std::string(RISER_TEST_DATA_DIR) + "/mini-riser.toml";
  const std::string every = " -q --set output.paraview_interval=0.005 --set output.particles_interval=0.005"
                            " --set output.gas_interval=0.005";
  ASSERT_EQ(run_cli("run " + scene + every + " --until 0.02 --out " + whole.string()), 0);
  ASSERT_EQ(run_cli("run " + scene + every + " --until 0.01 --out " + part.string()), 0);
  ASSERT_EQ(run_cli("run --resume " + (part / "checkpoint.rck").string() + " --until 0.02"), 0);
  const std::vector<double> times{0.0, 0.005, 0.01, 0.015, 0.02};
  for (const fs::path& dir : {whole, part}) {
    for (const char* series : {"particles.pvd", "gas.pvd"}) {
      const std::vector<PvdEntry> entries = read_pvd(dir / series);
      ASSERT_EQ(entries.size(), times.size()) << dir / series << ": each instant once, the resume's too";
      for (std::size_t k = 0; k < times.size(); ++k) {
        EXPECT_NEAR(entries[k].time_s, times[k], 1e-12) << dir / series;
        EXPECT_TRUE(fs::exists(dir / entries[k].file)) << entries[k].file;
      }
    }
    for (std::size_t k = 0; k < times.size(); ++k) expect_matches_csv_snapshots(dir, k, times[k]);
  }
  // The resumed run continues exactly: its last files hold the uninterrupted run's values.
  for (const char* f : {"particles_00004.csv", "gas_00004.csv"})
    EXPECT_EQ(read_csv_rows(whole / f), read_csv_rows(part / f)) << f;
}

TEST(ParaView, ASeriesContinuesAfterAResume) {
  const fs::path pvd = output_dir() / "series.pvd";
  fs::remove(pvd);
  {
    PvdSeries series(pvd);
    for (int k = 0; k < 4; ++k) series.add(0.1 * k, series.next_file("particles", "vtp"));
  }
  // Resumed at t = 0.2: entries after it (written before an interruption) are dropped.
  PvdSeries resumed(pvd, 0.2);
  EXPECT_EQ(resumed.size(), 3u);
  EXPECT_EQ(resumed.next_file("particles", "vtp"), "particles_00003.vtp");
  PvdSeries fresh(pvd);
  EXPECT_EQ(fresh.size(), 0u);
}

}  // namespace
}  // namespace riser::render
