// The event-driven engine: against a brute-force all-pairs reference, and the invariants
// MODEL.md 2 lists (energy, momentum, no overlap, a finished step every step).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/collision_model.hpp"
#include "engine/collision_time.hpp"
#include "engine/diagnostics.hpp"
#include "engine/run_recorder.hpp"
#include "engine/simulation.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

// The simplest correct event-driven code: all pairs, everything synchronised, one event at
// a time. Slow, obviously right, and sharing only the collision kernel with the engine.
void reference_advance(ParticleArrays& p, const Scene& s, double t_end, std::uint64_t& events) {
  const Domain& d = s.domain;
  const int n = static_cast<int>(p.size());
  double t = 0.0;
  while (true) {
    double best = kNever;
    int a = -1, b = -1, wall = -1;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        double rx = p.x[i] - p.x[j], ry = p.y[i] - p.y[j];
        if (d.periodic_x()) rx -= d.width * std::nearbyint(rx / d.width);
        if (d.periodic_y()) ry -= d.height * std::nearbyint(ry / d.height);
        const double tc = pair_contact_time(rx, ry, p.vx[i] - p.vx[j], p.vy[i] - p.vy[j],
                                            p.radius[i] + p.radius[j]);
        if (tc < best) best = tc, a = i, b = j, wall = -1;
      }
      const double tw[4] = {
          d.reflects(Side::left) ? wall_contact_time(p.x[i], p.vx[i], p.radius[i], 0, false) : kNever,
          d.reflects(Side::right) ? wall_contact_time(p.x[i], p.vx[i], p.radius[i], d.width, true) : kNever,
          d.reflects(Side::bottom) ? wall_contact_time(p.y[i], p.vy[i], p.radius[i], 0, false) : kNever,
          d.reflects(Side::top) ? wall_contact_time(p.y[i], p.vy[i], p.radius[i], d.height, true) : kNever};
      for (int k = 0; k < 4; ++k)
        if (tw[k] < best) best = tw[k], a = i, b = -1, wall = k;
    }
    const double step = std::min(best, t_end - t);
    for (int i = 0; i < n; ++i) {
      p.x[i] += p.vx[i] * step;
      p.y[i] += p.vy[i] * step;
    }
    t += step;
    if (best > step || a < 0) return;
    ++events;
    if (b >= 0) {
      double rx = p.x[b] - p.x[a], ry = p.y[b] - p.y[a];
      if (d.periodic_x()) rx -= d.width * std::nearbyint(rx / d.width);
      if (d.periodic_y()) ry -= d.height * std::nearbyint(ry / d.height);
      const double dist = std::hypot(rx, ry);
      SphereState sa{{p.vx[a], p.vy[a]}, p.omega[a], p.radius[a], p.mass[a], p.inertia[a]};
      SphereState sb{{p.vx[b], p.vy[b]}, p.omega[b], p.radius[b], p.mass[b], p.inertia[b]};
      collide_spheres(sa, sb, {rx / dist, ry / dist}, s.particle_collision);
      p.vx[a] = sa.v.x, p.vy[a] = sa.v.y, p.omega[a] = sa.omega;
      p.vx[b] = sb.v.x, p.vy[b] = sb.v.y, p.omega[b] = sb.omega;
    } else {
      const Vec2 normals[4] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
      SphereState sa{{p.vx[a], p.vy[a]}, p.omega[a], p.radius[a], p.mass[a], p.inertia[a]};
      collide_wall(sa, normals[wall], s.wall_collision);
      p.vx[a] = sa.v.x, p.vy[a] = sa.v.y, p.omega[a] = sa.omega;
    }
  }
}

struct ReferenceCase {
  bool periodic;
  double cell_factor;
  bool gravity;  // velocities changed every step: pruned steps, which cross no cells
};

class AgainstReference : public ::testing::TestWithParam<ReferenceCase> {};

