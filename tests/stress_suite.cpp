// The stress suite (issue 7, docs/stability.md): a matrix of collision parameters, gas
// speeds, dense and packed states, a large system and dt from very small to the largest a
// scene accepts. After every step of every case: no overlap deeper than 1e-9 d, nothing
// non-finite, no particle outside the domain, the particle count equal to initial + fed -
// removed, and no energy growth where physics forbids it. A case may stop only with a
// StepFailure that names the instability, never with garbage.
//
// RISER_STRESS_STEPS multiplies the number of steps (make test-stress: 20); RISER_STRESS_REPORT
// names a Markdown file that receives one table row per case.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "engine/diagnostics.hpp"
#include "engine/event_driver.hpp"
#include "engine/scene_loader.hpp"
#include "engine/simulation.hpp"
#include "engine/stability.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

namespace fs = std::filesystem;

int step_multiplier() {
  const char* m = std::getenv("RISER_STRESS_STEPS");
  return m ? std::max(1, std::atoi(m)) : 1;
}

// Deepest pair overlap through a grid of cells one diameter wide (all pairs would take
// hours at 1e5 particles), the particles sorted by cell; walls and periodic images as in
// measure_overlap.
double deepest_pair_overlap(const ParticleArrays& p, const Domain& d) {
  double rmax = 0.0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  if (p.size() < 2000 || rmax == 0.0) return measure_overlap(p, d).max_depth_m;
  const double h = 2.0 * rmax;
  const int nx = std::max(1, static_cast<int>(d.width / h)), ny = std::max(1, static_cast<int>(d.height / h));
  auto cell_of = [&](std::size_t k) {
    const int i = std::clamp(static_cast<int>(p.x[k] / d.width * nx), 0, nx - 1);
    const int j = std::clamp(static_cast<int>(p.y[k] / d.height * ny), 0, ny - 1);
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i);
  };
  const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  std::vector<std::size_t> start(cells + 1, 0), order(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) ++start[cell_of(k) + 1];
  for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < p.size(); ++k) order[fill[cell_of(k)]++] = k;
  double worst = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    const std::size_t c = cell_of(a);
    const int i = static_cast<int>(c % static_cast<std::size_t>(nx)), j = static_cast<int>(c / static_cast<std::size_t>(nx));
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int ni = i + di, nj = j + dj;
        if (ni < 0 || nj < 0 || ni >= nx || nj >= ny) continue;
        const std::size_t n = static_cast<std::size_t>(nj) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ni);
        for (std::size_t q = start[n]; q < start[n + 1]; ++q) {
          const std::size_t b = order[q];
          if (b <= a) continue;
          const double dist = std::hypot(p.x[a] - p.x[b], p.y[a] - p.y[b]);
          worst = std::max(worst, p.radius[a] + p.radius[b] - dist);
        }
      }
  }
  return worst;
}

struct CaseResult {
  std::string name;
  std::uint64_t steps = 0;
  std::size_t particles = 0;
  double worst_overlap_d = 0.0;
  double worst_energy_growth = 0.0;  // relative, where it must not grow
  std::string stopped;              // the StepFailure, if one stopped the case
};

std::vector<CaseResult>& report() {
  static std::vector<CaseResult> rows;
  return rows;
}

class ReportWriter : public ::testing::Environment {
 public:
  void TearDown() override {
    const char* path = std::getenv("RISER_STRESS_REPORT");
    if (!path) return;
    // ctest runs each case in its own process: append, with the header once.
    const bool fresh = !fs::exists(path) || fs::file_size(path) == 0;
    std::ofstream out(path, std::ios::app);
    if (fresh) out << "| case | steps | particles | deepest overlap / d | energy growth | outcome |\n|---|---|---|---|---|---|\n";
    for (const CaseResult& r : report())
      out << fmt::format("| {} | {} | {} | {:.2g} | {} | {} |\n", r.name, r.steps, r.particles, r.worst_overlap_d,
                         r.worst_energy_growth < 0.0 ? std::string("not bounded") : fmt::format("{:.1e}", r.worst_energy_growth),
                         r.stopped.empty() ? "clean" : "stopped: " + r.stopped.substr(0, 90) + "...");
  }
};
const auto* const kReportWriter = ::testing::AddGlobalTestEnvironment(new ReportWriter);

