#include "engine/collision_model.hpp"

#include <cmath>

namespace riser {
namespace {

// Normal and tangential impulse magnitudes of MODEL.md 2 for the contact velocity c0.
// inv_mass_sum is B2; the solid-sphere B1 = (7/2) B2 holds for any pair of solid spheres
// (and for a sphere against a wall), since R^2/I = 5/(2m).
struct ImpulseParts {
  double jn = 0.0;
  double jt = 0.0;
  Vec2 t;
  ContactRegime regime = ContactRegime::none;
};

ImpulseParts impulse_parts(Vec2 c0, Vec2 n, double inv_mass_sum, const CollisionParams& p) {
  ImpulseParts out;
  const double cn = dot(n, c0);
  if (!(cn > 0.0)) return out;
  const Vec2 ct = c0 - cn * n;
  const double ct_mag = norm(ct);
  out.t = ct_mag > 0.0 ? ct / ct_mag : Vec2{};
  // MODEL.md 2: Jn = (1 + e)(n.c0)/B2.
  out.jn = (1.0 + p.e) * cn / inv_mass_sum;
  // MODEL.md 2: sticking when mu (1 + e)(n.c0) >= (2/7)(1 + beta0)|t.c0|.
  if (p.mu * (1.0 + p.e) * cn >= (2.0 / 7.0) * (1.0 + p.beta0) * ct_mag) {
    const double b1 = 3.5 * inv_mass_sum;
    out.jt = (1.0 + p.beta0) * ct_mag / b1;
    out.regime = ContactRegime::sticking;
  } else {
    out.jt = p.mu * out.jn;
    out.regime = ContactRegime::sliding;
  }
  return out;
}

}  // namespace

ImpulseResult collide_spheres(SphereState& a, SphereState& b, Vec2 n, const CollisionParams& p) {
  // MODEL.md 2: c0 = (v_a - v_b) + (R_a w_a + R_b w_b) x n.
  const Vec2 c0 = (a.v - b.v) + spin_cross(a.radius * a.omega + b.radius * b.omega, n);
  const ImpulseParts parts = impulse_parts(c0, n, 1.0 / a.mass + 1.0 / b.mass, p);
  if (parts.regime == ContactRegime::none) return {};
  const Vec2 j = parts.jn * n + parts.jt * parts.t;
  a.v -= j / a.mass;
  b.v += j / b.mass;
  // w_a -= (R_a/I_a) n x J and w_b -= (R_b/I_b) n x J (same sign for both); n x J is
  // Jt (n x t) exactly, so a purely normal impulse leaves spins untouched to the last bit.
  const double n_cross_j = parts.jt * cross(n, parts.t);
  a.omega -= a.radius / a.inertia * n_cross_j;
  b.omega -= b.radius / b.inertia * n_cross_j;
  return {j, dot(n, c0), parts.regime};
}

ImpulseResult collide_smooth(SphereState& a, SphereState& b, Vec2 n, double e) {
  const double cn = dot(n, a.v - b.v);
  if (!(cn > 0.0)) return {};
  const double jn = (1.0 + e) * cn / (1.0 / a.mass + 1.0 / b.mass);
  const Vec2 j = jn * n;
  a.v -= j / a.mass;
  b.v += j / b.mass;
  return {j, cn, ContactRegime::sliding};
}

ImpulseResult collide_wall(SphereState& a, Vec2 n, const CollisionParams& p) {
  const Vec2 c0 = a.v + spin_cross(a.radius * a.omega, n);
  const ImpulseParts parts = impulse_parts(c0, n, 1.0 / a.mass, p);
  if (parts.regime == ContactRegime::none) return {};
  const Vec2 j = parts.jn * n + parts.jt * parts.t;
  a.v -= j / a.mass;
  a.omega -= a.radius / a.inertia * parts.jt * cross(n, parts.t);
  return {j, dot(n, c0), parts.regime};
}

}  // namespace riser