TEST_P(AgainstReference, SameTrajectoriesAsAllPairsCode) {
  const auto param = GetParam();
  Scene s = param.periodic ? test::periodic_box(0.006, 0.005) : test::walled_box(0.006, 0.005);
  test::random_gas(s, 0.25, 0.05);
  s.particle_collision = {0.9, 0.3, 0.1};
  s.wall_collision = {0.8, 0.2, 0.0};
  s.remedy.model = CollapseModel::none;  // the reference has no remedy
  s.engine.cell_size_m = param.cell_factor * s.particles.diameter_m;
  s.dt_s = 1e-3;
  if (param.gravity) s.gravity_m_s2 = {0.0, -9.81};
  Simulation sim(s);
  ParticleArrays ref = sim.particles();
  const int n = static_cast<int>(ref.size());
  ASSERT_GT(n, 20);
  std::uint64_t ref_events = 0;
  // Short enough that round-off, amplified at each collision, stays far below tolerance.
  const int steps = 4;
  for (int k = 1; k <= steps; ++k) {
    sim.step();
    // MODEL.md 3: the external forces' velocity update, then the free flight.
    for (int i = 0; i < n; ++i) ref.vy[i] += s.gravity_m_s2.y * s.dt_s;
    reference_advance(ref, s, s.dt_s, ref_events);
  }
  const auto& c = sim.event_counters();
  EXPECT_EQ(c.collisions_pp + c.collisions_pw, ref_events);
  // Those that left through a periodic side came back in on the other.
  EXPECT_EQ(count_outside(sim.particles(), s.domain, 1e-12), 0);
  EXPECT_GT(ref_events, 20u);
  const double tol = 1e-9 * s.particles.diameter_m;
  // The engine reorders slots for locality: compare particle by id.
  const auto& q = sim.particles();
  std::vector<int> slot(n);
  for (int k = 0; k < n; ++k) slot[q.id[k]] = k;
  for (int r = 0; r < n; ++r) {
    const int i = slot[ref.id[r]];
    double dx = q.x[i] - ref.x[r], dy = q.y[i] - ref.y[r];
    if (s.domain.periodic_x()) dx -= s.domain.width * std::nearbyint(dx / s.domain.width);
    if (s.domain.periodic_y()) dy -= s.domain.height * std::nearbyint(dy / s.domain.height);
    EXPECT_NEAR(dx, 0.0, tol) << r;
    EXPECT_NEAR(dy, 0.0, tol) << r;
    EXPECT_NEAR(q.vx[i], ref.vx[r], 1e-9) << r;
    EXPECT_NEAR(q.vy[i], ref.vy[r], 1e-9) << r;
    EXPECT_NEAR(q.omega[i], ref.omega[r], 1e-5) << r;
  }
}

// With cells of one diameter a particle's searches within a pruned step reach beyond its
// 3 x 3 block (it flies about 0.4 d per step here), so those cases test the wider search.
INSTANTIATE_TEST_SUITE_P(Boundaries, AgainstReference,
                         ::testing::Values(ReferenceCase{false, 1.0, false}, ReferenceCase{true, 1.0, false},
                                           ReferenceCase{false, 2.5, false}, ReferenceCase{true, 1.7, false},
                                           ReferenceCase{false, 1.0, true}, ReferenceCase{true, 1.0, true},
                                           ReferenceCase{false, 2.5, true}, ReferenceCase{true, 3.0, true}));

TEST(EventDriver, ElasticSmoothWalledBoxKeepsEnergyOver1e5Collisions) {
  Scene s = test::walled_box(0.02, 0.02);
  test::random_gas(s, 0.2, 0.5);
  s.particle_collision = s.wall_collision = {1.0, 0.0, 0.0};
  s.dt_s = 1e-3;
  Simulation sim(s);
  const double e0 = measure_energy_momentum(sim.particles()).total_j();
  while (sim.event_counters().collisions_pp + sim.event_counters().collisions_pw < 100000) sim.step();
  const double e1 = measure_energy_momentum(sim.particles()).total_j();
  EXPECT_NEAR(e1 / e0, 1.0, 1e-12);
  EXPECT_LE(measure_overlap(sim.particles(), s.domain).max_depth_m, 1e-9 * s.particles.diameter_m);
}

TEST(EventDriver, PeriodicBoxConservesMomentumAndNeverGainsEnergy) {
  Scene s = test::periodic_box(0.02, 0.02);
  test::random_gas(s, 0.3, 0.5);
  s.particle_collision = {0.8, 0.4, 0.0};
  s.dt_s = 1e-3;
  Simulation sim(s);
  auto em0 = measure_energy_momentum(sim.particles());
  const double pscale = em0.mass_kg * std::sqrt(2 * 0.5);
  double e_prev = em0.total_j();
  for (int k = 0; k < 200; ++k) {
    sim.step();
    const auto em = measure_energy_momentum(sim.particles());
    ASSERT_LE(em.total_j(), e_prev * (1 + 1e-12)) << k;
    e_prev = em.total_j();
    EXPECT_NEAR(em.momentum.x, em0.momentum.x, 1e-12 * pscale);
    EXPECT_NEAR(em.momentum.y, em0.momentum.y, 1e-12 * pscale);
  }
  EXPECT_GT(sim.event_counters().collisions_pp, 10000u);
}

