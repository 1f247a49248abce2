#include "render/quantities.hpp"

#include <algorithm>
#include <cmath>

namespace riser::render {
namespace {

struct ColorEntry {
  ParticleColor kind;
  const char* name;
  const char* label;
};
constexpr ColorEntry kColors[] = {
    {ParticleColor::vertical_velocity, "vertical_velocity", "particle v_y (m/s)"},
    {ParticleColor::speed, "speed", "particle speed (m/s)"},
    {ParticleColor::relative_speed, "relative_speed", "speed / rms speed"},
    {ParticleColor::spin, "spin", "particle spin (rad/s)"},
    {ParticleColor::id, "id", "particle id"},
};

struct FieldEntry {
  FieldKind kind;
  const char* name;
  const char* label;
};
constexpr FieldEntry kFields[] = {
    {FieldKind::none, "none", ""},
    {FieldKind::solids_fraction, "solids_fraction", "solids fraction 1 - eps"},
    {FieldKind::gas_speed, "gas_speed", "gas speed (m/s)"},
    {FieldKind::gas_u, "gas_u", "gas u_x (m/s)"},
    {FieldKind::gas_v, "gas_v", "gas u_y (m/s)"},
    {FieldKind::pressure, "pressure", "p - p_outlet (Pa)"},
    {FieldKind::vorticity, "vorticity", "gas vorticity (1/s)"},
};

// The velocity scale of a scene: the inlet gas velocity, at least 1 m/s.
double velocity_scale(const Snapshot& s) { return std::max(1.0, std::abs(s.parameters.gas_velocity_m_s)); }

Range symmetric(double half) { return {-half, half}; }

Range data_range(const std::vector<double>& v) {
  if (v.empty()) return {0.0, 1.0};
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  if (*hi - *lo < 1e-12 * std::max(1.0, std::abs(*hi))) return {*lo - 0.5, *hi + 0.5};
  return {*lo, *hi};
}

}  // namespace

std::optional<ParticleColor> particle_color_from_name(std::string_view name) {
  for (const auto& e : kColors)
    if (name == e.name) return e.kind;
  return std::nullopt;
}
std::optional<FieldKind> field_from_name(std::string_view name) {
  for (const auto& e : kFields)
    if (name == e.name) return e.kind;
  return std::nullopt;
}
std::string name_of(ParticleColor c) {
  for (const auto& e : kColors)
    if (e.kind == c) return e.name;
  return "?";
}
std::string name_of(FieldKind f) {
  for (const auto& e : kFields)
    if (e.kind == f) return e.name;
  return "?";
}
std::string particle_color_names() {
  std::string out;
  for (const std::string& name : particle_color_list()) out += (out.empty() ? "" : ", ") + name;
  return out;
}
std::vector<std::string> particle_color_list() {
  std::vector<std::string> out;
  for (const auto& e : kColors) out.emplace_back(e.name);
  return out;
}
std::string field_names() {
  std::string out;
  for (const std::string& name : field_list()) out += (out.empty() ? "" : ", ") + name;
  return out;
}
std::vector<std::string> field_list() {
  std::vector<std::string> out;
  for (const auto& e : kFields) out.emplace_back(e.name);
  return out;
}
std::string label_of(ParticleColor c) {
  for (const auto& e : kColors)
    if (e.kind == c) return e.label;
  return "";
}
std::string label_of(FieldKind f) {
  for (const auto& e : kFields)
    if (e.kind == f) return e.label;
  return "";
}

std::vector<double> particle_values(const Snapshot& s, ParticleColor c) {
  std::vector<double> out(s.particles());
  double inverse_rms = 0.0;
  if (c == ParticleColor::relative_speed) {
    double sum = 0.0;
    for (std::size_t i = 0; i < out.size(); ++i) sum += s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i];
    inverse_rms = sum > 0.0 ? std::sqrt(static_cast<double>(out.size()) / sum) : 0.0;
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    switch (c) {
      case ParticleColor::vertical_velocity: out[i] = s.vy[i]; break;
      case ParticleColor::speed: out[i] = std::hypot(s.vx[i], s.vy[i]); break;
      case ParticleColor::relative_speed: out[i] = std::hypot(s.vx[i], s.vy[i]) * inverse_rms; break;
      case ParticleColor::spin: out[i] = s.omega[i]; break;
      case ParticleColor::id: out[i] = static_cast<double>(s.id[i]); break;
    }
  }
  return out;
}

std::vector<double> field_values(const Snapshot& s, FieldKind f) {
  const SnapshotGas& g = s.gas;
  switch (f) {
    case FieldKind::none: return {};
    case FieldKind::solids_fraction: return g.solids_fraction;
    case FieldKind::gas_u: return g.u;
    case FieldKind::gas_v: return g.v;
    case FieldKind::pressure: return g.pressure;
    case FieldKind::vorticity: return g.vorticity;
    case FieldKind::gas_speed: {
      std::vector<double> out(g.u.size());
      for (std::size_t k = 0; k < out.size(); ++k) out[k] = std::hypot(g.u[k], g.v[k]);
      return out;
    }
  }
  return {};
}

Range particle_range(const Snapshot& s, ParticleColor c) {
  switch (c) {
    // Half the gas velocity: clusters falling at ~1 m/s stand out against the rising flow.
    case ParticleColor::vertical_velocity: return symmetric(0.5 * velocity_scale(s));
    case ParticleColor::speed: return {0.0, velocity_scale(s)};
    // Twice the rms speed holds all but a few percent of a Maxwellian gas (2-D: exp(-4)).
    case ParticleColor::relative_speed: return {0.0, 2.0};
    // Spin of a particle rolling at the velocity scale: omega = 2 v / d.
    case ParticleColor::spin: {
      const double r = s.radius.empty() ? 2.5e-4 : s.radius.front();
      return symmetric(0.1 * velocity_scale(s) / r);
    }
    case ParticleColor::id: return data_range(particle_values(s, c));
  }
  return {};
}

Range field_range(const Snapshot& s, FieldKind f) {
  switch (f) {
    case FieldKind::none: return {};
    // Dilute riser flow: clusters are a few percent; a random close packing is ~0.6.
    case FieldKind::solids_fraction: return {0.0, 0.05};
    case FieldKind::gas_speed: return {0.0, 2.0 * velocity_scale(s)};
    case FieldKind::gas_u: return symmetric(0.2 * velocity_scale(s));
    case FieldKind::gas_v: return {-velocity_scale(s), 2.0 * velocity_scale(s)};
    case FieldKind::pressure: return data_range(s.gas.pressure);
    case FieldKind::vorticity: {
      // The shear of the inlet velocity across a few cells.
      return symmetric(velocity_scale(s) / std::max(4.0 * s.gas.dx, 1e-6));
    }
  }
  return {};
}

bool is_diverging(ParticleColor c) { return c == ParticleColor::vertical_velocity || c == ParticleColor::spin; }
bool is_diverging(FieldKind f) {
  return f == FieldKind::gas_u || f == FieldKind::vorticity;
}

}  // namespace riser::render
