#pragma once
// The momentum balance of a bed blown from below (issue 35): what the gas's pressure field
// carries, what the particles feel, and what they weigh, each per unit slab area (Pa).
#include <cmath>

#include "engine/coupling.hpp"
#include "engine/particle_forces.hpp"
#include "engine/simulation.hpp"

namespace riser::test {

struct BedBalance {
  // Eq. 10 at steady state, 0 = -eps grad p - S_p - eps rho g, summed over the faces
  // between cell centres: sum eps_f (p_below - p_above) over the rows, the mean of the
  // columns, less the gas's own weight. It equals the drag the gas exerts on the particles
  // whose drag lands on those faces (all of them, below the top row).
  double pressure_carries_pa = 0.0;
  // Eq. 2 at each particle from the present gas, worked out here from the fields (not by
  // the coupling), summed vertically.
  double drag_pa = 0.0;
  double weight_pa = 0.0;
};

inline BedBalance bed_balance(const Simulation& sim) {
  const Scene& s = sim.scene();
  const GasSolver& gas = *sim.gas();
  const int nx = gas.grid().nx, ny = gas.grid().ny;
  const double area = s.domain.width * s.particles.diameter_m, g = std::abs(s.gravity_m_s2.y);
  BedBalance b;
  for (int i = 0; i < nx; ++i)
    for (int j = 1; j < ny; ++j) {
      const double eps_f = 0.5 * (gas.void_fraction()(i, j - 1) + gas.void_fraction()(i, j));
      const double rho_f = 0.5 * (gas.density()(i, j - 1) + gas.density()(i, j));
      b.pressure_carries_pa += (eps_f * (gas.pressure()(i, j - 1) - gas.pressure()(i, j)) - eps_f * rho_f * g * gas.dy()) / nx;
    }
  const GasState air{s.gas.properties.density(), s.gas.properties.viscosity_pa_s};
  const ParticleArrays& p = sim.particles();
  for (std::size_t k = 0; k < p.size(); ++k) {
    const int i = std::clamp(static_cast<int>(p.x[k] / gas.dx()), 0, nx - 1);
    const int j = std::clamp(static_cast<int>(p.y[k] / gas.dy()), 0, ny - 1);
    const Vec2 slip = interpolate_gas_velocity(gas, p.x[k], p.y[k]) - Vec2{p.vx[k], p.vy[k]};
    b.drag_pa += drag_force(slip, gas.void_fraction()(i, j), 2.0 * p.radius[k], air).y / area;
    b.weight_pa += p.mass[k] * g / area;
  }
  return b;
}

}  // namespace riser::test
