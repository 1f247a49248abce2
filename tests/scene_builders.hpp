#pragma once
// Scenes built in code for tests: small, explicit, with the physics each test needs.
#include "engine/scene.hpp"

namespace riser::test {

inline Scene walled_box(double width_m, double height_m) {
  Scene s;
  s.title = "test";
  s.domain.width = width_m;
  s.domain.height = height_m;
  s.particles.diameter_m = 5e-4;
  s.particles.density_kg_m3 = 2620.0;
  s.dt_s = 1e-3;
  s.end_time_s = 1.0;
  return s;
}

inline Scene periodic_box(double width_m, double height_m) {
  Scene s = walled_box(width_m, height_m);
  s.domain.sides = {BoundaryKind::periodic, BoundaryKind::periodic, BoundaryKind::periodic,
                    BoundaryKind::periodic};
  return s;
}

inline void random_gas(Scene& s, double area_fraction, double temperature_m2_s2) {
  RandomPlacement rp;
  rp.area_fraction = area_fraction;
  rp.temperature_m2_s2 = temperature_m2_s2;
  s.particles.random = rp;
}

}  // namespace riser::test