// Runs `steps` steps of `scene`, checking the invariants after each. energy_bound: no gas,
// so the particles' energy may not grow beyond what the step's scheme and the walls allow
// (StepEnergy below). may_stop: a StepFailure is acceptable (a dt at the edge of
// stability), provided it explains itself. A failed invariant ends the case (the rest would
// only repeat it).
#define STRESS_CHECK(cond, message)        \
  if (!(cond)) {                           \
    ADD_FAILURE() << name << ": " << message; \
    res.stopped = "invariant failed";      \
    report().push_back(res);               \
    return res;                            \
  }

// The energy the step keeps, and the most the walls may add to it. The step kicks every
// velocity by g dt and then flies straight (MODEL.md 3), so E = kinetic + potential falls
// by m |g|^2 dt^2 / 2 a particle per step in free flight and jumps at a bounce; the shadow
// energy H = E + dt m (g . v) / 2 is exactly constant in free flight. Pair collisions
// conserve momentum, so they change H by their loss of kinetic energy alone (<= 0). A wall
// collision at time t1 within the step, impulse J, changes H by its loss plus
// (g . J)(t1 - dt / 2), at most |g| dt |J| / 2 in either sign, and |J| <= 2 m s for a
// particle whose kinetic energy (with spin) is m s^2 / 2: no particle can hold more than
// the whole kinetic energy after the kick, which collisions never raise. So per step
//   H_after - H_before <= |g| dt n_wall m_max s_max + round-off.
struct StepEnergy {
  static double shadow(const ParticleArrays& p, Vec2 g, double dt) {
    const EnergyMomentum em = measure_energy_momentum(p);
    return em.total_j() + potential_energy(p, g) + 0.5 * dt * (g.x * em.momentum.x + g.y * em.momentum.y);
  }
  // The largest increase of H the walls may give in the coming step.
  static double wall_allowance(const ParticleArrays& p, Vec2 g, double dt, std::uint64_t wall_collisions) {
    if (wall_collisions == 0 || p.size() == 0) return 0.0;
    const EnergyMomentum em = measure_energy_momentum(p);
    const double g2 = g.x * g.x + g.y * g.y;
    const double kicked = em.total_j() + dt * (g.x * em.momentum.x + g.y * em.momentum.y) + 0.5 * em.mass_kg * g2 * dt * dt;
    const auto [m_min, m_max] = std::minmax_element(p.mass.begin(), p.mass.end());
    const double s_max = std::sqrt(2.0 * std::max(kicked, 0.0) / *m_min);
    return std::sqrt(g2) * dt * static_cast<double>(wall_collisions) * *m_max * s_max;
  }
};