TEST(EventDriver, NoOverlapInLongDenseRuns) {
  // A dense (area fraction 0.6), frictional, inelastic gas in a closed box: the hard case
  // for round-off. Overlap and containment are measured after every step.
  Scene s = test::walled_box(0.01, 0.01);
  test::random_gas(s, 0.6, 0.5);
  s.particle_collision = {0.9, 0.3, 0.0};
  s.wall_collision = {0.9, 0.5, 0.0};
  s.dt_s = 1e-4;
  Simulation sim(s);
  const double d = s.particles.diameter_m;
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    worst = std::max(worst, measure_overlap(sim.particles(), s.domain).max_depth_m);
    ASSERT_EQ(count_outside(sim.particles(), s.domain, 1e-12), 0);
  }
  EXPECT_LE(worst, 1e-9 * d);
  EXPECT_GT(sim.event_counters().collisions_pp, 20 * sim.particles().size());
}

TEST(EventDriver, SameSceneAndSeedGiveIdenticalResults) {
  Scene s = test::periodic_box(0.01, 0.01);
  test::random_gas(s, 0.3, 0.5);
  s.particle_collision = {0.9, 0.28, 0.0};
  s.seed = 42;
  Simulation a(s), b(s);
  for (int k = 0; k < 100; ++k) {
    a.step();
    b.step();
  }
  EXPECT_EQ(particles_csv(a.particles()), particles_csv(b.particles()));
  s.seed = 43;
  Simulation c(s);
  for (int k = 0; k < 100; ++k) c.step();
  EXPECT_NE(particles_csv(a.particles()), particles_csv(c.particles()));
}

// The largest distance between the places of each particle (by id) in two runs.
double largest_separation(const ParticleArrays& a, const ParticleArrays& b) {
  std::vector<std::size_t> slot_of(a.size() + b.size() + 1);
  for (std::size_t k = 0; k < b.size(); ++k) slot_of[b.id[k]] = k;
  double worst = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const std::size_t j = slot_of[a.id[k]];
    worst = std::max(worst, std::hypot(a.x[k] - b.x[j], a.y[k] - b.y[j]));
  }
  return worst;
}

TEST(EventDriver, PrunedStepsCrossNoCellsAndFindWhatFullSearchesFind) {
  // Gravity changes every velocity every step, so each rebuild predicts only what can
  // happen before the step ends, and the step crosses no cells: every particle stays on
  // the list of its place at the rebuild and each search reaches as far as anyone can fly
  // by the step's end. Against full rebuilds, which cross cells: the same collisions and
  // walls, the places apart by round-off only (a flight goes in one piece, not from
  // crossing to crossing), for as long as the collisions do not amplify it much.
  Scene s = test::walled_box(0.01, 0.01);
  test::random_gas(s, 0.2, 100.0);
  s.gravity_m_s2 = {0.0, -9.81};
  s.particle_collision = {0.9, 0.28, 0.0};
  s.wall_collision = {0.8, 0.3, 0.0};
  // Cells of 4 d and steps in which a particle flies up to about 2 d (10 m/s): some
  // neighbour cells are out of reach and some are not, some searches reach beyond the
  // 3 x 3 block, and a reach that left out the speeds misses collisions here.
  s.engine.cell_size_m = 4.0 * s.particles.diameter_m;
  s.dt_s = 1e-4;
  // A pruned rebuild tests each pair once and offers the time to both particles, across
  // the threads' ranges too: two threads must give what one does.
  s.engine.threads = 1;
  Simulation pruned(s);
  s.engine.threads = 2;
  Simulation pruned_threads(s);
  s.engine.threads = 1;
  s.engine.prune_rebuilds = false;
  Simulation full(s);
  const double d = s.particles.diameter_m;
  // Four steps hold over 300 collisions here, with the places still within 1e-10 d.
  for (int k = 0; k < 4; ++k) {
    pruned.step();
    pruned_threads.step();
    full.step();
  }
  EXPECT_GT(full.event_counters().collisions_pp, 300u);
  EXPECT_EQ(pruned.event_counters().collisions_pp, full.event_counters().collisions_pp);
  EXPECT_EQ(pruned.event_counters().collisions_pw, full.event_counters().collisions_pw);
  EXPECT_LE(largest_separation(pruned.particles(), full.particles()), 1e-9 * d);
  EXPECT_GT(full.event_counters().cell_crossings, 100u);
  EXPECT_EQ(pruned.event_counters().cell_crossings, 0u);
  // Longer, where the runs part ways: never an overlap, and the threads agree bit for bit.
  double worst = 0.0;
  for (int k = 4; k < 300; ++k) {
    pruned.step();
    pruned_threads.step();
    worst = std::max(worst, measure_overlap(pruned.particles(), s.domain).max_depth_m);
  }
  EXPECT_LE(worst, 1e-9 * d);
  EXPECT_GT(pruned.event_counters().collisions_pw, 10u);
  EXPECT_EQ(particles_csv(pruned_threads.particles()), particles_csv(pruned.particles()));
}

