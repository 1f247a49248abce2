#include "app/bench_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "engine/atomic_file.hpp"
#include "engine/diagnostics.hpp"
#include "engine/gas_solver.hpp"
#include "engine/particle_forces.hpp"
#include "engine/run_recorder.hpp"
#include "engine/scene_loader.hpp"
#include "engine/simulation.hpp"

#ifdef RISER_WITH_RENDER
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>

#include "render/charts.hpp"
#include "render/image_io.hpp"
#include "render/osmesa_window.hpp"
#endif

namespace riser::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// One point of a sweep: the knob's value, the error against the known answer, the cost.
struct Point {
  std::string case_name, knob;
  double value = 0.0;
  double error = 0.0;
  double wall_s = 0.0;
  bool is_default = false;
};

Scene box(double w, double h) {
  Scene s;
  s.title = "bench";
  s.domain.width = w;
  s.domain.height = h;
  s.particles.diameter_m = 5e-4;
  s.particles.density_kg_m3 = 2620.0;
  s.dt_s = 1e-4;
  s.end_time_s = 1e9;
  return s;
}

// --- The settling particle's transient: Eq. 1 in still gas, against RK4 with a fine step.
Point settling(double dt) {
  Scene s = box(0.02, 10.0);
  s.particles.list.push_back({0.01, 9.9, 0.0, 0.0, 0.0});
  s.gravity_m_s2 = {0.0, -9.81};
  s.dt_s = dt;
  s.gas.enabled = true;
  s.gas.cells_x = 2;
  s.gas.cells_y = 100;
  s.forces.two_way = false;
  const double t_end = 0.3;  // about one relaxation time: the transient, not the plateau
  const auto t0 = Clock::now();
  Simulation sim(s);
  sim.run_until(t_end);
  const double wall = seconds_since(t0);
  const GasState air{s.gas.properties.density(), s.gas.properties.viscosity_pa_s};
  const double d = s.particles.diameter_m, m = sphere_mass(d, s.particles.density_kg_m3);
  auto accel = [&](double v) { return -9.81 + drag_force({0.0, -v}, 1.0, d, air).y / m; };
  double v = 0.0;
  const double h = 1e-6;
  for (double t = 0.0; t < sim.time() - 0.5 * h; t += h) {
    const double k1 = accel(v), k2 = accel(v + 0.5 * h * k1), k3 = accel(v + 0.5 * h * k2), k4 = accel(v + h * k3);
    v += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const double vt = terminal_velocity(d, s.particles.density_kg_m3, 9.81, air);
  return {"settling transient", "dt (s)", dt, std::abs(sim.particles().vy[0] - v) / vt, wall, dt == 1e-4};
}

// --- Haff's law (MODEL.md 9) at t = t0: the event-driven engine is exact between
// collisions, so the cell size only costs time; the collapse remedy's tc changes the
// physics once it is no longer short against the mean free time.
Point haff(const std::string& knob, double value, bool quick) {
  const double d = 5e-4, nu = 0.05, e = 0.9, theta0 = 0.5;
  const int n_target = quick ? 1000 : 4000;
  const double side = std::sqrt(n_target * std::numbers::pi * d * d / 4.0 / nu);
  Scene s = box(side, side);
  s.domain.sides = {BoundaryKind::periodic, BoundaryKind::periodic, BoundaryKind::periodic, BoundaryKind::periodic};
  RandomPlacement rp;
  rp.area_fraction = nu;
  rp.temperature_m2_s2 = theta0;
  s.particles.random = rp;
  s.particle_collision = {e, 0.0, 0.0};
  if (knob == "neighbour cell (d)") s.engine.cell_size_m = value * d;
  if (knob == "collapse tc (s)") s.remedy.tc_s = value;
  Simulation probe(s);
  const auto& p = probe.particles();
  const double m = p.mass[0];
  const double n = static_cast<double>(p.size()) / (side * side);
  const double nu_a = n * std::numbers::pi * d * d / 4.0;
  const double g2 = (1.0 - 7.0 * nu_a / 16.0) / std::pow(1.0 - nu_a, 2);
  const double ke0 = measure_energy_momentum(p).translational_j / static_cast<double>(p.size());
  const double t0 = 4.0 / ((1.0 - e * e) * 2.0 * d * n * g2 * std::sqrt(std::numbers::pi * ke0 / m));
  s.dt_s = t0 / 100.0;
  const auto start = Clock::now();
  Simulation sim(s);
  sim.run_until(t0);
  const double wall = seconds_since(start);
  const double ke = measure_energy_momentum(sim.particles()).translational_j / static_cast<double>(sim.particles().size());
  const double haff_ke = ke0 / std::pow(1.0 + sim.time() / t0, 2);
  const bool is_default = knob == "neighbour cell (d)" ? false : value == 1e-7;
  return {"Haff's law", knob, value, std::abs(ke / haff_ke - 1.0), wall, is_default};
}

// --- The bouncing ball (the preset): each apex keeps e^2 of the height above the floor.
// The apex is first order in dt (gravity acts once per step, the flight is straight).
Point bouncing_ball(double dt) {
  const Scene s = load_scene(fs::path(RISER_PRESETS_DIR) / "bouncing-ball.toml", {fmt::format("time.dt={}", dt)});
  const double e = s.wall_collision.e, r = 0.5 * s.particles.diameter_m;
  const auto start = Clock::now();
  Simulation sim(s);
  std::vector<double> apex;
  double highest = sim.particles().y[0] - r, last_vy = sim.particles().vy[0];
  while (apex.size() < 4 && sim.time() < 2.0) {
    sim.step();
    const double h = sim.particles().y[0] - r, vy = sim.particles().vy[0];
    highest = std::max(highest, h);
    if (last_vy > 0.0 && vy <= 0.0) {  // just past an apex
      apex.push_back(highest);
      highest = h;
    }
    if (last_vy < 0.0 && vy > 0.0) highest = h;  // a bounce: the next apex starts here
    last_vy = vy;
  }
  const double wall = seconds_since(start);
  double worst = 0.0;
  for (std::size_t k = 1; k < apex.size(); ++k) worst = std::max(worst, std::abs(apex[k] / apex[k - 1] / (e * e) - 1.0));
  return {"bouncing ball", "dt (s)", dt, worst, wall, dt == 1e-5};
}

// --- Plane Poiseuille flow (walls at x = 0 and W, periodic in y, a body force).
Point poiseuille(int nx, double tolerance) {
  GasGridSpec grid;
  grid.nx = nx;
  grid.ny = 4;
  grid.width_m = 0.01;
  grid.height_m = 0.002;
  using K = GasBoundaryKind;
  grid.sides = {GasSide{K::no_slip}, GasSide{K::no_slip}, GasSide{K::periodic}, GasSide{K::periodic}};
  GasProperties air;
  GasSolverSettings settings;
  settings.tolerance = tolerance;
  const auto start = Clock::now();
  GasSolver gas(grid, air, settings);
  const double g = 0.1, rho = air.density(), mu = air.viscosity_pa_s, w = grid.width_m;
  const double dt = 0.5 * gas.stable_dt();
  const double t_end = 6.0 * w * w / (std::numbers::pi * std::numbers::pi * mu / rho);
  for (double t = 0.0; t < t_end; t += dt) gas.step(dt, {0.0, g});
  const double wall = seconds_since(start);
  const double vmax = rho * g * w * w / (8.0 * mu);
  double worst = 0.0;
  for (int i = 0; i < nx; ++i) {
    const double x = (i + 0.5) * gas.dx();
    worst = std::max(worst, std::abs(gas.v()(i, 0) - rho * g * x * (w - x) / (2.0 * mu)) / vmax);
  }
  // The cells sweep runs at the default tolerance; the tolerance sweep at 16 cells.
  const bool cells_sweep = tolerance == GasSolverSettings{}.tolerance;
  return {"Poiseuille", cells_sweep ? "cells across" : "solver tolerance", cells_sweep ? double(nx) : tolerance,
          worst, wall, cells_sweep && nx == 16};
}

// --- A suspension held up by the gas: the pressure drop equals the weight of the solids.
Point suspension(const std::string& knob, double value) {
  auto scene = [&](std::uint64_t count) {
    Scene s = box(0.02, 0.3);
    s.domain.sides[static_cast<int>(Side::bottom)] = BoundaryKind::inflow;
    s.domain.sides[static_cast<int>(Side::top)] = BoundaryKind::outflow;
    RandomPlacement rp;
    rp.count = count;
    rp.temperature_m2_s2 = 0.01;
    s.particles.random = rp;
    s.seed = 3;
    s.gravity_m_s2 = {0.0, -9.81};
    s.particle_collision = s.wall_collision = {0.94, 0.28, 0.0};
    s.gas.enabled = true;
    s.gas.inflow_velocity_m_s = 3.3;
    s.gas.cells_x = 4;
    s.gas.cells_y = 60;
    if (knob == "dt (s)") s.dt_s = value;
    if (knob == "solver tolerance") s.gas.solver.tolerance = value;
    return s;
  };
  auto drop = [&](Simulation& sim, double& weight) {
    const double area = sim.scene().domain.width * sim.scene().particles.diameter_m;
    double dp = 0.0;
    weight = 0.0;
    int samples = 0;
    const auto every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(2e-3 / sim.scene().dt_s)));
    while (sim.time() < 1.0) {
      sim.step();
      if (sim.time() >= 0.4 && sim.steps() % every == 0) {
        dp += read_section(*sim.gas(), 0.0, sim.scene().domain.height).pressure_drop_pa;
        for (double mass : sim.particles().mass) weight += mass * 9.81 / area;
        ++samples;
      }
    }
    weight /= samples;
    return dp / samples;
  };
  const auto start = Clock::now();
  Simulation with(scene(150)), without(scene(1));
  double w1 = 0.0, w0 = 0.0;
  const double dp1 = drop(with, w1), dp0 = drop(without, w0);
  const double wall = seconds_since(start);
  return {"suspension pressure drop", knob, value, std::abs((dp1 - dp0) / (w1 - w0) - 1.0), wall,
          knob == "dt (s)" ? value == 1e-4 : value == GasSolverSettings{}.tolerance};
}