CaseResult stress(const std::string& name, const Scene& scene, std::uint64_t steps, bool energy_bound, bool may_stop) {
  CaseResult res;
  res.name = name;
  res.worst_energy_growth = energy_bound ? 0.0 : -1.0;
  Simulation sim(scene);
  const double d = scene.particles.diameter_m;
  const std::size_t initial = sim.particles().size();
  const Vec2 g = scene.gravity_m_s2;
  double energy = StepEnergy::shadow(sim.particles(), g, scene.dt_s);
  for (std::uint64_t k = 0; k < steps; ++k) {
    const std::uint64_t wall_collisions_before = sim.event_counters().collisions_pw;
    // Known only after the step: computed from the state before it, with the step's count.
    const ParticleArrays before = energy_bound && (g.x != 0.0 || g.y != 0.0) ? sim.particles() : ParticleArrays{};
    try {
      sim.step();
    } catch (const StepFailure& e) {
      res.stopped = e.what();
      EXPECT_TRUE(may_stop) << name << ": step " << k << " failed: " << e.what();
      EXPECT_NE(res.stopped.find("t = "), std::string::npos) << "the diagnostic says when: " << e.what();
      break;
    }
    ++res.steps;
    const ParticleArrays& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      STRESS_CHECK(std::isfinite(p.x[i]) && std::isfinite(p.y[i]) && std::isfinite(p.vx[i]) &&
                       std::isfinite(p.vy[i]) && std::isfinite(p.omega[i]),
                   "particle " << p.id[i] << " not finite at step " << k);
    STRESS_CHECK(p.size() + sim.particles_removed() == initial + sim.particles_fed(), "mass balance, step " << k);
    STRESS_CHECK(count_outside(p, scene.domain, 1e-9 * d) == 0, "outside the domain at step " << k);
    const double overlap = deepest_pair_overlap(p, scene.domain);
    res.worst_overlap_d = std::max(res.worst_overlap_d, overlap / d);
    STRESS_CHECK(overlap <= 1e-9 * d, "overlap " << overlap / d << " d at step " << k);
    if (const GasSolver* gas = sim.gas()) {
      for (double v : gas->pressure().values()) STRESS_CHECK(std::isfinite(v), "gas pressure, step " << k);
    }
    if (energy_bound) {
      const double now = StepEnergy::shadow(p, g, scene.dt_s);
      const double allowed = StepEnergy::wall_allowance(before, g, scene.dt_s,
                                                        sim.event_counters().collisions_pw - wall_collisions_before);
      // Round-off of the sums: 1e-12 relative per step; growth is counted beyond what the
      // walls may give.
      const double growth = (now - energy - allowed) / std::max(std::abs(energy), 1e-300);
      res.worst_energy_growth = std::max(res.worst_energy_growth, growth);
      STRESS_CHECK(growth <= 1e-12, "energy grew by " << growth << " beyond the walls' allowance at step " << k);
      energy = now;
    }
  }
  res.particles = sim.particles().size();
  report().push_back(res);
  return res;
}

const fs::path kData = RISER_TEST_DATA_DIR;

// --- The collision matrix: e x mu, in a walled box under gravity without gas (energy may
// only fall) and in the mini riser at three gas speeds.

struct CollisionCase {
  double e, mu;
};
class StressCollisions : public ::testing::TestWithParam<CollisionCase> {};

TEST_P(StressCollisions, WalledBoxWithoutGravity) {
  // No external force: collisions may only keep (e = 1, mu = 0) or lose energy.
  const auto [e, mu] = GetParam();
  Scene s = test::walled_box(0.01, 0.01);
  test::random_gas(s, 0.3, 0.05);
  s.dt_s = 1e-4;
  s.particle_collision = {e, mu, 0.0};
  s.wall_collision = {e, mu, 0.0};
  stress(fmt::format("box, e = {}, mu = {}", e, mu), s, 200 * step_multiplier(), true, false);
}

// Lasting contact (a bed settled under gravity) is where inelastic collapse lives: with
// the default tc = 1e-7 s such a bed may need more events per step than the cap (at low e
// within 0.1 s, with friction even at e = 1 within 0.3 s), and then the step must stop
// saying to raise collision.tc. The suite takes
// the advice, ten times larger each time up to 1e-4 s (one step), and one of those runs
// must reach the end clean.
void settle_or_follow_the_advice(const std::string& name, Scene s, std::uint64_t steps) {
  // A cap of 2e5 events (a step of these beds needs about 1e3) ends a collapsing step
  // sooner than the default 1e6 + 2000 N would.
  s.engine.max_events_per_step = 200000;
  CaseResult run = stress(name, s, steps, true, true);
  for (double tc = 1e-6; !run.stopped.empty() && tc <= 1e-4 * (1 + 1e-9); tc *= 10.0) {
    EXPECT_NE(run.stopped.find("raise collision.tc"), std::string::npos) << run.stopped;
    s.remedy.tc_s = tc;
    run = stress(fmt::format("{}, tc = {:g} s", name, tc), s, steps, true, tc < 1e-4);
  }
  EXPECT_TRUE(run.stopped.empty()) << name << ": no tc up to 1e-4 s settles it";
}

