#pragma once
// Particle state as structure of arrays (SI units): the hot loops stream over one
// quantity at a time. Index i is a slot, `id` is the particle's permanent name.
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

namespace riser {

// MODEL.md 1: solid spheres, m = rho pi d^3 / 6, I = m d^2 / 10.
inline double sphere_mass(double diameter_m, double density_kg_m3) {
  return density_kg_m3 * std::numbers::pi * diameter_m * diameter_m * diameter_m / 6.0;
}
inline double sphere_inertia(double mass_kg, double diameter_m) {
  return mass_kg * diameter_m * diameter_m / 10.0;
}

struct ParticleArrays {
  std::vector<double> x, y;        // centre, m
  std::vector<double> vx, vy;      // velocity, m/s
  std::vector<double> omega;       // spin about z, rad/s
  std::vector<double> radius;      // m
  std::vector<double> mass;        // kg
  std::vector<double> inertia;     // kg m^2
  std::vector<std::uint64_t> id;

  std::size_t size() const { return x.size(); }
  bool empty() const { return x.empty(); }

  void add(std::uint64_t pid, double px, double py, double pvx, double pvy, double pomega,
           double diameter_m, double density_kg_m3) {
    const double m = sphere_mass(diameter_m, density_kg_m3);
    id.push_back(pid);
    x.push_back(px);
    y.push_back(py);
    vx.push_back(pvx);
    vy.push_back(pvy);
    omega.push_back(pomega);
    radius.push_back(0.5 * diameter_m);
    mass.push_back(m);
    inertia.push_back(sphere_inertia(m, diameter_m));
  }

  // Removes slot i by moving the last slot into it (order is not preserved).
  void swap_remove(std::size_t i) {
    auto pop = [i](auto& v) {
      v[i] = v.back();
      v.pop_back();
    };
    pop(x); pop(y); pop(vx); pop(vy); pop(omega); pop(radius); pop(mass); pop(inertia); pop(id);
  }

  void reserve(std::size_t n) {
    for (auto* v : {&x, &y, &vx, &vy, &omega, &radius, &mass, &inertia}) v->reserve(n);
    id.reserve(n);
  }
};

}  // namespace riser
