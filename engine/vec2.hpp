#pragma once
// A small 2-D vector for the collision kernels. Hot loops use the flat arrays of
// ParticleArrays directly; this type keeps the closed-form collision code readable.
#include <cmath>

namespace riser {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2 operator/(double s) const { return {x / s, y / s}; }
  constexpr Vec2& operator+=(Vec2 o) { x += o.x; y += o.y; return *this; }
  constexpr Vec2& operator-=(Vec2 o) { x -= o.x; y -= o.y; return *this; }
};

constexpr Vec2 operator*(double s, Vec2 v) { return v * s; }
constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
// z-component of the 3-D cross product of two in-plane vectors.
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
// (omega e_z) x a for an in-plane vector a.
constexpr Vec2 spin_cross(double omega, Vec2 a) { return {-omega * a.y, omega * a.x}; }
inline double norm(Vec2 a) { return std::sqrt(dot(a, a)); }

}  // namespace riser
