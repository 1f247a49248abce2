#pragma once
// Haff's law for a freely cooling gas of smooth inelastic disks in a periodic box (MODEL.md
// 9; Haff 1983): T(t) = T0 / (1 + t/t0)^2 while the gas stays homogeneous.
#include <cmath>
#include <limits>
#include <numbers>

namespace riser {

// t0 = 4 / ((1 - e^2) omega0), omega0 = 2 d n g2 sqrt(pi T0) (Enskog), with the contact value
// g2 = (1 - 7 nu/16) / (1 - nu)^2 and T0 = <|v|^2>/2 in m^2/s^2 (kinetic energy per mass);
// infinite for e = 1 or a gas at rest.
inline double haff_time_s(double diameter_m, double number_density_m2, double e, double temperature_m2_s2) {
  const double nu = number_density_m2 * std::numbers::pi * diameter_m * diameter_m / 4.0;
  const double g2 = (1.0 - 7.0 * nu / 16.0) / ((1.0 - nu) * (1.0 - nu));
  const double omega0 = 2.0 * diameter_m * number_density_m2 * g2 * std::sqrt(std::numbers::pi * temperature_m2_s2);
  const double rate = (1.0 - e * e) * omega0 / 4.0;
  return rate > 0.0 ? 1.0 / rate : std::numeric_limits<double>::infinity();
}

inline double haff_temperature(double temperature0_m2_s2, double t_s, double t0_s) {
  const double x = 1.0 + t_s / t0_s;
  return temperature0_m2_s2 / (x * x);
}

}  // namespace riser
