// The Wang-Mason collision kernel against the closed forms and invariants of MODEL.md 2.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/collision_model.hpp"
#include "engine/particles.hpp"

namespace riser {
namespace {

constexpr double kRho = 2620.0;

SphereState sphere(double d, Vec2 v, double omega = 0.0, double rho = kRho) {
  const double m = sphere_mass(d, rho);
  return {v, omega, 0.5 * d, m, sphere_inertia(m, d)};
}

// Velocity of a's contact point relative to b's: c = (v_a - v_b) + (R_a w_a + R_b w_b) x n.
Vec2 contact_velocity(const SphereState& a, const SphereState& b, Vec2 n) {
  return (a.v - b.v) + spin_cross(a.radius * a.omega + b.radius * b.omega, n);
}

double energy(const SphereState& s) {
  return 0.5 * s.mass * dot(s.v, s.v) + 0.5 * s.inertia * s.omega * s.omega;
}

TEST(CollisionModel, HeadOnEqualMassesExchangeByRestitution) {
  // 1-D closed form: v_a' = (1 - e)/2 v, v_b' = (1 + e)/2 v for b at rest.
  for (double e : {0.0, 0.5, 0.94, 1.0}) {
    SphereState a = sphere(5e-4, {2.0, 0.0}), b = sphere(5e-4, {0.0, 0.0});
    const auto r = collide_spheres(a, b, {1.0, 0.0}, {e, 0.3, 0.0});
    EXPECT_NEAR(a.v.x, (1.0 - e) / 2.0 * 2.0, 1e-14);
    EXPECT_NEAR(b.v.x, (1.0 + e) / 2.0 * 2.0, 1e-14);
    EXPECT_EQ(a.omega, 0.0);  // no tangential slip, so no spin
    EXPECT_NE(r.regime, ContactRegime::none);
  }
}

TEST(CollisionModel, HeadOnUnequalMasses) {
  // v_a' = (m_a - e m_b)/(m_a + m_b) v_a, v_b' = (1 + e) m_a/(m_a + m_b) v_a.
  const double e = 0.8;
  SphereState a = sphere(1e-3, {1.5, 0.0}), b = sphere(5e-4, {0.0, 0.0}, 0.0, 1000.0);
  const double ma = a.mass, mb = b.mass;
  collide_spheres(a, b, {1.0, 0.0}, {e, 0.0, 0.0});
  EXPECT_NEAR(a.v.x, (ma - e * mb) / (ma + mb) * 1.5, 1e-12);
  EXPECT_NEAR(b.v.x, (1.0 + e) * ma / (ma + mb) * 1.5, 1e-12);
}

TEST(CollisionModel, SeparatingPairIsLeftAlone) {
  SphereState a = sphere(5e-4, {-1.0, 0.3}), b = sphere(5e-4, {0.5, 0.0});
  const auto r = collide_spheres(a, b, {1.0, 0.0}, {0.9, 0.3, 0.0});
  EXPECT_EQ(r.regime, ContactRegime::none);
  EXPECT_EQ(a.v.x, -1.0);
  EXPECT_EQ(b.v.x, 0.5);
}

TEST(CollisionModel, ObliqueSlidingClosedForm) {
  // Equal spheres, b at rest, n = x: Jn = (1+e) m vn / 2, Jt = mu Jn along the slip.
  const double e = 0.9, mu = 0.1, vn = 1.0, vt = 2.0;
  SphereState a = sphere(5e-4, {vn, vt}), b = sphere(5e-4, {0.0, 0.0});
  const double m = a.mass, r = a.radius;
  const auto res = collide_spheres(a, b, {1.0, 0.0}, {e, mu, 0.0});
  ASSERT_EQ(res.regime, ContactRegime::sliding);
  const double jn = (1 + e) * m * vn / 2, jt = mu * jn;
  EXPECT_NEAR(a.v.x, vn - jn / m, 1e-13);
  EXPECT_NEAR(a.v.y, vt - jt / m, 1e-13);
  EXPECT_NEAR(b.v.x, jn / m, 1e-13);
  EXPECT_NEAR(b.v.y, jt / m, 1e-13);
  // w -= (R/I) (n x J)_z with (n x J)_z = Jt for n = x, t = y.
  EXPECT_NEAR(a.omega, -r / a.inertia * jt, 1e-9);
  EXPECT_NEAR(b.omega, -r / b.inertia * jt, 1e-9);
}

TEST(CollisionModel, ObliqueStickingClosedForm) {
  // High friction: Jt = (1 + beta0)|t.c0| / B1 with B1 = 7/2 B2 = 7/m for equal spheres.
  const double e = 0.9, mu = 1.0, beta0 = 0.3, vn = 1.0, vt = 0.5;
  SphereState a = sphere(5e-4, {vn, vt}), b = sphere(5e-4, {0.0, 0.0});
  const double m = a.mass;
  const auto c0 = contact_velocity(a, b, {1.0, 0.0});
  const auto res = collide_spheres(a, b, {1.0, 0.0}, {e, mu, beta0});
  ASSERT_EQ(res.regime, ContactRegime::sticking);
  const double jt = (1 + beta0) * vt / (7.0 / m);
  EXPECT_NEAR(a.v.y, vt - jt / m, 1e-13);
  const auto c1 = contact_velocity(a, b, {1.0, 0.0});
  EXPECT_NEAR(c1.y, -beta0 * c0.y, 1e-12);  // t.c1 = -beta0 t.c0
  EXPECT_NEAR(c1.x, -e * c0.x, 1e-12);      // n.c1 = -e n.c0
}

TEST(CollisionModel, InitialSpinDrivesTangentialImpulse) {
  // Head-on translation but a spinning: the contact slips and spin is exchanged.
  SphereState a = sphere(5e-4, {1.0, 0.0}, 2000.0), b = sphere(5e-4, {0.0, 0.0});
  const double l_before = a.inertia * a.omega + b.inertia * b.omega;
  const auto c0 = contact_velocity(a, b, {1.0, 0.0});
  ASSERT_GT(std::abs(c0.y), 0.0);
  const auto res = collide_spheres(a, b, {1.0, 0.0}, {1.0, 0.5, 0.0});
  ASSERT_EQ(res.regime, ContactRegime::sticking);
  const auto c1 = contact_velocity(a, b, {1.0, 0.0});
  EXPECT_NEAR(c1.y, 0.0, 1e-12);  // beta0 = 0 stops the slip
  EXPECT_LT(a.omega, 2000.0);
  // Spins change with the same sign (MODEL.md 2) while a's and b's linear y momenta balance.
  EXPECT_NEAR(a.mass * a.v.y + b.mass * b.v.y, 0.0, 1e-18);
  EXPECT_LT(a.inertia * a.omega + b.inertia * b.omega, l_before);
}

TEST(CollisionModel, WallSlidingClosedForm) {
  // MODEL.md 2: v_n' = -e v_n, v_t' = v_t - mu (1 + e) v_n, |w'| = 5 mu (1 + e) v_n / (2R).
  const double e = 0.94, mu = 0.28, vn = 1.0, vt = 3.0;
  SphereState a = sphere(5e-4, {-vn, vt});  // moving left into the left wall
  const auto res = collide_wall(a, {-1.0, 0.0}, {e, mu, 0.0});
  ASSERT_EQ(res.regime, ContactRegime::sliding);
  EXPECT_NEAR(a.v.x, e * vn, 1e-13);
  EXPECT_NEAR(a.v.y, vt - mu * (1 + e) * vn, 1e-13);
  EXPECT_NEAR(std::abs(a.omega), 5 * mu * (1 + e) * vn / (2 * a.radius), 1e-9);
}

TEST(CollisionModel, WallStickingClosedForm) {
  // MODEL.md 2: v_t' = (5 - 2 beta0) v_t / 7, |w'| = 5 (1 + beta0) v_t / (7R).
  for (double beta0 : {-1.0, -0.2, 0.0, 0.4, 1.0}) {
    const double e = 0.8, mu = 0.5, vn = 1.0, vt = 0.2;
    SphereState a = sphere(5e-4, {vt, -vn});  // falling onto the floor
    const auto res = collide_wall(a, {0.0, -1.0}, {e, mu, beta0});
    if (beta0 == -1.0) {
      // (1 + beta0) = 0: the tangential impulse vanishes whatever the regime.
      EXPECT_NEAR(a.v.x, vt, 1e-15);
      continue;
    }
    ASSERT_EQ(res.regime, ContactRegime::sticking) << beta0;
    EXPECT_NEAR(a.v.y, e * vn, 1e-13);
    EXPECT_NEAR(a.v.x, (5 - 2 * beta0) * vt / 7, 1e-13);
    EXPECT_NEAR(std::abs(a.omega), 5 * (1 + beta0) * vt / (7 * a.radius), 1e-9);
  }
}

TEST(CollisionModel, SmoothKernelMatchesFullKernelWithoutFriction) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    const double ang = 3.14159 * u(rng);
    const Vec2 n{std::cos(ang), std::sin(ang)};
    SphereState a = sphere(5e-4, {u(rng), u(rng)}), b = sphere(7e-4, {u(rng), u(rng)});
    SphereState a2 = a, b2 = b;
    collide_spheres(a, b, n, {0.7, 0.0, 0.0});
    collide_smooth(a2, b2, n, 0.7);
    EXPECT_NEAR(a.v.x, a2.v.x, 1e-14);
    EXPECT_NEAR(b.v.y, b2.v.y, 1e-14);
    EXPECT_EQ(a.omega, a2.omega);
  }
}

