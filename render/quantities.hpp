#pragma once
// What colours the particles and which gas field lies under them: names for the command
// line and the GUI, labels with units, values from a Snapshot, and fixed colour ranges so
// that the colours of a movie mean the same thing in every frame.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/snapshot.hpp"

namespace riser::render {

// relative_speed: speed over the frame's rms speed, for gases that cool (a cluster is
// colder than the space around it at every temperature).
enum class ParticleColor { vertical_velocity, speed, relative_speed, spin, id };
enum class FieldKind { none, solids_fraction, gas_speed, gas_u, gas_v, pressure, vorticity };

std::optional<ParticleColor> particle_color_from_name(std::string_view name);
std::optional<FieldKind> field_from_name(std::string_view name);
std::string name_of(ParticleColor c);
std::string name_of(FieldKind f);
// "vertical_velocity, speed, relative_speed, spin, id", for error messages and help.
std::string particle_color_names();
std::vector<std::string> particle_color_list();  // the same names, in order (the GUI's menu)
std::string field_names();
std::vector<std::string> field_list();  // the same names, in order

std::string label_of(ParticleColor c);  // with units, for the scalar bar
std::string label_of(FieldKind f);

struct Range {
  double low = 0.0, high = 1.0;
};

// Values per particle / per gas cell (row by row from the bottom).
std::vector<double> particle_values(const Snapshot& s, ParticleColor c);
std::vector<double> field_values(const Snapshot& s, FieldKind f);

// Colour ranges from the physics of the scene, not from the frame: vertical velocity and
// vorticity are symmetric about zero (falling clusters blue, rising suspension red).
Range particle_range(const Snapshot& s, ParticleColor c);
Range field_range(const Snapshot& s, FieldKind f);

// Whether the colour map is diverging (blue-white-red about zero) or sequential.
bool is_diverging(ParticleColor c);
bool is_diverging(FieldKind f);

}  // namespace riser::render