TEST(EventDriver, PrunedStepsFindPartnersBeyondTheBlock) {
  // Two particles two cells apart (cells of 4 d), beyond each other's 3 x 3 block, meet
  // within the step: head-on at 10 m/s each, and a fast one at 20 m/s onto one at rest,
  // from either side. Pruned steps must find them, as the full search does.
  struct Case {
    double va, vb;
  };
  for (const Case c : {Case{10.0, -10.0}, Case{20.0, 0.0}, Case{0.0, -20.0}}) {
    Scene s = test::walled_box(0.01, 0.01);
    s.gravity_m_s2 = {0.0, -9.81};
    s.engine.cell_size_m = 2e-3;
    s.dt_s = 1e-4;
    s.particle_collision = {1.0, 0.0, 0.0};
    for (const bool prune : {true, false}) {
      s.engine.prune_rebuilds = prune;
      ParticleArrays p;
      // Cells 0 and 2 of their row: 2.1 mm from a to b's cell, 1.7 mm to close at 20 m/s.
      p.add(0, 1.9e-3, 5e-3, c.va, 0.0, 0.0, s.particles.diameter_m, s.particles.density_kg_m3);
      p.add(1, 4.1e-3, 5e-3, c.vb, 0.0, 0.0, s.particles.diameter_m, s.particles.density_kg_m3);
      Simulation sim(s, p);
      sim.step();
      EXPECT_EQ(sim.event_counters().collisions_pp, 1u) << c.va << " " << c.vb << " prune " << prune;
      EXPECT_EQ(sim.event_counters().cell_crossings > 0, !prune);
      EXPECT_LE(measure_overlap(sim.particles(), s.domain).max_depth_m, 1e-9 * s.particles.diameter_m);
    }
  }
}

TEST(EventDriver, LookingAheadChangesNothing) {
  // The event loop's look-ahead only prefetches (it runs from 32,768 particles on): forced
  // on, the same bytes must come out, in a periodic gas with free flights and crossings
  // and in a walled box under gravity whose steps are pruned, with walls, spins and cells
  // at the grid's edges. Under the sanitizers it also checks every index it reads.
  Scene gas = test::periodic_box(0.01, 0.01);
  test::random_gas(gas, 0.3, 0.5);
  gas.particle_collision = {0.9, 0.2, 0.3};
  gas.dt_s = 2e-4;
  Scene box = test::walled_box(0.01, 0.01);
  test::random_gas(box, 0.3, 0.5);
  box.gravity_m_s2 = {0.0, -9.81};
  box.particle_collision = {0.9, 0.2, 0.3};
  box.wall_collision = {0.8, 0.3, 0.0};
  box.dt_s = 1e-4;
  for (Scene s : {gas, box}) {
    Simulation plain(s);
    s.engine.look_ahead_particles = 0;
    Simulation looking(s);
    for (int k = 0; k < 40; ++k) {
      plain.step();
      looking.step();
    }
    EXPECT_GT(plain.event_counters().collisions_pp, 500u);
    EXPECT_EQ(particles_csv(looking.particles()), particles_csv(plain.particles()));
    EXPECT_EQ(looking.event_counters().cell_crossings, plain.event_counters().cell_crossings);
  }
}

TEST(EventDriver, NeighbourCellSizeDoesNotChangeTheResult) {
  // Within the horizon where round-off stays small, any legal cell size gives the same
  // trajectories.
  Scene s = test::periodic_box(0.01, 0.01);
  test::random_gas(s, 0.2, 0.5);
  s.particle_collision = {0.9, 0.0, 0.0};
  s.dt_s = 1e-3;
  s.engine.cell_size_m = 5e-4;
  Simulation a(s);
  s.engine.cell_size_m = 1.6e-3;
  Simulation b(s);
  for (int k = 0; k < 3; ++k) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.event_counters().collisions_pp, b.event_counters().collisions_pp);
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  std::vector<std::size_t> slot_b(pb.size());
  for (std::size_t k = 0; k < pb.size(); ++k) slot_b[pb.id[k]] = k;
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_NEAR(pa.vx[i], pb.vx[slot_b[pa.id[i]]], 1e-9);
}