TEST_P(StressCollisions, WalledBoxUnderGravity) {
  // Under gravity the kick-drift step's energy E jumps at a bounce; its shadow energy is
  // bounded (StepEnergy); the particles settle into a bed.
  const auto [e, mu] = GetParam();
  Scene s = test::walled_box(0.01, 0.01);
  test::random_gas(s, 0.3, 0.05);
  s.gravity_m_s2 = {0.0, -9.81};
  s.dt_s = 1e-4;
  s.particle_collision = {e, mu, 0.0};
  s.wall_collision = {e, mu, 0.0};
  settle_or_follow_the_advice(fmt::format("box under gravity, e = {}, mu = {}", e, mu), s, 300 * step_multiplier());
}

TEST_P(StressCollisions, RiserAtThreeGasSpeeds) {
  const auto [e, mu] = GetParam();
  for (double u : {0.0, 5.0, 20.0}) {
    const Scene s = load_scene(kData / "mini-riser.toml",
                               {fmt::format("collision.e={}", e), fmt::format("collision.mu={}", mu),
                                fmt::format("collision.wall.e={}", e), fmt::format("collision.wall.mu={}", mu),
                                fmt::format("gas.inflow_velocity={}", u), "feed.mass_flux=25"});
    stress(fmt::format("mini riser, e = {}, mu = {}, {} m/s", e, mu, u), s, 100 * step_multiplier(), false, false);
  }
}

INSTANTIATE_TEST_SUITE_P(Matrix, StressCollisions,
                         ::testing::Values(CollisionCase{0.0, 0.0}, CollisionCase{0.0, 0.28}, CollisionCase{0.0, 1.0},
                                           CollisionCase{0.5, 0.0}, CollisionCase{0.5, 0.28}, CollisionCase{0.5, 1.0},
                                           CollisionCase{0.94, 0.0}, CollisionCase{0.94, 0.28},
                                           CollisionCase{0.94, 1.0}, CollisionCase{1.0, 0.0},
                                           CollisionCase{1.0, 0.28}, CollisionCase{1.0, 1.0}));

// --- Dense and packed states.

TEST(StressStates, SettledDenseBed) {
  for (const char* e : {"0.9", "0"}) {
    Scene s = load_scene(kData / "settled-bed.toml", {std::string("collision.e=") + e,
                                                             std::string("collision.wall.e=") + e});
    settle_or_follow_the_advice(std::string("settled bed, e = ") + e, s, 500 * step_multiplier());
  }
}

TEST(StressStates, PackedInletFedFarAboveCapacity) {
  // 40 times the paper's solids flux into a short riser: the feed cannot place them all
  // and carries the remainder; nothing may overlap or leak.
  const Scene s = load_scene(kData / "mini-riser.toml", {"feed.mass_flux=1000"});
  const CaseResult r = stress("packed inlet, 1000 kg/m2 s", s, 200 * step_multiplier(), false, false);
  EXPECT_GT(r.particles, 300u);
}

// The paper's riser fed at two, four and eight times its solids flux, for the three
// collision settings of its Table 3 (issue 35): such risers make dense clusters, falling
// along the walls with non-ideal collisions, which the gas-particle coupling must hold.
// Each starts filled at the uniform-flow solids fraction of its flux (MODEL.md 9:
// G / (rho_p v_s), v_s = 1.42 m/s; the slab's area fraction is 3/2 of it), rising at v_s,
// so that the dense state comes within the suite's 0.1 s; make test-stress runs them the
// 5 s of the issue.
// A diagnostic stop is a failure here: these are scenes of ordinary physics.
struct FedRiserCase {
  double flux;
  const char* preset;
};
class StressFedRisers : public ::testing::TestWithParam<FedRiserCase> {};

