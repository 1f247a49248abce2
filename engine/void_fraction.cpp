#include "engine/void_fraction.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace riser {
namespace {

// Area of the unit-free disk of radius r at the origin with x <= a and y <= b.
// With s(x) = sqrt(r^2 - x^2), the part below y = b over a column is min(b, s) + s when
// b > -s; integrate in closed form with S(x) = (x s + r^2 asin(x/r)) / 2 = int s dx.
double quadrant_area(double a, double b, double r) {
  a = std::clamp(a, -r, r);
  if (b <= -r || a <= -r) return 0.0;
  auto s = [r](double x) { return std::sqrt(std::max(r * r - x * x, 0.0)); };
  auto S = [&](double x) { return 0.5 * (x * s(x) + r * r * std::asin(std::clamp(x / r, -1.0, 1.0))); };
  if (b >= r) return 2.0 * (S(a) - S(-r));  // the whole chord below the line
  const double xb = std::sqrt(std::max(r * r - b * b, 0.0));  // where s(x) = |b|
  double area = 0.0;
  if (b >= 0.0) {
    // |x| > xb: the chord lies under y = b (full 2 s); |x| < xb: from -s to b.
    const double l1 = std::min(a, -xb);
    if (l1 > -r) area += 2.0 * (S(l1) - S(-r));
    const double m0 = -xb, m1 = std::min(a, xb);
    if (m1 > m0) area += (S(m1) - S(m0)) + b * (m1 - m0);
    if (a > xb) area += 2.0 * (S(a) - S(xb));
  } else {
    // Only |x| < xb reaches below y = b < 0: from -s to b.
    const double m0 = -xb, m1 = std::min(a, xb);
    if (m1 > m0) area += (S(m1) - S(m0)) + b * (m1 - m0);
  }
  return area;
}

}  // namespace

double disk_rectangle_overlap(double cx, double cy, double r, double x0, double y0, double x1,
                              double y1) {
  const double ax0 = x0 - cx, ax1 = x1 - cx, by0 = y0 - cy, by1 = y1 - cy;
  return quadrant_area(ax1, by1, r) - quadrant_area(ax0, by1, r) - quadrant_area(ax1, by0, r) +
         quadrant_area(ax0, by0, r);
}

double disk_area_below(double a, double r) {
  const double t = std::clamp(a / r, -1.0, 1.0);
  return r * r * (0.5 * std::numbers::pi + std::asin(t)) + a * std::sqrt(std::max(r * r - a * a, 0.0));
}

double void_fraction_3d(double eps_2d, PorosityModel model) {
  if (model == PorosityModel::two_d) return eps_2d;
  const double solid = std::clamp(1.0 - eps_2d, 0.0, 1.0);
  return 1.0 - 2.0 / std::sqrt(std::numbers::pi * std::sqrt(3.0)) * solid * std::sqrt(solid);  // solid^1.5
}

}  // namespace riser
