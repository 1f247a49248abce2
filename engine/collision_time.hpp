#pragma once
// Contact times of free-flying spheres (MODEL.md 2). Returned times are relative to the
// instant of the given state; kNever means no contact ahead.
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// pair_contact_time with every term computed and the cases chosen by masks instead of
// branches: the same arithmetic, so the same times bit for bit. Whether a pair approaches
// and whether its paths meet are coin tosses in a gas, and a mispredicted branch costs more
// than the square root and the quotient. Compilers turn selects between such results back
// into branches, hence SSE2's scalar operations; elsewhere, the branches.
inline double pair_contact_time_selected(double rx, double ry, double vx, double vy, double sigma) {
#if defined(__SSE2__)
  const double b = rx * vx + ry * vy;
  const double r2 = rx * rx + ry * ry;
  const double c = r2 - sigma * sigma;
  const double v2 = vx * vx + vy * vy;
  const double d = b * b - v2 * c;
  const __m128d zero = _mm_setzero_pd(), never = _mm_set_sd(kNever);
  const __m128d vb = _mm_set_sd(b), vc = _mm_set_sd(c), vd = _mm_set_sd(d);
  const __m128d root = _mm_sqrt_sd(zero, _mm_max_sd(vd, zero));
  const __m128d ahead = _mm_div_sd(vc, _mm_add_sd(_mm_set_sd(-b), root));
  const __m128d moving = _mm_cmpgt_sd(_mm_set_sd(b * b), _mm_set_sd(kRestingApproach * kRestingApproach * r2));
  const __m128d touching = _mm_andnot_pd(moving, never);  // 0 when approaching, else never
  const __m128d overlap = _mm_cmple_sd(vc, zero);
  const __m128d t = _mm_or_pd(_mm_and_pd(overlap, touching), _mm_andnot_pd(overlap, ahead));
  const __m128d meets = _mm_and_pd(_mm_cmplt_sd(vb, zero), _mm_cmpge_sd(vd, zero));
  return _mm_cvtsd_f64(_mm_or_pd(_mm_and_pd(meets, t), _mm_andnot_pd(meets, never)));
#else
  return pair_contact_time(rx, ry, vx, vy, sigma);
#endif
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