// --- The riser's lateral profile at 0.2 m (the teaching section, averaged over its second
// half) against a reference run at a quarter of the default dt and tolerance 1e-12.
std::vector<double> riser_profile(const std::vector<std::string>& overrides, double t_end, double& wall) {
  std::vector<std::string> o = overrides;
  o.push_back(fmt::format("time.end={}", t_end));
  o.push_back(fmt::format("statistics.average_from={}", 0.5 * t_end));
  const Scene s = load_scene(fs::path(RISER_PRESETS_DIR) / "riser-section.toml", o);
  const auto start = Clock::now();
  Simulation sim(s);
  std::vector<double> sum;
  int samples = 0;
  const auto every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(0.005 / s.dt_s)));
  while (sim.time() < t_end * (1.0 - 1e-12)) {
    sim.step();
    if (sim.time() >= 0.5 * t_end && sim.steps() % every == 0) {
      const auto prof = lateral_profile(*sim.gas(), 0.2);
      sum.resize(prof.size(), 0.0);
      for (std::size_t i = 0; i < prof.size(); ++i) sum[i] += prof[i];
      ++samples;
    }
  }
  wall = seconds_since(start);
  for (double& v : sum) v /= samples;
  return sum;
}

double profile_error(const std::vector<double>& p, const std::vector<double>& ref) {
  double num = 0.0, mean = 0.0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    num += (p[i] - ref[i]) * (p[i] - ref[i]);
    mean += ref[i];
  }
  mean /= static_cast<double>(ref.size());
  return std::sqrt(num / static_cast<double>(ref.size())) / mean;
}

