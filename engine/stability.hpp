#pragma once
// Limits a scene's dt must respect, checked before the run, and the health of a running
// state, checked after every step (docs/stability.md).
//
// Before the run only limits that no state of the run can escape are enforced: a dt above
// them cannot be stable. The drag needs none: it is implicit in the gas's and the
// particles' new velocities, stable at any loading. A run may still reach a state whose
// own limits are tighter (a gas jet faster than the inlet); the health check stops it
// there with a diagnostic instead of letting garbage propagate.
#include <optional>
#include <string>

#include "engine/scene.hpp"

namespace riser {

class WorkerPool;

class Simulation;

struct DtLimit {
  double max_dt_s = 0.0;
  std::string reason;  // what sets the limit, with its numbers
  std::string remedy;  // what would work instead
};

// The explicit gas step (MODEL.md 5): convection and diffusion together,
// dt <= 1 / (2 nu (1/dx^2 + 1/dy^2) + U (1/dx + 1/dy)), with U the fastest speed the
// boundaries impose (the interstitial speed is never below the superficial inlet speed).
std::optional<DtLimit> gas_dt_limit(const Scene& s);

// Every limit the scene's dt exceeds, as "time.dt = X s exceeds ..." messages.
std::vector<std::string> dt_limit_violations(const Scene& s);

// Non-finite or non-physical values in the particles or the gas (positions outside every
// bound, NaN or infinite velocities, a pressure that is not positive), described with
// where and when; nullopt when the state is sound. With a pool, the threads share the
// scan, each over the particles and rows its own loops wrote.
std::optional<std::string> find_instability(const Simulation& sim, WorkerPool* pool = nullptr);

// The fastest particle, where it is and how fast it moves: the first suspect when a step
// cannot be solved although every value is still finite.
std::string describe_fastest_particle(const Simulation& sim);

}  // namespace riser
