// Oblique impacts on a wall over a range of angles: the outcome follows the sliding or the
// sticking closed form, with the transition where MODEL.md 2 puts it,
// |v_t| / v_n = 7 mu (1 + e) / (2 (1 + beta0)).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/collision_model.hpp"
#include "engine/particles.hpp"
#include "engine/simulation.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

struct Case {
  double e, mu, beta0;
};

class WallImpactSweep : public ::testing::TestWithParam<Case> {};

TEST_P(WallImpactSweep, RegimeAndOutcomeFollowTheClosedForms) {
  const auto [e, mu, beta0] = GetParam();
  const double d = 5e-4, m = sphere_mass(d, 2620.0), r = 0.5 * d, speed = 2.0;
  const double threshold = 7.0 * mu * (1.0 + e) / (2.0 * (1.0 + beta0));
  int both_regimes_seen = 0;
  bool saw_stick = false, saw_slide = false;
  for (int deg = 1; deg <= 89; ++deg) {
    const double a = deg * std::numbers::pi / 180.0;  // angle from the wall normal
    const double vn = speed * std::cos(a), vt = speed * std::sin(a);
    SphereState s{{vt, -vn}, 0.0, r, m, sphere_inertia(m, d)};
    const auto res = collide_wall(s, {0.0, -1.0}, {e, mu, beta0});
    const bool sticks = vt / vn <= threshold;
    ASSERT_EQ(res.regime, sticks ? ContactRegime::sticking : ContactRegime::sliding) << deg;
    EXPECT_NEAR(s.v.y, e * vn, 1e-12);
    if (sticks) {
      saw_stick = true;
      EXPECT_NEAR(s.v.x, (5.0 - 2.0 * beta0) * vt / 7.0, 1e-12) << deg;
      EXPECT_NEAR(std::abs(s.omega) * r, 5.0 * (1.0 + beta0) * vt / 7.0, 1e-12) << deg;
    } else {
      saw_slide = true;
      EXPECT_NEAR(s.v.x, vt - mu * (1.0 + e) * vn, 1e-12) << deg;
      EXPECT_NEAR(std::abs(s.omega) * r, 2.5 * mu * (1.0 + e) * vn, 1e-12) << deg;
    }
  }
  both_regimes_seen = saw_stick && saw_slide;
  EXPECT_TRUE(both_regimes_seen);
}

INSTANTIATE_TEST_SUITE_P(Parameters, WallImpactSweep,
                         ::testing::Values(Case{0.94, 0.28, 0.0}, Case{0.5, 0.1, 0.0},
                                           Case{1.0, 0.05, 0.5}, Case{0.8, 0.3, -0.5}));

// The same impact through the whole engine: a particle in a box flies into each wall and
// leaves it with the closed-form velocity and spin.
TEST(WallImpactInEngine, EachWallUsesItsNormalAndTheWallParameters) {
  const double d = 5e-4, vn = 1.0, vt = 2.5;
  const CollisionParams wall{0.8, 0.2, 0.0};
  struct Shot {
    double x, y, vx, vy;
    bool normal_is_x;
  };
  const Shot shots[] = {{0.001, 0.005, -vn, vt, true},
                        {0.009, 0.005, vn, vt, true},
                        {0.005, 0.001, vt, -vn, false},
                        {0.005, 0.009, vt, vn, false}};
  for (const auto& s : shots) {
    Scene sc = test::walled_box(0.01, 0.01);
    sc.particles.list.push_back({s.x, s.y, s.vx, s.vy, 0.0});
    sc.particle_collision = {1.0, 0.0, 0.0};
    sc.wall_collision = wall;
    sc.dt_s = 1e-3;  // one step covers the flight to the wall and back out
    Simulation sim(sc);
    sim.step();
    ASSERT_EQ(sim.event_counters().collisions_pw, 1u);
    const auto& p = sim.particles();
    const double out_n = s.normal_is_x ? p.vx[0] : p.vy[0];
    const double out_t = s.normal_is_x ? p.vy[0] : p.vx[0];
    EXPECT_NEAR(std::abs(out_n), wall.e * vn, 1e-12);
    EXPECT_NEAR(out_t, vt - wall.mu * (1 + wall.e) * vn, 1e-12);
    EXPECT_NEAR(std::abs(p.omega[0]) * 0.5 * d, 2.5 * wall.mu * (1 + wall.e) * vn, 1e-12);
  }
}

}  // namespace
}  // namespace riser
