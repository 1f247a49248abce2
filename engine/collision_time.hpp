#pragma once
// Contact times of free-flying spheres (MODEL.md 2). Returned times are relative to the
// instant of the given state; kNever means no contact ahead.
#include <cmath>
#include <limits>

namespace riser {

inline constexpr double kNever = std::numeric_limits<double>::infinity();
inline constexpr double kRestingApproach = 1e-13;  // m/s: slower is resting contact

// Pair with relative position (rx, ry) = r_a - r_b, relative velocity (vx, vy) and contact
// distance sigma = R_a + R_b. A contact exists when r.v < 0 and
// D = (r.v)^2 - v^2 (r^2 - sigma^2) >= 0; then t = (-r.v - sqrt D)/v^2, evaluated here as
// c/(-r.v + sqrt D) to avoid cancellation. An approaching pair already touching or
// overlapping (round-off) collides at once (Bannerman et al., arXiv:1211.6718).
inline double pair_contact_time(double rx, double ry, double vx, double vy, double sigma) {
  const double b = rx * vx + ry * vy;
  if (b >= 0.0) return kNever;
  const double c = rx * rx + ry * ry - sigma * sigma;
  if (c <= 0.0) {
    // Touching: a pair that a perfectly plastic collision (e = 0) has just stopped keeps a
    // round-off approach speed of order 1e-16 m/s, and colliding it again would repeat
    // forever at one instant. Below 1e-13 m/s (1e-13 m of overlap per simulated second,
    // far under the 1e-9 d the engine guarantees) it is not an approach.
    const double r2 = rx * rx + ry * ry;
    return b * b > kRestingApproach * kRestingApproach * r2 ? 0.0 : kNever;
  }
  const double v2 = vx * vx + vy * vy;
  const double d = b * b - v2 * c;
  if (d < 0.0) return kNever;
  return c / (-b + std::sqrt(d));
}

// A sphere of radius r at coordinate q moving with speed vq towards a wall at coordinate
// wall: the gap closes at the sphere's surface. `towards_positive` says on which side.
inline double wall_contact_time(double q, double vq, double radius, double wall,
                                bool towards_positive) {
  if (towards_positive) {
    if (vq <= 0.0) return kNever;
    const double gap = wall - radius - q;
    return gap <= 0.0 ? 0.0 : gap / vq;
  }
  if (vq >= 0.0) return kNever;
  const double gap = q - radius - wall;
  return gap <= 0.0 ? 0.0 : gap / -vq;
}

}  // namespace riser
