#pragma once
// ParaView files (issue 4): particles as .vtp (velocity, spin, id, radius), gas fields as
// .vti (cell data), each series indexed by a .pvd collection, written with VTK's own XML
// writers (binary, zlib-compressed) and replaced atomically.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "engine/snapshot.hpp"

namespace riser::render {

void write_particles_vtp(const std::filesystem::path& path, const Snapshot& s);
// Requires s.has_gas.
void write_gas_vti(const std::filesystem::path& path, const Snapshot& s);

// A time series of files, listed in `name`.pvd next to them.
class PvdSeries {
 public:
  // A new series (an older .pvd of that name is replaced at the first add()).
  explicit PvdSeries(std::filesystem::path pvd);
  // Continues the series in an existing .pvd, keeping its entries up to time t_s (a
  // resumed run); a missing file starts a new series.
  PvdSeries(std::filesystem::path pvd, double t_s);

  // The name for the next file of the series, e.g. "particles_00012.vtp".
  std::string next_file(const std::string& stem, const std::string& extension) const;
  // Records `file` (relative to the .pvd) at time t_s and rewrites the .pvd.
  void add(double t_s, const std::string& file);
  std::size_t size() const { return entries_.size(); }

 private:
  std::filesystem::path pvd_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace riser::render
