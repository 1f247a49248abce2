#include "engine/snapshot.hpp"

#include "engine/coupling.hpp"
#include "engine/simulation.hpp"

namespace riser {

SnapshotParameters snapshot_parameters(const Scene& s) {
  SnapshotParameters p{s.particle_collision, s.wall_collision, s.gas.enabled ? s.gas.inflow_velocity_m_s : 0.0,
                       s.forces.shear_lift, s.forces.magnus_lift, s.forces.fluid_torque};
  p.walls = false;
  for (Side side : {Side::left, Side::right, Side::bottom, Side::top}) p.walls = p.walls || s.domain.reflects(side);
  return p;
}

Snapshot take_snapshot(const Simulation& sim) {
  const Scene& s = sim.scene();
  const ParticleArrays& p = sim.particles();
  Snapshot out;
  out.title = s.title;
  out.time_s = sim.time();
  out.steps = sim.steps();
  out.width_m = s.domain.width;
  out.height_m = s.domain.height;
  out.parameters = snapshot_parameters(s);
  out.x = p.x;
  out.y = p.y;
  out.vx = p.vx;
  out.vy = p.vy;
  out.omega = p.omega;
  out.radius = p.radius;
  out.id = p.id;
  if (const GasSolver* gas = sim.gas()) {
    out.has_gas = true;
    SnapshotGas& g = out.gas;
    g.nx = gas->grid().nx;
    g.ny = gas->grid().ny;
    g.dx = gas->dx();
    g.dy = gas->dy();
    const auto n = static_cast<std::size_t>(g.nx) * g.ny;
    for (auto* v : {&g.solids_fraction, &g.u, &g.v, &g.pressure, &g.vorticity}) v->reserve(n);
    const double p_out = s.gas.properties.pressure_pa;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        g.solids_fraction.push_back(1.0 - gas->void_fraction()(i, j));
        g.u.push_back(0.5 * (gas->u()(i, j) + gas->u()(i + 1, j)));
        g.v.push_back(0.5 * (gas->v()(i, j) + gas->v()(i, j + 1)));
        g.pressure.push_back(gas->pressure()(i, j) - p_out);
        g.vorticity.push_back(gas_gradients(*gas, (i + 0.5) * g.dx, (j + 0.5) * g.dy).vorticity);
      }
  }
  return out;
}

}  // namespace riser