std::vector<Point> accuracy_points(bool quick) {
  std::vector<Point> pts;
  auto note = [&](const Point& p) {
    fmt::print(stderr, "bench: {:<26} {:<20} {:>9.3g}  error {:9.2e}  {:8.3f} s\n", p.case_name, p.knob, p.value,
               p.error, p.wall_s);
    pts.push_back(p);
  };
  for (double dt : {2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5}) note(settling(dt));
  for (double c : {1.0, 1.5, 2.0, 3.0, 4.0}) note(haff("neighbour cell (d)", c, quick));
  for (double tc : {1e-8, 1e-7, 1e-6, 1e-5, 1e-4}) note(haff("collapse tc (s)", tc, quick));
  for (double dt : {1e-3, 1e-4, 1e-5, 1e-6}) note(bouncing_ball(dt));
  for (int nx : {4, 8, 16, 32}) note(poiseuille(nx, GasSolverSettings{}.tolerance));
  for (double tol : {1e-2, 1e-6, 1e-8, 1e-10}) note(poiseuille(16, tol));
  for (double dt : {4e-4, 2e-4, 1e-4, 5e-5}) note(suspension("dt (s)", dt));
  for (double tol : {1e-3, 1e-4, 1e-6, 1e-10}) note(suspension("solver tolerance", tol));
  const double t_end = quick ? 1.0 : 3.0;
  double wall = 0.0;
  const auto ref = riser_profile({"time.dt=6.25e-5", "gas.tolerance=1e-12"}, t_end, wall);
  fmt::print(stderr, "bench: riser reference (dt = 6.25e-5 s, tolerance 1e-12): {:.1f} s\n", wall);
  for (double dt : {2.5e-4, 1.25e-4}) {
    const auto p = riser_profile({fmt::format("time.dt={}", dt)}, t_end, wall);
    note({"riser profile at 0.2 m", "dt (s)", dt, profile_error(p, ref), wall, dt == 2.5e-4});
  }
  for (double tol : {1e-4, 1e-6, 1e-10}) {
    const auto p = riser_profile({fmt::format("gas.tolerance={}", tol)}, t_end, wall);
    note({"riser profile at 0.2 m", "solver tolerance", tol, profile_error(p, ref), wall,
          tol == GasSolverSettings{}.tolerance});
  }
  return pts;
}

