#include "app/paraview_output.hpp"

#include <algorithm>
#include <cmath>

#include "engine/snapshot.hpp"

namespace riser::app {

ParaviewOutput::ParaviewOutput(const std::filesystem::path& dir, const Simulation& sim, bool resumed)
    : dir_(dir),
      every_steps_(std::max<std::uint64_t>(
          1, static_cast<std::uint64_t>(std::llround(sim.scene().output.paraview_interval_s / sim.scene().dt_s)))),
      particles_(resumed ? render::PvdSeries(dir / "particles.pvd", sim.time())
                         : render::PvdSeries(dir / "particles.pvd")),
      gas_(resumed ? render::PvdSeries(dir / "gas.pvd", sim.time()) : render::PvdSeries(dir / "gas.pvd")) {
  if (!resumed) write(sim);
}

void ParaviewOutput::after_step(const Simulation& sim) {
  if (sim.steps() % every_steps_ == 0) write(sim);
}

void ParaviewOutput::write(const Simulation& sim) {
  const Snapshot s = take_snapshot(sim);
  const std::string vtp = particles_.next_file("particles", "vtp");
  render::write_particles_vtp(dir_ / vtp, s);
  particles_.add(s.time_s, vtp);
  if (s.has_gas) {
    const std::string vti = gas_.next_file("gas", "vti");
    render::write_gas_vti(dir_ / vti, s);
    gas_.add(s.time_s, vti);
  }
}

}  // namespace riser::app
