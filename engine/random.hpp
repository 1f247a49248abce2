#pragma once
// Deterministic random numbers: the same seed gives the same numbers with any standard
// library (std:: distributions are implementation-defined, so they are not used).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

namespace riser {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal by Box-Muller.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = 0.0;
    while (u <= 0.0) u = uniform();
    const double r = std::sqrt(-2.0 * std::log(u));
    const double phi = 2.0 * std::numbers::pi * uniform();
    spare_ = r * std::sin(phi);
    has_spare_ = true;
    return r * std::cos(phi);
  }
  std::uint64_t next_u64() { return engine_(); }

  // The complete state as text (the standard's portable form of the engine), for checkpoints.
  std::string state() const {
    std::ostringstream out;
    out << engine_ << ' ' << has_spare_ << ' ' << std::hexfloat << spare_;
    return out.str();
  }
  // Returns false, leaving this generator unchanged, if the text is not such a state.
  bool set_state(const std::string& text) {
    std::istringstream in(text);
    std::mt19937_64 e;
    bool has = false;
    std::string spare;
    if (!(in >> e >> has >> spare)) return false;
    char* end = nullptr;
    const double v = std::strtod(spare.c_str(), &end);
    if (end == spare.c_str() || *end != '\0') return false;
    engine_ = e;
    has_spare_ = has;
    spare_ = v;
    return true;
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace riser
