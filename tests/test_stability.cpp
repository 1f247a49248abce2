// The health check after every step (engine/stability.hpp): a state that is not finite
// stops the run with where and when, instead of propagating.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "engine/event_driver.hpp"
#include "engine/simulation.hpp"
#include "engine/stability.hpp"
#include "scene_builders.hpp"

namespace riser {
namespace {

// A 2 x 20 cm walled column of still air in 5 mm cells, under gravity.
Scene gas_column() {
  Scene s = test::walled_box(0.02, 0.2);
  s.gas.enabled = true;
  s.gas.cells_x = 4;
  s.gas.cells_y = 40;
  s.gravity_m_s2 = {0.0, -9.81};
  return s;
}

// The message of the StepFailure the next step must throw ("" if it does not).
std::string failure_of_next_step(Simulation& sim) {
  try {
    sim.step();
  } catch (const StepFailure& e) {
    return e.what();
  }
  return "";
}

TEST(Stability, AStateThatIsNotFiniteStopsTheStepAndSaysWhereAndWhen) {
  // Smooth collisions never read a spin, so a spin that is not a number survives the
  // flight unnoticed by the events: the check after the step finds it.
  Scene s = test::walled_box(0.01, 0.01);
  s.dt_s = 1e-3;
  s.particles.list.push_back({0.005, 0.005, 0.1, 0.0, std::numeric_limits<double>::quiet_NaN()});
  s.particles.list.push_back({0.002, 0.002, 0.0, 0.1, 0.0});
  Simulation sim(s);
  const std::string what = failure_of_next_step(sim);
  ASSERT_FALSE(what.empty()) << "the step should have stopped";
  EXPECT_NE(what.find("went unstable at t = 0.001 s"), std::string::npos) << what;
  EXPECT_NE(what.find("particle 0 has position"), std::string::npos) << what;
}

TEST(Stability, AnOverflowingSpeedStopsTheStepWithTheFastestParticleNamed) {
  // 1e254 m/s is finite, its square is not: the drag per unit slip is infinite and the
  // implicit exchange's weights are no numbers. The gas step cannot factorise its pressure
  // operator; the run stops there, as a step failure naming the particle.
  Scene s = gas_column();
  s.dt_s = 1e-4;
  s.particles.list.push_back({0.01, 0.1, 1e254, 0.0, 0.0});
  s.particles.list.push_back({0.005, 0.05, 0.0, 0.0, 0.0});
  Simulation sim(s);
  const std::string what = failure_of_next_step(sim);
  ASSERT_FALSE(what.empty()) << "the step should have stopped";
  EXPECT_NE(what.find("the gas step failed at t = 0 s"), std::string::npos) << what;
  EXPECT_NE(what.find("the fastest particle, 0, is at (0.01, 0.1) m with velocity (1e+254, "),
            std::string::npos)
      << what;
}

TEST(Stability, TheDragNeedsNoLoadTimeLimit) {
  // The implicit drag is stable at any loading: only the gas's own explicit limit remains,
  // and a dt far beyond a particle's drag relaxation time is accepted.
  Scene s = gas_column();
  s.dt_s = 5e-3;  // far below the gas's limit in still air, far above no particle's tau
  EXPECT_TRUE(dt_limit_violations(s).empty());
  s.gas.inflow_velocity_m_s = 5.0;
  s.domain.sides[static_cast<int>(Side::bottom)] = BoundaryKind::inflow;
  EXPECT_FALSE(dt_limit_violations(s).empty());  // 5 m/s through 5 mm cells: the Courant limit
}

}  // namespace
}  // namespace riser
