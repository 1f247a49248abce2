// The coupling per particle (issue 3): void fraction, and forces with their reaction, on
// the riser grid (16 x 400 cells, 0.08 x 2 m) with particles spread through it.
#include <benchmark/benchmark.h>

#include <random>

#include "engine/coupling.hpp"
#include "engine/particle_forces.hpp"

namespace {

riser::GasGridSpec riser_grid() {
  riser::GasGridSpec g;
  using K = riser::GasBoundaryKind;
  g.sides = {riser::GasSide{K::no_slip}, riser::GasSide{K::no_slip}, riser::GasSide{K::inflow, 5.0},
             riser::GasSide{K::outflow}};
  return g;
}

riser::ParticleArrays spread(int n) {
  riser::ParticleArrays p;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ux(2.5e-4, 0.08 - 2.5e-4), uy(2.5e-4, 2.0 - 2.5e-4);
  for (int k = 0; k < n; ++k) p.add(k, ux(rng), uy(rng), 0.0, 1.4, 0.0, 5e-4, 2620.0);
  return p;
}

void BM_VoidFraction(benchmark::State& state) {
  riser::GasSolver gas(riser_grid(), riser::GasProperties{}, riser::GasSolverSettings{});
  const auto p = spread(static_cast<int>(state.range(0)));
  for (auto _ : state) riser::compute_void_fraction(p, riser::PorosityModel::hoomans3d, gas);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_ForcesAndReaction(benchmark::State& state) {
  riser::GasSolver gas(riser_grid(), riser::GasProperties{}, riser::GasSolverSettings{});
  const auto p = spread(static_cast<int>(state.range(0)));
  const bool lift = state.range(1) != 0;
  const riser::GasState air{1.426, 1.81e-5};
  for (auto _ : state) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const riser::Vec2 slip = riser::interpolate_gas_velocity(gas, p.x[i], p.y[i]) - riser::Vec2{p.vx[i], p.vy[i]};
      riser::Vec2 f = riser::drag_force(slip, 0.99, 5e-4, air);
      if (lift) {
        const riser::GasGradients g = riser::gas_gradients(gas, p.x[i], p.y[i]);
        f += riser::shear_lift_force(slip, g.dvdx, 0.99, 5e-4, air);
        f += riser::magnus_force(slip, p.omega[i] - 0.5 * g.vorticity, 0.99, 5e-4, air);
        benchmark::DoNotOptimize(riser::fluid_torque(p.omega[i] - 0.5 * g.vorticity, 5e-4, air));
      }
      riser::add_reaction(gas, p.x[i], p.y[i], f, 5e-4);
    }
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

BENCHMARK(BM_VoidFraction)->Arg(3000)->Arg(20000);
// Args: particles, lift forces and torque on (0/1).
BENCHMARK(BM_ForcesAndReaction)->Args({3000, 0})->Args({3000, 1})->Args({20000, 0});

}  // namespace