void write_accuracy(const fs::path& dir, const std::vector<Point>& pts) {
  std::string csv = "case,knob,value,error,wall_s,default\n", md;
  md += "| case | knob | value | error | wall s | |\n|---|---|---:|---:|---:|---|\n";
  for (const Point& p : pts) {
    csv += fmt::format("{},{},{:.6g},{:.6g},{:.6g},{}\n", p.case_name, p.knob, p.value, p.error, p.wall_s,
                       p.is_default ? 1 : 0);
    md += fmt::format("| {} | {} | {:.3g} | {:.2e} | {:.3f} | {} |\n", p.case_name, p.knob, p.value, p.error,
                      p.wall_s, p.is_default ? "default" : "");
  }
  write_file_atomically(dir / "accuracy.csv", csv);
  write_file_atomically(dir / "accuracy.md", md);
#ifdef RISER_WITH_RENDER
  // Error against cost, one curve per case and knob, in decades (VTK 9.1's log axes drop
  // the lines of a chart, so the logarithms are plotted on linear axes).
  render::ChartSpec spec;
  spec.title = "Error against run time (each curve sweeps one knob; decades on both axes)";
  spec.x_label = "log10 wall time (s)";
  spec.y_label = "log10 relative error";
  spec.y_from_zero = false;
  spec.legend = render::ChartSpec::Corner::bottom_left;
  for (const Point& p : pts) {
    const std::string label = p.case_name + ": " + p.knob;
    auto it = std::find_if(spec.curves.begin(), spec.curves.end(), [&](const auto& c) { return c.label == label; });
    if (it == spec.curves.end()) {
      spec.curves.push_back({label, {}, {}, {}});
      it = spec.curves.end() - 1;
    }
    it->x.push_back(std::log10(std::max(p.wall_s, 1e-4)));
    it->y.push_back(std::log10(std::max(p.error, 1e-16)));
  }
  render::OsmesaWindow window(1200, 800);
  render::write_png(dir / "accuracy.png", render::chart_image(window.window(), spec));
#endif
}

// --- The riser with each feature off in turn: the stage profile of each variant.
struct Variant {
  std::string name;
  std::vector<std::string> overrides;
};

