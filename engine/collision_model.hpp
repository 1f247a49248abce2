#pragma once
// The three-parameter hard-sphere collision of Wang and Mason (1992) as used by Hoomans
// et al. (1996): normal restitution e, Coulomb friction mu, tangential restitution beta0.
// MODEL.md section 2 states every formula implemented here.
#include "engine/vec2.hpp"

namespace riser {

struct CollisionParams {
  double e = 1.0;      // normal restitution, [0, 1]
  double mu = 0.0;     // friction coefficient, >= 0
  double beta0 = 0.0;  // tangential restitution for sticking, [-1, 1]
  bool operator==(const CollisionParams&) const = default;
  // Already what the collapse remedy makes a collision: elastic, and without friction
  // (beta0 acts only through friction).
  bool elastic_and_smooth() const { return e == 1.0 && mu == 0.0; }
};

// The kinematic state of one sphere at the instant of contact.
struct SphereState {
  Vec2 v;
  double omega = 0.0;
  double radius = 0.0;
  double mass = 0.0;
  double inertia = 0.0;
};

enum class ContactRegime { none, sliding, sticking };

struct ImpulseResult {
  Vec2 impulse;  // J, acting on b (a receives -J); N s
  double normal_speed = 0.0;  // n.c0 before the collision, m/s (> 0 approaching)
  ContactRegime regime = ContactRegime::none;
};

// Resolves a collision of a and b with unit normal n from a to b, updating both states.
// Returns regime `none` (and changes nothing) if the contact point is not approaching.
ImpulseResult collide_spheres(SphereState& a, SphereState& b, Vec2 n, const CollisionParams& p);

// Smooth-sphere variant (mu = 0): only the normal impulse, spins untouched. Used when no
// friction and no torque can change a spin, so the spin arithmetic is skipped entirely.
ImpulseResult collide_smooth(SphereState& a, SphereState& b, Vec2 n, double e);

// Collision of sphere a with a fixed wall whose unit normal n points from a into the wall:
// the limit m_b, R_b -> infinity of collide_spheres (MODEL.md 2).
ImpulseResult collide_wall(SphereState& a, Vec2 n, const CollisionParams& p);

}  // namespace riser
