#pragma once
// `output.paraview_interval`: ParaView files of a run (particles.pvd, gas.pvd and their
// .vtp/.vti files) in its output directory, written by render/'s VTK writers.
#include <filesystem>

#include "engine/simulation.hpp"
#include "render/paraview_export.hpp"

namespace riser::app {

class ParaviewOutput {
 public:
  // A fresh run writes its first files now; a resumed one continues the series.
  ParaviewOutput(const std::filesystem::path& dir, const Simulation& sim, bool resumed);
  void after_step(const Simulation& sim);

 private:
  void write(const Simulation& sim);
  std::filesystem::path dir_;
  std::uint64_t every_steps_;
  render::PvdSeries particles_, gas_;
};

}  // namespace riser::app