int features(const BenchOptions& o) {
  const fs::path dir = o.out;
  fs::create_directories(dir);
  // From the lift preset (every force on), a riser already full of particles: the first
  // 0.5 s fill it, then o.steps steps are timed.
  const std::vector<Variant> variants = {
      {"everything on (drag, both lifts, torque, friction, two-way)", {}},
      {"no Magnus lift", {"forces.magnus_lift=false"}},
      {"no shear lift", {"forces.shear_lift=false"}},
      {"no fluid torque", {"forces.fluid_torque=false"}},
      {"no lifts, no torque (gradients skipped)", {"forces.magnus_lift=false", "forces.shear_lift=false", "forces.fluid_torque=false"}},
      {"... and no friction (spins skipped)", {"forces.magnus_lift=false", "forces.shear_lift=false", "forces.fluid_torque=false", "collision.mu=0", "collision.wall.mu=0"}},
      {"... and one-way coupling (no reaction)", {"forces.magnus_lift=false", "forces.shear_lift=false", "forces.fluid_torque=false", "collision.mu=0", "collision.wall.mu=0", "forces.two_way=false"}},
  };
  std::string md = "| variant | ms / step | stages (ms / step) |\n|---|---:|---|\n";
  std::string csv = "variant,stage,ms_per_step\n";
  for (const Variant& v : variants) {
    std::vector<std::string> ov = v.overrides;
    ov.push_back("engine.threads=0");
    const Scene s = load_scene(fs::path(RISER_PRESETS_DIR) / "riser-non-ideal-lift.toml", ov);
    Simulation sim(s);
    sim.run_until(0.5);
    const StageProfile before = sim.profile();
    const auto start = Clock::now();
    for (int k = 0; k < o.steps; ++k) sim.step();
    const double wall = seconds_since(start);
    std::string stages;
    for (std::size_t i = 0; i < sim.profile().names().size(); ++i) {
      const double prior = i < before.seconds().size() ? before.seconds()[i] : 0.0;
      const double ms = 1e3 * (sim.profile().seconds()[i] - prior) / o.steps;
      stages += fmt::format("{}{} {:.3f}", stages.empty() ? "" : ", ", sim.profile().names()[i], ms);
      csv += fmt::format("{},{},{:.6g}\n", v.name, sim.profile().names()[i], ms);
    }
    md += fmt::format("| {} | {:.3f} | {} |\n", v.name, 1e3 * wall / o.steps, stages);
    fmt::print(stderr, "bench: {:<58} {:7.3f} ms/step  ({} particles)\n", v.name, 1e3 * wall / o.steps,
               sim.particles().size());
  }
  write_file_atomically(dir / "features.csv", csv);
  write_file_atomically(dir / "features.md", md);
  fmt::print(stderr, "bench: wrote {}\n", (dir / "features.md").string());
  return 0;
}

}  // namespace

CLI::App* add_bench_command(CLI::App& app, BenchOptions& o) {
  CLI::App* cmd = app.add_subcommand("bench", "Benchmarks: run time against error, and against the features used");
  cmd->add_option("kind", o.kind, "accuracy | features")->required()->check(CLI::IsMember({"accuracy", "features"}));
  cmd->add_option("--out", o.out, "Directory for the tables (and the plot)");
  cmd->add_flag("--quick", o.quick, "accuracy: smaller cases (a smoke run)");
  cmd->add_option("--steps", o.steps, "features: steps timed per variant")->check(CLI::Range(10, 1000000));
  return cmd;
}

int run_bench(const BenchOptions& o) {
  if (o.kind == "features") return features(o);
  const fs::path dir = o.out;
  fs::create_directories(dir);
  const auto pts = accuracy_points(o.quick);
  write_accuracy(dir, pts);
  fmt::print(stderr, "bench: wrote {}, {}{}\n", (dir / "accuracy.csv").string(), (dir / "accuracy.md").string(),
#ifdef RISER_WITH_RENDER
             ", " + (dir / "accuracy.png").string()
#else
             std::string()
#endif
  );
  return 0;
}

}  // namespace riser::app