// Three particles on a line, the outer two hitting the middle one at the same instant with
// e = 0: without a remedy the burst of collisions at that instant only ends when round-off
// makes the relative speeds exactly zero (an inelastic collapse cut short by floating point).
Scene collapsing_triplet(CollapseModel model, std::uint64_t cap) {
  Scene s = test::walled_box(0.02, 0.01);
  const double y = 0.005;
  s.particles.list = {{0.0090, y, 1.0, 0.0, 0.0}, {0.0100, y, 0.0, 0.0, 0.0}, {0.0110, y, -1.0, 0.0, 0.0}};
  s.particle_collision = {0.0, 0.0, 0.0};
  s.remedy.model = model;
  s.engine.max_events_per_step = cap;
  s.dt_s = 1e-3;
  return s;
}

TEST(EventDriver, CollapseWithoutRemedyIsLongBurst) {
  Simulation sim(collapsing_triplet(CollapseModel::none, 1000000));
  sim.step();
  EXPECT_GT(sim.event_counters().collisions_pp, 40u);
  EXPECT_EQ(sim.event_counters().collapse_remedies, 0u);
}

TEST(EventDriver, StepOverTheEventCapStopsWithDiagnostic) {
  Simulation sim(collapsing_triplet(CollapseModel::none, 30));
  try {
    sim.step();
    FAIL() << "the step finished despite the cap";
  } catch (const StepFailure& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("engine.max_events_per_step = 30"), std::string::npos) << what;
    EXPECT_NE(what.find("collision.collapse_model"), std::string::npos) << what;
    EXPECT_NE(what.find("particle id"), std::string::npos) << what;
  }
}

TEST(EventDriver, StepOverTheCapNamesAParticleThatCrossesTheDomainInTheStep) {
  // A mistyped velocity (1.4e6 m/s for 1.4) bounces between the walls 10^5 times in a step
  // of 1 ms: the cap says so, instead of blaming an inelastic collapse.
  Scene s = test::walled_box(0.01, 0.01);
  s.particles.list = {{0.003, 0.005, 0.0, 0.0, 0.0}, {0.007, 0.005, 0.0, 1.4e6, 0.0}};
  s.gravity_m_s2 = {0.0, -9.81};
  s.engine.max_events_per_step = 1000;
  s.dt_s = 1e-3;
  Simulation sim(s);
  try {
    sim.step();
    FAIL() << "the step finished despite the cap";
  } catch (const StepFailure& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("The fastest particle, id 1, moves at 1.4e+06 m/s and goes 7e+04 times the domain's width "
                        "plus height in this step of 0.001 s"),
              std::string::npos)
        << what;
    EXPECT_EQ(what.find("inelastic collapse"), std::string::npos) << what;
  }
}

TEST(EventDriver, AFastParticleFindsItsPartnerAcrossPeriodicImagesInAWideSearch) {
  // Under gravity a step crosses no cells and each search reaches as far as anyone can fly
  // in it: here 0.1 m, two periods of a 5 cm box of 40,000 cells holding two particles,
  // where the search walks the occupied cells and their images, not every cell in reach.
  // Bead A (x = 30 mm, 100 m/s) wraps around and hits B (x = 10 mm, at rest) after
  // 29.5 mm: elastic and smooth, they swap. B then wraps and hits A from behind after
  // 49 mm, at 0.785 ms, and A leaves at 100 m/s for the rest of the step.
  Scene s = test::walled_box(0.05, 0.02);
  s.domain.sides[static_cast<int>(Side::left)] = BoundaryKind::periodic;
  s.domain.sides[static_cast<int>(Side::right)] = BoundaryKind::periodic;
  s.particles.list = {{0.03, 0.01, 100.0, 0.0, 0.0}, {0.01, 0.01, 0.0, 0.0, 0.0}};
  s.particle_collision = {1.0, 0.0, 0.0};
  s.gravity_m_s2 = {0.0, -9.81};
  s.engine.cell_size_m = 5e-4;
  s.dt_s = 1e-3;
  Simulation sim(s);
  sim.step();
  EXPECT_EQ(sim.event_counters().collisions_pp, 2u);
  const ParticleArrays& p = sim.particles();
  const std::size_t a = p.id[0] == 0 ? 0 : 1, b = 1 - a;
  EXPECT_NEAR(p.vx[a], 100.0, 1e-9);
  EXPECT_NEAR(p.vx[b], 0.0, 1e-9);
  EXPECT_NEAR(p.x[a], 0.0095 + 100.0 * (1e-3 - 7.85e-4), 1e-9);
  EXPECT_NEAR(p.x[b], 0.009, 1e-9);
}

