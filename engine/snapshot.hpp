#pragma once
// A copy of what a picture needs at one instant (issue 5): the renderer and the GUI work on
// a Snapshot, never on the live engine, so the engine never waits for drawing. Gas fields
// are at cell centres, row by row from the bottom (index j * nx + i).
#include <cstdint>
#include <string>
#include <vector>

#include "engine/collision_model.hpp"

namespace riser {

class Simulation;
struct Scene;

struct SnapshotParameters {
  CollisionParams particle, wall;
  double gas_velocity_m_s = 0.0;  // superficial, at the inlet
  bool shear_lift = false, magnus_lift = false, fluid_torque = false;
  bool walls = true;  // whether any side reflects particles (the wall parameters apply)
};

struct SnapshotGas {
  int nx = 0, ny = 0;
  double dx = 0.0, dy = 0.0;
  std::vector<double> solids_fraction;  // 1 - eps
  std::vector<double> u, v;             // interstitial velocity, m/s
  std::vector<double> pressure;         // Pa, relative to the outlet pressure
  std::vector<double> vorticity;        // 1/s
};

struct Snapshot {
  std::string title;
  double time_s = 0.0;
  std::uint64_t steps = 0;
  double width_m = 0.0, height_m = 0.0;
  SnapshotParameters parameters;
  std::vector<double> x, y, vx, vy, omega, radius;
  std::vector<std::uint64_t> id;
  bool has_gas = false;
  SnapshotGas gas;

  std::size_t particles() const { return x.size(); }
};

// The collision, gas and force parameters of a scene (a running simulation's scene holds the
// live changes), and whether its domain has walls.
SnapshotParameters snapshot_parameters(const Scene& s);
Snapshot take_snapshot(const Simulation& sim);

}  // namespace riser