TEST_P(StressFedRisers, RunsWithoutStopOrOverlap) {
  const auto [flux, preset] = GetParam();
  const double area_fraction = 1.5 * flux / (2620.0 * 1.42);
  const Scene s = load_scene(fs::path(RISER_PRESETS_DIR) / (std::string(preset) + ".toml"),
                             {fmt::format("feed.mass_flux={}", flux), "particles.random.temperature=0.01",
                              fmt::format("particles.random.area_fraction={}", area_fraction),
                              "particles.random.mean_velocity=[0.0, 1.42]", "engine.threads=1"});
  const double seconds = step_multiplier() > 1 ? 5.0 : 0.1;
  const auto steps = static_cast<std::uint64_t>(std::llround(seconds / s.dt_s));
  const CaseResult r = stress(fmt::format("{}, {} kg/m2 s", preset, flux), s, steps, false, false);
  EXPECT_TRUE(r.stopped.empty()) << r.stopped;
}

INSTANTIATE_TEST_SUITE_P(
    Fluxes, StressFedRisers,
    ::testing::Values(FedRiserCase{50.0, "riser-non-ideal"}, FedRiserCase{50.0, "riser-ideal"},
                      FedRiserCase{50.0, "riser-ideal-particles-non-ideal-walls"},
                      FedRiserCase{100.0, "riser-non-ideal"}, FedRiserCase{100.0, "riser-ideal"},
                      FedRiserCase{100.0, "riser-ideal-particles-non-ideal-walls"},
                      FedRiserCase{200.0, "riser-non-ideal"}, FedRiserCase{200.0, "riser-ideal"},
                      FedRiserCase{200.0, "riser-ideal-particles-non-ideal-walls"}));

TEST(StressStates, DenseBedInAStrongInflow) {
  const Scene s = load_scene(kData / "packed-inflow.toml");
  stress("packed bed, 5 m/s inflow", s, 100 * step_multiplier(), false, false);
}

TEST(StressStates, HundredThousandParticles) {
  Scene s = test::walled_box(0.25, 0.25);
  test::random_gas(s, 0.3, 0.01);
  s.dt_s = 1e-4;
  s.particle_collision = {0.9, 0.28, 0.0};
  const CaseResult r = stress("1e5 particles, e = 0.9", s, 10 * step_multiplier(), true, false);
  EXPECT_GT(r.particles, 95000u);
}

// --- dt from very small to the largest the scene accepts.

TEST(StressDt, FromVerySmallToTheLargestAccepted) {
  const fs::path scene = kData / "packed-inflow.toml";
  const Scene base = load_scene(scene, {"gas.inflow_velocity=1.0"});
  double largest = 1e300;
  for (const auto& l : {gas_dt_limit(base)})
    if (l) largest = std::min(largest, l->max_dt_s);
  ASSERT_LT(largest, 1e300);
  EXPECT_THROW(load_scene(scene, {"gas.inflow_velocity=1.0", fmt::format("time.dt={:.17g}", largest * 1.01)}),
               SceneError)
      << "above the limit must be refused at load time";
  for (double dt : {1e-6, 1e-5, 1e-4, largest * 0.999}) {
    const Scene s = load_scene(scene, {"gas.inflow_velocity=1.0", fmt::format("time.dt={:.17g}", dt)});
    // The drag is implicit: the packed bed holds at every dt the gas accepts.
    const auto steps = static_cast<std::uint64_t>(std::ceil(0.01 * step_multiplier() / dt));
    const CaseResult r = stress(fmt::format("packed bed, 1 m/s, dt = {:.3g} s", dt), s, std::min<std::uint64_t>(steps, 2000), false,
                                false);
    EXPECT_TRUE(r.stopped.empty()) << r.stopped;
  }
}

}  // namespace
}  // namespace riser
