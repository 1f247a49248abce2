#pragma once
// The forces and torque of the gas on one particle (MODEL.md 4; paper Eqs. 1-8, Table 1).
// Pure functions of the local state; the coupling evaluates them at each particle.
// Conventions: slip w = u - v (gas velocity at the particle minus particle velocity);
// omega_r = omega - (1/2) curl u (Eq. 7), a z-component in 2-D.
#include <cstddef>

#include "engine/vec2.hpp"

namespace riser {

struct GasState {
  double density_kg_m3 = 1.426;
  double viscosity_pa_s = 1.81e-5;
};

// Eq. 4: Re_p = eps rho_g |u - v| d / mu_g.
double particle_reynolds(double eps, double slip_speed, double diameter_m, const GasState& gas);
// Eq. 3 (Rowe and Henwood 1961): 24/Re (1 + 0.15 Re^0.687) below Re = 1000, 0.44 above.
double drag_coefficient(double re_p);
// drag_coefficient of n Reynolds numbers at once, for a loop over many particles: the
// power Re^0.687 two at a time through glibc's vector maths (libmvec, within 4 ulp of
// exp and log; drag_coefficient's own power is within a few ulp of pow), the rest as
// drag_coefficient. So each coefficient agrees with drag_coefficient's to a few ulp, not
// bit for bit.
void drag_coefficients(const double* re_p, double* drag_coefficient, std::size_t n);
// Eq. 2: (1/8) pi d^2 C_d rho_g |w| w eps^-2.7 (Richardson-Zaki).
Vec2 drag_force(Vec2 slip, double eps, double diameter_m, const GasState& gas);
// The same force in two parts, for a loop over many particles: Eq. 2's voidage function
// eps^-2.7, which particles in one gas cell share, and the force per unit slip velocity k
// (F = k w) at slip speed |w| > 0. drag_force(w, eps, d, gas) is
// drag_per_slip(|w|, eps, voidage_function(eps), d, gas) w, bit for bit.
double voidage_function(double eps);
// voidage_function of n void fractions at once, two at a time through libmvec (as
// drag_coefficients: within a few ulp of voidage_function, not bit for bit).
void voidage_functions(const double* eps, double* voidage, std::size_t n);
double drag_per_slip(double slip_speed, double eps, double voidage, double diameter_m, const GasState& gas);
// The limit of drag_per_slip at zero slip (Stokes' law with Eq. 2's voidage function and
// the eps of Eq. 4): 3 pi mu_g d voidage / eps.
double stokes_drag_per_slip(double eps, double voidage, double diameter_m, const GasState& gas);
// drag_per_slip with its drag coefficient computed beforehand, drag_coefficient(Re_p), bit
// for bit, so that a loop can compute the coefficients of many particles in one pass.
double drag_per_slip_given(double drag_coefficient, double slip_speed, double voidage, double diameter_m,
                           const GasState& gas);

// Table 1, Saffman (1965) with Mei's (1992) correction, for the gradient
// chi = d(u_y - v_y)/dx (MODEL.md 4: Re_chi = rho |chi| d^2 / (4 mu), xi = d |chi| / (2 |w|)).
double shear_lift_coefficient(double re_p, double chi, double slip_speed, double diameter_m,
                              const GasState& gas);
// Eq. 5: along x only, (1/8) pi d^2 C_LG rho |w|^2 sign(chi).
Vec2 shear_lift_force(Vec2 slip, double chi, double eps, double diameter_m, const GasState& gas);

// Table 1: C_LM = 2 gamma (Re_p < 10), 3.8 gamma Re_p^-1/2 (10..500, Oesterle 1994),
// 0.40 gamma (above, Tsuji et al. 1985), gamma = d |omega_r| / (2 |w|). As printed, the
// branches do not join at Re_p = 10 and 500.
double magnus_coefficient(double re_p, double omega_r, double slip_speed, double diameter_m);
// Eq. 6: (1/8) pi d^2 C_LM rho |w| (w x omega_r) / |omega_r|.
Vec2 magnus_force(Vec2 slip, double omega_r, double eps, double diameter_m, const GasState& gas);

// Re_omega = rho |omega_r| d^2 / (4 mu) (Table 1).
double rotational_reynolds(double omega_r, double diameter_m, const GasState& gas);
// Table 1 (Dennis et al. 1980) above Re_omega = 10; below, the creeping-flow limit
// C_m = 16 / Re_omega (MODEL.md 4 decision: torque -pi mu d^3 omega_r).
double torque_coefficient(double re_omega);
// Eq. 8: I d omega/dt = -(1/64) pi d^5 C_m rho |omega_r| omega_r.
double fluid_torque(double omega_r, double diameter_m, const GasState& gas);

// The terminal velocity of a single particle falling through still gas under gravity g with
// gravity and drag only (Eq. 1 at steady state, eps = 1), by bisection.
double terminal_velocity(double diameter_m, double density_kg_m3, double g, const GasState& gas);

}  // namespace riser
