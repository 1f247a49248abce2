#include "engine/stability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "engine/gas_solver.hpp"
#include "engine/particle_forces.hpp"
#include "engine/simulation.hpp"
#include "engine/worker_pool.hpp"

namespace riser {

std::optional<DtLimit> gas_dt_limit(const Scene& s) {
  if (!s.gas.enabled) return std::nullopt;
  const double dx = s.domain.width / s.gas.cells_x, dy = s.domain.height / s.gas.cells_y;
  const double nu = s.gas.properties.viscosity_pa_s / s.gas.properties.density();
  const double u = std::abs(s.gas.inflow_velocity_m_s);
  const double rate = 2.0 * nu * (1.0 / (dx * dx) + 1.0 / (dy * dy)) + u * (1.0 / dx + 1.0 / dy);
  DtLimit l;
  l.max_dt_s = 1.0 / rate;
  l.reason = fmt::format("the explicit gas step is unstable above {:.3g} s for {:g} m/s through {:.3g} x {:.3g} mm "
                         "cells (Courant and diffusion limits together)",
                         l.max_dt_s, u, dx * 1e3, dy * 1e3);
  l.remedy = fmt::format("use time.dt <= {:.3g} s, or coarser gas cells", l.max_dt_s);
  return l;
}

std::vector<std::string> dt_limit_violations(const Scene& s) {
  std::vector<std::string> out;
  for (const auto& limit : {gas_dt_limit(s)})
    if (limit && s.dt_s > limit->max_dt_s)
      out.push_back(fmt::format("{:g} s cannot be stable: {}; {}", s.dt_s, limit->reason, limit->remedy));
  return out;
}

namespace {

std::string gas_hint(const GasSolver& gas, double dt) {
  const double stable = gas.stable_dt();
  return fmt::format("the gas's own explicit limit for the flow reached is {:.3g} s against dt = {:g} s{}", stable,
                     dt,
                     dt > stable ? ": dt is above it; reduce time.dt" : "");
}

}  // namespace

namespace {

// Whether sound(begin, end) holds on every chunk of [0, n), the chunks shared among the
// pool's threads when there is one.
template <class Sound>
bool sound_everywhere(WorkerPool* pool, std::size_t n, std::size_t min_parallel, const Sound& sound) {
  if (!pool) return sound(0, n);
  std::vector<char> part_sound(static_cast<std::size_t>(pool->threads()), 1);
  pool->for_each_part(
      n, [&](std::size_t part, std::size_t begin, std::size_t end) { part_sound[part] = sound(begin, end) ? 1 : 0; },
      min_parallel);
  return std::all_of(part_sound.begin(), part_sound.end(), [](char c) { return c != 0; });
}

}  // namespace

std::optional<std::string> find_instability(const Simulation& sim, WorkerPool* pool) {
  const ParticleArrays& p = sim.particles();
  const Domain& d = sim.scene().domain;
  const double t = sim.time();
  // One branch-free pass finds whether anything is wrong (comparisons fail on NaN, and
  // |v| <= max fails on infinity too); only then the slow pass finds what.
  const double margin = std::max(d.width, d.height);
  const double big = std::numeric_limits<double>::max();
  const bool all_sound = sound_everywhere(pool, p.size(), WorkerPool::kMinParallel, [&](std::size_t b, std::size_t e) {
    bool sound = true;
    for (std::size_t i = b; i < e; ++i)
      sound &= (p.x[i] > -margin) & (p.x[i] < d.width + margin) & (p.y[i] > -margin) & (p.y[i] < d.height + margin) &
               (std::abs(p.vx[i]) <= big) & (std::abs(p.vy[i]) <= big) & (std::abs(p.omega[i]) <= big);
    return sound;
  });
  for (std::size_t i = 0; i < p.size() && !all_sound; ++i) {
    const bool finite = std::isfinite(p.x[i]) && std::isfinite(p.y[i]) && std::isfinite(p.vx[i]) &&
                        std::isfinite(p.vy[i]) && std::isfinite(p.omega[i]);
    // Outflow sides remove particles at the end of the step; anything far beyond the
    // domain has been flung there by a diverging force.
    const bool inside = p.x[i] > -margin && p.x[i] < d.width + margin && p.y[i] > -margin && p.y[i] < d.height + margin;
    if (!finite || !inside)
      return fmt::format("at t = {:g} s particle {} has position ({:g}, {:g}) m and velocity ({:g}, {:g}) m/s{}", t,
                         p.id[i], p.x[i], p.y[i], p.vx[i], p.vy[i],
                         sim.gas() ? "; " + gas_hint(*sim.gas(), sim.scene().dt_s) : std::string());
  }
  if (const GasSolver* gas = sim.gas()) {
    const int nx = gas->grid().nx, ny = gas->grid().ny;
    const bool gas_sound =
        sound_everywhere(pool, static_cast<std::size_t>(ny), GasSolver::kMinParallelRows, [&](std::size_t b, std::size_t e) {
          bool sound = true;
          for (int j = static_cast<int>(b); j < static_cast<int>(e); ++j)
            for (int i = 0; i < nx; ++i)
              sound &= (gas->pressure()(i, j) > 0.0) & (gas->pressure()(i, j) <= big) &
                       (std::abs(gas->u()(i, j)) <= big) & (std::abs(gas->v()(i, j)) <= big);
          return sound;
        });
    for (int j = 0; j < ny && !gas_sound; ++j)
      for (int i = 0; i < nx; ++i) {
        const double pr = gas->pressure()(i, j), u = gas->u()(i, j), v = gas->v()(i, j);
        if (!(pr > 0.0) || !std::isfinite(pr) || !std::isfinite(u) || !std::isfinite(v))
          return fmt::format("at t = {:g} s the gas in cell ({}, {}) at ({:.3g}, {:.3g}) m has pressure {:g} Pa and "
                             "velocity ({:g}, {:g}) m/s; {}",
                             t, i, j, (i + 0.5) * gas->dx(), (j + 0.5) * gas->dy(), pr, u, v,
                             gas_hint(*gas, sim.scene().dt_s));
      }
  }
  return std::nullopt;
}

std::string describe_fastest_particle(const Simulation& sim) {
  const ParticleArrays& p = sim.particles();
  if (p.size() == 0) return "there are no particles";
  std::size_t fastest = 0;
  double top = -1.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // The larger component, not the norm: the norm of a huge velocity overflows.
    const double speed = std::max(std::abs(p.vx[i]), std::abs(p.vy[i]));
    if (speed > top) top = speed, fastest = i;
  }
  return fmt::format("the fastest particle, {}, is at ({:g}, {:g}) m with velocity ({:g}, {:g}) m/s", p.id[fastest],
                     p.x[fastest], p.y[fastest], p.vx[fastest], p.vy[fastest]);
}

}  // namespace riser