TEST(EventDriver, TcModelEndsTheBurstAndCountsIt) {
  Simulation sim(collapsing_triplet(CollapseModel::tc, 30));
  sim.step();  // finishes under the same cap
  EXPECT_GT(sim.event_counters().collapse_remedies, 0u);
  EXPECT_LT(sim.event_counters().collisions_pp, 10u);
  EXPECT_LE(measure_overlap(sim.particles(), sim.scene().domain).max_depth_m, 1e-9 * 5e-4);
}

TEST(EventDriver, NormalSpeedRemedyMakesSlowCollisionsElastic) {
  // Two head-on pairs of equal beads, e = 0.5, threshold 0.3 m/s: the pair closing at
  // 0.2 m/s bounces elastically (the velocities swap), the one closing at 0.6 m/s loses
  // to e (each leaves at 0.5 x 0.3 m/s). Each pair meets once in 5 ms and no wall.
  Scene s = test::walled_box(0.01, 0.01);
  s.particles.list = {{0.0045, 0.0025, 0.1, 0.0, 0.0}, {0.0055, 0.0025, -0.1, 0.0, 0.0},
                      {0.0045, 0.0075, 0.3, 0.0, 0.0}, {0.0055, 0.0075, -0.3, 0.0, 0.0}};
  s.particle_collision = {0.5, 0.0, 0.0};
  s.remedy.model = CollapseModel::normal_speed;
  s.remedy.min_normal_speed_m_s = 0.3;
  Simulation sim(s);
  for (int k = 0; k < 5; ++k) sim.step();
  EXPECT_EQ(sim.event_counters().collisions_pp, 2u);
  EXPECT_EQ(sim.event_counters().collapse_remedies, 1u);
  const ParticleArrays& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool slow = p.id[i] < 2, left = p.id[i] % 2 == 0;
    const double expected = (slow ? 0.1 : 0.15) * (left ? -1.0 : 1.0);
    EXPECT_NEAR(p.vx[i], expected, 1e-12) << "particle " << p.id[i];
    EXPECT_NEAR(p.vy[i], 0.0, 1e-12);
  }
}

// A collision that is already elastic and smooth is what the remedy would make it: left as
// it is, and not counted, even with a tc longer than the whole run (before, an elastic gas
// reported collisions "made elastic by the collapse remedy").
TEST(EventDriver, ElasticSmoothCollisionsAreNotCountedAsRemedied) {
  Scene s = test::walled_box(0.01, 0.01);
  test::random_gas(s, 0.3, 0.5);
  s.particle_collision = s.wall_collision = {1.0, 0.0, 0.0};
  s.remedy.model = CollapseModel::tc;
  s.remedy.tc_s = 1.0;
  Simulation sim(s);
  for (int k = 0; k < 20; ++k) sim.step();
  EXPECT_GT(sim.event_counters().collisions_pp, 1000u);
  EXPECT_GT(sim.event_counters().collisions_pw, 10u);
  EXPECT_EQ(sim.event_counters().collapse_remedies, 0u);
  // With friction the same tc remedies nearly every collision after each particle's first.
  s.particle_collision = s.wall_collision = {1.0, 0.3, 0.0};
  Simulation rough(s);
  for (int k = 0; k < 20; ++k) rough.step();
  EXPECT_GT(rough.event_counters().collapse_remedies, rough.event_counters().collisions_pp / 2);
}

TEST(EventDriver, SmoothScenesLeaveSpinsAlone) {
  Scene s = test::walled_box(0.01, 0.01);
  test::random_gas(s, 0.3, 0.5);
  s.particle_collision = s.wall_collision = {0.9, 0.0, 0.0};
  Simulation sim(s);
  EXPECT_FALSE(sim.driver().settings().spin);
  for (int k = 0; k < 20; ++k) sim.step();
  for (double w : sim.particles().omega) EXPECT_EQ(w, 0.0);
}

}  // namespace
}  // namespace riser
