#pragma once
// Whole-system measurements at a synchronised instant: energies, momentum, granular
// temperature and the geometric invariants (overlap, containment) the tests assert.
#include <cstdint>

#include "engine/domain.hpp"
#include "engine/particles.hpp"
#include "engine/vec2.hpp"

namespace riser {

struct EnergyMomentum {
  double translational_j = 0.0;  // sum m v^2 / 2
  double rotational_j = 0.0;     // sum I omega^2 / 2
  Vec2 momentum;                 // sum m v, kg m/s
  double mass_kg = 0.0;
  double temperature_m2_s2 = 0.0;  // granular temperature <|v - <v>|^2>/2 (2-D)
  double total_j() const { return translational_j + rotational_j; }
};

EnergyMomentum measure_energy_momentum(const ParticleArrays& p);

// Gravitational potential energy sum m (-g . r), J.
double potential_energy(const ParticleArrays& p, Vec2 gravity);

// How a gas-less scene under gravity falls and settles (the app's live plots), with heights
// along -g from the domain's lowest corner (for gravity along -y: y above the floor).
struct FallReading {
  double height_m = 0.0;  // of the centre of mass
  // Kinetic energy (with spin) plus sum m |g| (h_i - r_i): what the particles could still
  // lose if each came to rest on the floor. A bouncing ball keeps e^2 of it at a bounce.
  double energy_above_floor_j = 0.0;
};
FallReading read_fall(const ParticleArrays& p, Vec2 gravity, const Domain& domain);

struct OverlapReport {
  double max_depth_m = 0.0;      // deepest pair or wall overlap (0 if none)
  std::int64_t pair_a = -1, pair_b = -1;  // slots of the deepest overlapping pair, if any
  std::int64_t wall_particle = -1;        // slot of the deepest wall overlap, if deeper
};

// Deepest overlap among all pairs (minimum image on periodic sides) and against walls.
OverlapReport measure_overlap(const ParticleArrays& p, const Domain& domain);

// Particles whose centre is outside the domain (beyond `tolerance_m`) on a wall, inflow or
// periodic side. Particles beyond an outflow side are not counted.
std::int64_t count_outside(const ParticleArrays& p, const Domain& domain, double tolerance_m);

}  // namespace riser