// Invariants over many random collisions: momentum, angular momentum about the contact
// point, the normal restitution law, the sticking law, and energy that never grows.
TEST(CollisionModel, RandomCollisionInvariants) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int sticking = 0, sliding = 0;
  for (int k = 0; k < 20000; ++k) {
    const double da = 3e-4 + 7e-4 * u(rng), db = 3e-4 + 7e-4 * u(rng);
    const double rho_b = 500.0 + 5000.0 * u(rng);
    const double ang = 2 * 3.141592653589793 * u(rng);
    const Vec2 n{std::cos(ang), std::sin(ang)};
    SphereState a = sphere(da, {4 * u(rng) - 2, 4 * u(rng) - 2}, 4000 * u(rng) - 2000);
    SphereState b = sphere(db, {4 * u(rng) - 2, 4 * u(rng) - 2}, 4000 * u(rng) - 2000, rho_b);
    const CollisionParams p{u(rng), 1.2 * u(rng), 2 * u(rng) - 1};
    // Centres: a at origin, b at (Ra + Rb) n; contact point at Ra n.
    const Vec2 ra{0, 0}, rb = (a.radius + b.radius) * n, rc = a.radius * n;
    const Vec2 c0 = contact_velocity(a, b, n);
    const Vec2 p0 = a.mass * a.v + b.mass * b.v;
    auto ang_mom = [&](const SphereState& s, Vec2 r) {
      return cross(r - rc, s.mass * s.v) + s.inertia * s.omega;
    };
    const double l0 = ang_mom(a, ra) + ang_mom(b, rb);
    const double e0 = energy(a) + energy(b);
    const auto res = collide_spheres(a, b, n, p);
    if (res.regime == ContactRegime::none) {
      EXPECT_LE(dot(n, c0), 0.0);
      continue;
    }
    const Vec2 p1 = a.mass * a.v + b.mass * b.v;
    const double pscale = a.mass * 2 + b.mass * 2;
    EXPECT_NEAR(p1.x, p0.x, 1e-13 * pscale);
    EXPECT_NEAR(p1.y, p0.y, 1e-13 * pscale);
    const double lscale = pscale * (a.radius + b.radius) + (a.inertia + b.inertia) * 2000;
    EXPECT_NEAR(ang_mom(a, ra) + ang_mom(b, rb), l0, 1e-12 * lscale);
    const Vec2 c1 = contact_velocity(a, b, n);
    const double cscale = 2 + norm(c0);
    EXPECT_NEAR(dot(n, c1), -p.e * dot(n, c0), 1e-12 * cscale);
    const Vec2 t0 = c0 - dot(n, c0) * n;
    const Vec2 t1 = c1 - dot(n, c1) * n;
    if (res.regime == ContactRegime::sticking) {
      ++sticking;
      EXPECT_NEAR(t1.x, -p.beta0 * t0.x, 1e-11 * cscale);
      EXPECT_NEAR(t1.y, -p.beta0 * t0.y, 1e-11 * cscale);
    } else {
      ++sliding;
      // Sliding never reverses the slip beyond sticking: |t.c1| <= |t.c0|.
      EXPECT_LE(norm(t1), norm(t0) * (1 + 1e-12) + 1e-15);
    }
    if (p.beta0 <= 0.0 || res.regime == ContactRegime::sliding) {
      EXPECT_LE(energy(a) + energy(b), e0 * (1 + 1e-12));
    }
  }
  EXPECT_GT(sticking, 1000);
  EXPECT_GT(sliding, 1000);
}

TEST(CollisionModel, ElasticSmoothConservesEnergyExactly) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 10000; ++k) {
    const double ang = 3.14159 * u(rng);
    const Vec2 n{std::cos(ang), std::sin(ang)};
    SphereState a = sphere(5e-4, {u(rng), u(rng)}, 1000 * u(rng));
    SphereState b = sphere(6e-4, {u(rng), u(rng)}, 1000 * u(rng));
    const double e0 = energy(a) + energy(b);
    collide_spheres(a, b, n, {1.0, 0.0, 0.0});
    EXPECT_NEAR(energy(a) + energy(b), e0, 1e-14 * e0);
  }
}

}  // namespace
}  // namespace riser
