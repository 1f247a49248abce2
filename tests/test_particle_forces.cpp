// Forces of the gas on a particle (MODEL.md 4, paper Eqs. 2-8 and Table 1) against the
// reference values of MODEL.md 9 and values computed by hand from Table 1.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "engine/particle_forces.hpp"

namespace riser {
namespace {

constexpr double kPi = std::numbers::pi;
const GasState kAir{1.426, 1.81e-5};
constexpr double kD = 5e-4, kRhoP = 2620.0, kG = 9.81;

TEST(ParticleForces, TerminalVelocityOfTheRiserParticle) {
  // MODEL.md 9: 3.58 m/s at Re_p = 141 with C_d = 0.935 (0.5 % is the tolerance).
  const double vt = terminal_velocity(kD, kRhoP, kG, kAir);
  EXPECT_NEAR(vt, 3.58, 0.005 * 3.58);
  const double re = particle_reynolds(1.0, vt, kD, kAir);
  EXPECT_NEAR(re, 141.0, 1.0);
  EXPECT_NEAR(drag_coefficient(re), 0.935, 0.005);
  // At the terminal velocity the drag balances the weight exactly.
  const double weight = kRhoP * kPi * kD * kD * kD / 6.0 * kG;
  EXPECT_NEAR(drag_force({0.0, vt}, 1.0, kD, kAir).y, weight, 1e-9 * weight);
}

TEST(ParticleForces, DragCoefficientBranches) {
  EXPECT_NEAR(drag_coefficient(1.0), 24.0 * 1.15, 1e-12);
  EXPECT_NEAR(drag_coefficient(999.0), 24.0 / 999.0 * (1.0 + 0.15 * std::pow(999.0, 0.687)), 1e-12);
  EXPECT_DOUBLE_EQ(drag_coefficient(1000.0), 0.44);
  EXPECT_DOUBLE_EQ(drag_coefficient(5000.0), 0.44);
}

TEST(ParticleForces, DragCoefficientsOfABlockAgreeWithTheScalarLaw) {
  // The force loop's batch (vector exp and log) against drag_coefficient, odd counts too
  // (the last one alone), zero and negative Re (no slip), both sides of Re = 1000, and
  // Re from creeping flow to the riser's cluster slips. libmvec's exp and log are within
  // 4 ulp; the coefficient inherits about 1e-15 relative.
  std::vector<double> re = {0.0, -1.0, 1e-6, 0.3, 1.0, 7.5, 141.0, 999.0, 999.999, 1000.0, 5000.0};
  for (double r = 1e-3; r < 2000.0; r *= 1.37) re.push_back(r);
  for (std::size_t n : {re.size(), re.size() - 1, std::size_t{1}, std::size_t{0}}) {
    std::vector<double> cd(n, -1.0);
    drag_coefficients(re.data(), cd.data(), n);
    for (std::size_t k = 0; k < n; ++k) {
      const double exact = drag_coefficient(re[k]);
      EXPECT_NEAR(cd[k], exact, 4e-15 * std::abs(exact)) << "Re = " << re[k] << ", n = " << n;
    }
  }
}

TEST(ParticleForces, VoidageFunctionsOfARowAgreeWithTheScalarOne) {
  // eps^-2.7 of a gas row two at a time against voidage_function, from packed to clear gas.
  std::vector<double> eps;
  for (double e = 0.35; e <= 1.0; e += 0.013) eps.push_back(e);
  eps.push_back(1.0);
  for (std::size_t n : {eps.size(), eps.size() - 1, std::size_t{1}}) {
    std::vector<double> out(n, -1.0);
    voidage_functions(eps.data(), out.data(), n);
    for (std::size_t k = 0; k < n; ++k)
      EXPECT_NEAR(out[k], voidage_function(eps[k]), 4e-15 * voidage_function(eps[k])) << "eps = " << eps[k];
  }
  double one = 1.0, v = 0.0;
  voidage_functions(&one, &v, 1);
  EXPECT_EQ(v, 1.0);
}

TEST(ParticleForces, StokesLimitAndRichardsonZaki) {
  // With C_d = 24/Re_p (1 + 0.15 Re_p^0.687) and Re_p proportional to eps,
  // F = 3 pi mu d w eps^-3.7 (1 + 0.15 Re_p^0.687): Stokes drag as the slip vanishes.
  for (double eps : {1.0, 0.9, 0.6}) {
    for (double w : {1e-7, 1e-3, 0.1}) {
      const double f = drag_force({w, 0.0}, eps, kD, kAir).x;
      const double re = particle_reynolds(eps, w, kD, kAir);
      const double stokes = 3.0 * kPi * kAir.viscosity_pa_s * kD * w * std::pow(eps, -3.7);
      EXPECT_NEAR(f / stokes, 1.0 + 0.15 * std::pow(re, 0.687), 1e-12) << eps << " " << w;
    }
  }
  // The force points along the slip.
  const Vec2 f = drag_force({1.0, -2.0}, 0.8, kD, kAir);
  EXPECT_NEAR(f.x * -2.0 - f.y * 1.0, 0.0, 1e-15);
  EXPECT_GT(f.x, 0.0);
}

TEST(ParticleForces, ShearLiftAgainstTable1ByHand) {
  const double chi = 200.0;  // 1/s
  const double re_chi = kAir.density_kg_m3 * chi * kD * kD / (4.0 * kAir.viscosity_pa_s);
  for (double w : {0.3, 1.0, 3.0}) {  // Re_p about 12, 39, 118: both branches
    const double re = particle_reynolds(1.0, w, kD, kAir);
    const double sa = 8.225 * std::sqrt(re_chi) / re;
    const double xi = kD * chi / (2.0 * w);
    const double expected =
        re <= 40.0 ? sa * ((1 - 0.3314 * std::sqrt(xi)) * std::exp(-re / 10) + 0.3314 * std::sqrt(xi))
                   : sa * 0.0741 * std::sqrt(re_chi);
    EXPECT_NEAR(shear_lift_coefficient(re, chi, w, kD, kAir), expected, 1e-12) << w;
    const Vec2 f = shear_lift_force({0.0, w}, chi, 1.0, kD, kAir);
    EXPECT_NEAR(f.x, 0.125 * kPi * kD * kD * expected * kAir.density_kg_m3 * w * w, 1e-18);
    EXPECT_EQ(f.y, 0.0);
    // The sign follows the gradient (Eq. 5).
    EXPECT_LT(shear_lift_force({0.0, w}, -chi, 1.0, kD, kAir).x, 0.0);
  }
}

TEST(ParticleForces, ShearLiftBranchesAreConsistentAtRe40) {
  // MODEL.md 4: with Re_chi and xi as printed, Re_chi = xi Re_p / 2, so at Re_p = 40 the
  // upper branch 0.0741 Re_chi^1/2 equals Mei's 0.3314 xi^1/2 term (0.0741 sqrt 20 =
  // 0.3314) and the branches differ by exactly (1 - 0.3314 xi^1/2) exp(-4).
  const double w = 40.0 * kAir.viscosity_pa_s / (kAir.density_kg_m3 * kD);
  for (double chi : {10.0, 100.0, 1000.0}) {
    const double re_chi = kAir.density_kg_m3 * chi * kD * kD / (4.0 * kAir.viscosity_pa_s);
    const double sa = 8.225 * std::sqrt(re_chi) / 40.0;
    const double root_xi = std::sqrt(kD * chi / (2.0 * w));
    const double below = shear_lift_coefficient(40.0, chi, w, kD, kAir);
    const double above = shear_lift_coefficient(40.0 * (1 + 1e-12), chi, w, kD, kAir);
    EXPECT_NEAR(above / (sa * 0.3314 * root_xi), 1.0, 2e-4) << chi;  // 4 digits in Table 1
    EXPECT_NEAR((below - above) / (sa * (1 - 0.3314 * root_xi) * std::exp(-4.0)), 1.0, 0.01) << chi;
  }
}

TEST(ParticleForces, MagnusDirectionAndTable1Branches) {
  // Gas rising past the particle (w = +y) and counter-clockwise relative spin: the force
  // is w x omega / |omega| = +x.
  const double w = 1.0, omega = 500.0;
  const Vec2 f = magnus_force({0.0, w}, omega, 1.0, kD, kAir);
  EXPECT_GT(f.x, 0.0);
  EXPECT_EQ(f.y, 0.0);
  EXPECT_LT(magnus_force({0.0, w}, -omega, 1.0, kD, kAir).x, 0.0);
  const double gamma = kD * omega / (2.0 * w);
  EXPECT_NEAR(magnus_coefficient(5.0, omega, w, kD), 2.0 * gamma, 1e-15);
  EXPECT_NEAR(magnus_coefficient(100.0, omega, w, kD), 3.8 * gamma / 10.0, 1e-15);
  EXPECT_NEAR(magnus_coefficient(800.0, omega, w, kD), 0.40 * gamma, 1e-15);
  const double re = particle_reynolds(1.0, w, kD, kAir);
  EXPECT_NEAR(f.x, 0.125 * kPi * kD * kD * magnus_coefficient(re, omega, w, kD) * kAir.density_kg_m3 * w, 1e-18);
}

TEST(ParticleForces, FluidTorqueCreepingLimitAndDennis) {
  // Below Re_omega = 10: torque = -pi mu d^3 omega_r (MODEL.md 4 decision).
  const double omega = 100.0;
  ASSERT_LT(rotational_reynolds(omega, kD, kAir), 10.0);
  EXPECT_NEAR(fluid_torque(omega, kD, kAir), -kPi * kAir.viscosity_pa_s * std::pow(kD, 3) * omega, 1e-22);
  // Table 1 values at Re_omega = 15, 30, 100.
  EXPECT_NEAR(torque_coefficient(15.0), (5.32 / std::sqrt(15.0) + 37.2 / 15.0) / kPi, 1e-14);
  EXPECT_NEAR(torque_coefficient(30.0), (6.44 / std::sqrt(30.0) + 32.2 / 30.0) / kPi, 1e-14);
  EXPECT_NEAR(torque_coefficient(100.0), (6.45 / 10.0 + 32.1 / 100.0) / kPi, 1e-14);
  // The creeping limit nearly meets Dennis at Re_omega = 10 (1.60 against 1.72).
  EXPECT_NEAR(torque_coefficient(10.0) / torque_coefficient(10.0 + 1e-9), 1.0, 0.08);
  // It opposes the spin.
  EXPECT_GT(fluid_torque(-5000.0, kD, kAir), 0.0);
}

TEST(ParticleForces, SpinDownFollowsEq8) {
  // I d omega/dt = T(omega): in the creeping range omega(t) = omega0 exp(-pi mu d^3 t / I).
  const double m = kRhoP * kPi * kD * kD * kD / 6.0, inertia = m * kD * kD / 10.0;
  const double omega0 = 50.0, dt = 1e-5;
  double omega = omega0;
  const double rate = kPi * kAir.viscosity_pa_s * std::pow(kD, 3) / inertia;
  const int steps = static_cast<int>(1.0 / rate / dt);  // one e-folding time
  for (int k = 0; k < steps; ++k) omega += dt * fluid_torque(omega, kD, kAir) / inertia;
  const double exact = omega0 * std::exp(-rate * steps * dt);
  // Explicit Euler: relative error about rate dt / 2 per e-folding.
  EXPECT_NEAR(omega / exact, 1.0, rate * dt);
}

}  // namespace
}  // namespace riser
