#pragma once
// Particle state as structure of arrays (SI units): the hot loops stream over one
// quantity at a time. Index i is a slot, `id` is the particle's permanent name.
#include <cstddef>
#include <cstdint>
#include <limits>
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
  // Time of the particle's previous collision, s: the TC collapse remedy's clock
  // (MODEL.md 2). Part of the state so that it survives rebuilds, removal and restarts.
  std::vector<double> last_collision_s;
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
    last_collision_s.push_back(-std::numeric_limits<double>::infinity());
  }

  // Removes slot i by moving the last slot into it (order is not preserved).
  void swap_remove(std::size_t i) {
    auto pop = [i](auto& v) {
      v[i] = v.back();
      v.pop_back();
    };
    for_each_array([&](auto& v) { pop(v); });
  }

  // Reorders the slots: slot k receives the particle now in slot order[k]. The scratch
  // buffers are kept, since a scene under gravity reorders at every step.
  void permute(const std::vector<int>& order) {
    for_each_array([&](auto& v) {
      auto& scratch = scratch_for(v);
      scratch.resize(v.size());
      for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[order[k]];
      v.swap(scratch);
    });
  }

  void reserve(std::size_t n) {
    for_each_array([n](auto& v) { v.reserve(n); });
  }

  template <class F>
  void for_each_array(F&& f) {
    for (auto* v : {&x, &y, &vx, &vy, &omega, &radius, &mass, &inertia, &last_collision_s}) f(*v);
    f(id);
  }

 private:
  std::vector<double>& scratch_for(std::vector<double>&) { return scratch_real_; }
  std::vector<std::uint64_t>& scratch_for(std::vector<std::uint64_t>&) { return scratch_id_; }
  std::vector<double> scratch_real_;
  std::vector<std::uint64_t> scratch_id_;
};

}  // namespace riser
