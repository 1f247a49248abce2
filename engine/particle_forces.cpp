#include "engine/particle_forces.hpp"

#include <cmath>
#include <numbers>

#include <emmintrin.h>

namespace riser {

namespace {
constexpr double kPi = std::numbers::pi;
// glibc's vector exp and log of two doubles (libmvec's x86-64 ABI, SSE2 registers; the
// library picks its SSE4.1 code where the processor has it).
extern "C" __m128d _ZGVbN2v_exp(__m128d);
extern "C" __m128d _ZGVbN2v_log(__m128d);
double sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }
// x^p for x > 0 as exp(p ln x): a third of glibc's pow here, which rounds correctly where
// the drag law needs no better than a few ulps (the relative error is about |p ln x| ulps).
double positive_power(double x, double p) { return std::exp(p * std::log(x)); }
}  // namespace

double particle_reynolds(double eps, double slip_speed, double d, const GasState& gas) {
  return eps * gas.density_kg_m3 * slip_speed * d / gas.viscosity_pa_s;
}

double drag_coefficient(double re) {
  if (re <= 0.0) return 0.0;  // no slip: the force vanishes anyway
  return re < 1000.0 ? 24.0 / re * (1.0 + 0.15 * positive_power(re, 0.687)) : 0.44;
}

namespace {

double coefficient_given_power(double re, double re_0687) {
  if (re <= 0.0) return 0.0;
  return re < 1000.0 ? 24.0 / re * (1.0 + 0.15 * re_0687) : 0.44;
}
}  // namespace

void drag_coefficients(const double* re, double* cd, std::size_t n) {
  const __m128d one = _mm_set1_pd(1.0), exponent = _mm_set1_pd(0.687), zero = _mm_setzero_pd();
  std::size_t k = 0;
  for (; k + 1 < n; k += 2) {
    const __m128d r = _mm_loadu_pd(re + k);
    // Not positive: the coefficient is 0 whatever the power, so take the log of 1 there.
    const __m128d positive = _mm_cmpgt_pd(r, zero);
    const __m128d safe = _mm_or_pd(_mm_and_pd(positive, r), _mm_andnot_pd(positive, one));
    alignas(16) double power[2];
    _mm_store_pd(power, _ZGVbN2v_exp(_mm_mul_pd(exponent, _ZGVbN2v_log(safe))));
    cd[k] = coefficient_given_power(re[k], power[0]);
    cd[k + 1] = coefficient_given_power(re[k + 1], power[1]);
  }
  if (k < n) cd[k] = drag_coefficient(re[k]);
}

double voidage_function(double eps) { return positive_power(eps, -2.7); }

void voidage_functions(const double* eps, double* voidage, std::size_t n) {
  const __m128d exponent = _mm_set1_pd(-2.7);
  std::size_t k = 0;
  for (; k + 1 < n; k += 2)
    _mm_storeu_pd(voidage + k, _ZGVbN2v_exp(_mm_mul_pd(exponent, _ZGVbN2v_log(_mm_loadu_pd(eps + k)))));
  if (k < n) voidage[k] = voidage_function(eps[k]);
}

double drag_per_slip_given(double cd, double w, double voidage, double d, const GasState& gas) {
  return 0.125 * kPi * d * d * cd * gas.density_kg_m3 * w * voidage;
}

double stokes_drag_per_slip(double eps, double voidage, double d, const GasState& gas) {
  // C_d |w| -> 24 mu / (eps rho d) as Re_p -> 0 (Eqs. 3-4), so k -> 3 pi mu d eps^-1 eps^-2.7.
  return 3.0 * kPi * gas.viscosity_pa_s * d * voidage / eps;
}

double drag_per_slip(double w, double eps, double voidage, double d, const GasState& gas) {
  return drag_per_slip_given(drag_coefficient(particle_reynolds(eps, w, d, gas)), w, voidage, d, gas);
}

Vec2 drag_force(Vec2 slip, double eps, double d, const GasState& gas) {
  const double w = norm(slip);
  if (w == 0.0) return {};
  return drag_per_slip(w, eps, voidage_function(eps), d, gas) * slip;
}

double shear_lift_coefficient(double re_p, double chi, double w, double d, const GasState& gas) {
  if (re_p <= 0.0 || chi == 0.0 || w == 0.0) return 0.0;
  const double re_chi = gas.density_kg_m3 * std::abs(chi) * d * d / (4.0 * gas.viscosity_pa_s);
  const double saffman = 8.225 * std::sqrt(re_chi) / re_p;
  if (re_p <= 40.0) {
    const double root_xi = std::sqrt(d * std::abs(chi) / (2.0 * w));
    return saffman * ((1.0 - 0.3314 * root_xi) * std::exp(-re_p / 10.0) + 0.3314 * root_xi);
  }
  return saffman * 0.0741 * std::sqrt(re_chi);
}

Vec2 shear_lift_force(Vec2 slip, double chi, double eps, double d, const GasState& gas) {
  const double w = norm(slip);
  const double c = shear_lift_coefficient(particle_reynolds(eps, w, d, gas), chi, w, d, gas);
  return {0.125 * kPi * d * d * c * gas.density_kg_m3 * w * w * sign(chi), 0.0};
}

double magnus_coefficient(double re_p, double omega_r, double w, double d) {
  if (w == 0.0) return 0.0;
  const double gamma = d * std::abs(omega_r) / (2.0 * w);
  if (re_p < 10.0) return 2.0 * gamma;
  if (re_p < 500.0) return 3.8 * gamma / std::sqrt(re_p);
  return 0.40 * gamma;
}

Vec2 magnus_force(Vec2 slip, double omega_r, double eps, double d, const GasState& gas) {
  const double w = norm(slip);
  if (w == 0.0 || omega_r == 0.0) return {};
  const double c = magnus_coefficient(particle_reynolds(eps, w, d, gas), omega_r, w, d);
  // (w x omega_r e_z) / |omega_r| = sign(omega_r) (w_y, -w_x).
  const Vec2 dir = sign(omega_r) * Vec2{slip.y, -slip.x};
  return (0.125 * kPi * d * d * c * gas.density_kg_m3 * w) * dir;
}

double rotational_reynolds(double omega_r, double d, const GasState& gas) {
  return gas.density_kg_m3 * std::abs(omega_r) * d * d / (4.0 * gas.viscosity_pa_s);
}

double torque_coefficient(double re) {
  if (re <= 0.0) return 0.0;
  if (re <= 10.0) return 16.0 / re;
  double alpha = 6.45, beta = 32.1;
  if (re <= 20.0) {
    alpha = 5.32;
    beta = 37.2;
  } else if (re <= 50.0) {
    alpha = 6.44;
    beta = 32.2;
  }
  return (alpha / std::sqrt(re) + beta / re) / kPi;
}

double fluid_torque(double omega_r, double d, const GasState& gas) {
  const double c = torque_coefficient(rotational_reynolds(omega_r, d, gas));
  return -kPi * std::pow(d, 5) * c * gas.density_kg_m3 * std::abs(omega_r) * omega_r / 64.0;
}

double terminal_velocity(double d, double rho_p, double g, const GasState& gas) {
  const double weight = rho_p * kPi * d * d * d / 6.0 * g;
  double lo = 0.0, hi = 1.0;
  while (drag_force({0.0, hi}, 1.0, d, gas).y < weight) hi *= 2.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (drag_force({0.0, mid}, 1.0, d, gas).y < weight ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace riser
