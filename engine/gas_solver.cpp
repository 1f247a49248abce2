#include "engine/gas_solver.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#include <fmt/format.h>
#endif

#include "engine/pressure_correction.hpp"

namespace riser {
namespace {

constexpr int kLeft = 0, kRight = 1, kBottom = 2, kTop = 3;

// Van Leer's limiter (a bounded second-order face value): phi_f = phi_U + psi(r)/2 (phi_D -
// phi_U), r = (phi_U - phi_UU)/(phi_D - phi_U), psi = (r + |r|)/(1 + |r|). With a = phi_U -
// phi_UU and b = phi_D - phi_U this is phi_U + a b / (a + b) where a b > 0, else phi_U:
// the same value with one division instead of two.
double face_value(double uu, double u, double d, ConvectionScheme scheme) {
  if (scheme == ConvectionScheme::upwind) return u;
  const double a = u - uu, b = d - u;
  return a * b > 0.0 ? u + a * b / (a + b) : u;
}

}  // namespace

double upwind_face_value(double flux, double m2, double m1, double p1, double p2, ConvectionScheme scheme) {
  return flux >= 0.0 ? face_value(m2, m1, p1, scheme) : face_value(p2, p1, m1, scheme);
}

double upwind_face_value_selected(double flux, double m2, double m1, double p1, double p2, ConvectionScheme scheme) {
#if defined(__SSE2__)
  const __m128d zero = _mm_setzero_pd();
  const __m128d up = _mm_cmpge_sd(_mm_set_sd(flux), zero);  // all ones where flux >= 0
  auto select = [](__m128d mask, double a, double b) {
    return _mm_or_pd(_mm_and_pd(mask, _mm_set_sd(a)), _mm_andnot_pd(mask, _mm_set_sd(b)));
  };
  const __m128d far = select(up, m2, p2), near = select(up, m1, p1), down = select(up, p1, m1);
  if (scheme == ConvectionScheme::upwind) return _mm_cvtsd_f64(near);
  const __m128d a = _mm_sub_sd(near, far), b = _mm_sub_sd(down, near);
  const __m128d ab = _mm_mul_sd(a, b);
  // Where a b <= 0 the quotient may be 0/0; it is not chosen.
  const __m128d limited = _mm_add_sd(near, _mm_div_sd(ab, _mm_add_sd(a, b)));
  const __m128d smooth = _mm_cmpgt_sd(ab, zero);
  return _mm_cvtsd_f64(_mm_or_pd(_mm_and_pd(smooth, limited), _mm_andnot_pd(smooth, near)));
#else
  return upwind_face_value(flux, m2, m1, p1, p2, scheme);
#endif
}

FacePair upwind_face_values_selected(FacePair flux, FacePair m2, FacePair m1, FacePair p1, FacePair p2,
                                     ConvectionScheme scheme) {
#if defined(__SSE2__)
  auto pack = [](FacePair v) { return _mm_set_pd(v.second, v.first); };
  auto unpack = [](__m128d v) {
    alignas(16) double lanes[2];
    _mm_store_pd(lanes, v);
    return FacePair{lanes[0], lanes[1]};
  };
  const __m128d zero = _mm_setzero_pd();
  const __m128d up = _mm_cmpge_pd(pack(flux), zero);
  auto select = [](__m128d mask, __m128d a, __m128d b) { return _mm_or_pd(_mm_and_pd(mask, a), _mm_andnot_pd(mask, b)); };
  const __m128d vm1 = pack(m1), vp1 = pack(p1);
  const __m128d far = select(up, pack(m2), pack(p2)), near = select(up, vm1, vp1), down = select(up, vp1, vm1);
  if (scheme == ConvectionScheme::upwind) return unpack(near);
  const __m128d a = _mm_sub_pd(near, far), b = _mm_sub_pd(down, near);
  const __m128d ab = _mm_mul_pd(a, b);
  const __m128d limited = _mm_add_pd(near, _mm_div_pd(ab, _mm_add_pd(a, b)));
  const __m128d smooth = _mm_cmpgt_pd(ab, zero);
  return unpack(select(smooth, limited, near));
#else
  return {upwind_face_value_selected(flux.first, m2.first, m1.first, p1.first, p2.first, scheme),
          upwind_face_value_selected(flux.second, m2.second, m1.second, p1.second, p2.second, scheme)};
#endif
}

GasSolver::~GasSolver() = default;
GasSolver::GasSolver(GasSolver&&) noexcept = default;
GasSolver& GasSolver::operator=(GasSolver&&) noexcept = default;

GasSolver::GasSolver(const GasGridSpec& grid, const GasProperties& gas,
                     const GasSolverSettings& settings)
    : grid_(grid),
      gas_(gas),
      settings_(settings),
      dx_(grid.width_m / grid.nx),
      dy_(grid.height_m / grid.ny),
      p_(grid.nx, grid.ny, gas.pressure_pa),
      rho_(grid.nx, grid.ny, gas.density()),
      eps_(grid.nx, grid.ny, 1.0),
      eps_next_(grid.nx, grid.ny, 1.0),
      rho_old_(grid.nx, grid.ny, gas.density()),
      eps_old_(grid.nx, grid.ny, 1.0),
      u_(grid.nx + 1, grid.ny, 0.0),
      v_(grid.nx, grid.ny + 1, 0.0),
      src_u_(grid.nx + 1, grid.ny, 0.0),
      src_v_(grid.nx, grid.ny + 1, 0.0),
      beta_u_(src_u_),
      beta_v_(src_v_),
      drag_u_(src_u_),
      drag_v_(src_v_),
      keep_u_(grid.nx + 1, grid.ny, 1.0),
      keep_v_(grid.nx, grid.ny + 1, 1.0),
      u_star_(u_),
      v_star_(v_),
      pcor_(grid.nx, grid.ny, 0.0),
      pressure_(
          std::make_unique<PressureCorrection>(grid.nx, grid.ny, periodic_x(), periodic_y())) {
  apply_scalar_boundaries(eps_, false);
  apply_scalar_boundaries(rho_, false);
  apply_scalar_boundaries(p_, true);
  apply_velocity_boundaries(u_, v_);
}

void GasSolver::impose_velocity_boundaries() {
  apply_scalar_boundaries(eps_next_, false);
  apply_velocity_boundaries(u_, v_);
}

void GasSolver::set_worker_pool(WorkerPool* pool) {
  pool_ = pool;
  pressure_->set_worker_pool(pool);
}

void GasSolver::initialize(Vec2 superficial) {
  apply_scalar_boundaries(eps_next_, false);
  eps_ = eps_next_;
  eps_old_ = eps_next_;
  for (int j = 0; j < grid_.ny; ++j)
    for (int i = 0; i <= grid_.nx; ++i)
      u_(i, j) = superficial.x / (0.5 * (eps_(i - 1, j) + eps_(i, j)));
  for (int j = 0; j <= grid_.ny; ++j)
    for (int i = 0; i < grid_.nx; ++i)
      v_(i, j) = superficial.y / (0.5 * (eps_(i, j - 1) + eps_(i, j)));
  apply_velocity_boundaries(u_, v_);
}

void GasSolver::apply_scalar_boundaries(Field2D& f, bool pressure) const {
  const int nx = grid_.nx, ny = grid_.ny;
  const double p_out = gas_.pressure_pa;
  for (int j = 0; j < ny; ++j) {
    if (periodic_x()) {
      f(-1, j) = f(nx - 1, j);
      f(nx, j) = f(0, j);
    } else {
      // Outflow fixes the pressure on the face; elsewhere the gradient vanishes.
      const bool out_l = pressure && grid_.sides[kLeft].kind == GasBoundaryKind::outflow;
      const bool out_r = pressure && grid_.sides[kRight].kind == GasBoundaryKind::outflow;
      f(-1, j) = out_l ? 2.0 * p_out - f(0, j) : f(0, j);
      f(nx, j) = out_r ? 2.0 * p_out - f(nx - 1, j) : f(nx - 1, j);
    }
  }
  for (int i = -1; i <= nx; ++i) {
    if (periodic_y()) {
      f(i, -1) = f(i, ny - 1);
      f(i, ny) = f(i, 0);
    } else {
      const bool out_b = pressure && grid_.sides[kBottom].kind == GasBoundaryKind::outflow;
      const bool out_t = pressure && grid_.sides[kTop].kind == GasBoundaryKind::outflow;
      f(i, -1) = out_b ? 2.0 * p_out - f(i, 0) : f(i, 0);
      f(i, ny) = out_t ? 2.0 * p_out - f(i, ny - 1) : f(i, ny - 1);
    }
  }
}

void GasSolver::apply_velocity_boundaries(Field2D& u, Field2D& v) const {
  const int nx = grid_.nx, ny = grid_.ny;
  const GasSide &L = grid_.sides[kLeft], &R = grid_.sides[kRight];
  const GasSide &B = grid_.sides[kBottom], &T = grid_.sides[kTop];
  // Normal velocity on the boundary faces, and ghosts of the tangential velocity.
  for (int j = 0; j < ny; ++j) {
    if (periodic_x()) {
      u(nx, j) = u(0, j);
      u(-1, j) = u(nx - 1, j);
      u(nx + 1, j) = u(1, j);
      continue;
    }
    auto normal = [&](const GasSide& s, int face, int cell, double sign) {
      switch (s.kind) {
        case GasBoundaryKind::inflow:
          u(face, j) = sign * s.velocity_m_s / eps_next_(cell, j);
          break;
        case GasBoundaryKind::outflow:
          break;  // from the momentum equation
        default:
          u(face, j) = 0.0;
          break;
      }
    };
    normal(L, 0, 0, 1.0);
    normal(R, nx, nx - 1, -1.0);
    u(-1, j) = u(0, j);
    u(nx + 1, j) = u(nx, j);
  }
  for (int i = 0; i < nx; ++i) {
    if (periodic_y()) {
      v(i, ny) = v(i, 0);
      v(i, -1) = v(i, ny - 1);
      v(i, ny + 1) = v(i, 1);
      continue;
    }
    auto normal = [&](const GasSide& s, int face, int cell, double sign) {
      switch (s.kind) {
        case GasBoundaryKind::inflow:
          v(i, face) = sign * s.velocity_m_s / eps_next_(i, cell);
          break;
        case GasBoundaryKind::outflow:
          break;
        default:
          v(i, face) = 0.0;
          break;
      }
    };
    normal(B, 0, 0, 1.0);
    normal(T, ny, ny - 1, -1.0);
    v(i, -1) = v(i, 0);
    v(i, ny + 1) = v(i, ny);
  }
  // Tangential ghosts: mirror about the wall speed (no slip), copy (free slip, outflow),
  // or mirror about zero (inflow).
  auto ghost = [](const GasSide& s, double inner) {
    switch (s.kind) {
      case GasBoundaryKind::no_slip:
        return 2.0 * s.velocity_m_s - inner;
      case GasBoundaryKind::inflow:
        return -inner;
      default:
        return inner;
    }
  };
  for (int i = -1; i <= nx + 1; ++i) {
    if (periodic_y()) {
      u(i, -1) = u(i, ny - 1);
      u(i, ny) = u(i, 0);
    } else {
      u(i, -1) = ghost(B, u(i, 0));
      u(i, ny) = ghost(T, u(i, ny - 1));
    }
  }
  for (int j = -1; j <= ny + 1; ++j) {
    if (periodic_x()) {
      v(-1, j) = v(nx - 1, j);
      v(nx, j) = v(0, j);
    } else {
      v(-1, j) = ghost(L, v(0, j));
      v(nx, j) = ghost(R, v(nx - 1, j));
    }
  }
}

void GasSolver::cache_transport_fields() {
  // Each cell's and corner's terms are shared by the faces around them (a corner's shear
  // stress by four), so they are computed once here rather than once per face. The same
  // expressions as before, so the same bits.
  const int nx = grid_.nx, ny = grid_.ny;
  const double mu = gas_.viscosity_pa_s;
  const double inv_dx = 1.0 / dx_, inv_dy = 1.0 / dy_;
  const Field2D &u = u_, &v = v_;
  if (er_cell_.nx() != nx || er_cell_.ny() != ny) {
    er_cell_ = Field2D(nx, ny);
    eps_sxx_ = Field2D(nx, ny);
    eps_syy_ = Field2D(nx, ny);
    er_corner_ = Field2D(nx + 1, ny + 1);
    eps_sxy_ = Field2D(nx + 1, ny + 1);
  }
  {
    const std::vector<double>& e = eps_old_.values();
    const std::vector<double>& r = rho_old_.values();
    std::vector<double>& er = er_cell_.values();
    for (std::size_t k = 0; k < er.size(); ++k) er[k] = e[k] * r[k];
  }
  auto div = [&](int i, int j) {
    return (u(i + 1, j) - u(i, j)) * inv_dx + (v(i, j + 1) - v(i, j)) * inv_dy;
  };
  // Rows -1..ny of cells (ghosts included: the faces next to a side read them) and rows
  // 0..ny of corners, shared among the threads.
  for_rows(ny + 2, [&](int row_begin, int row_end) {
    for (int j = row_begin - 1; j < row_end - 1; ++j) {
      // Newtonian stress (MODEL.md 5): sigma = mu (grad u + grad u^T - 2/3 div u I), times
      // the cell's eps for div(eps sigma) (Eq. 10).
      for (int i = -1; i <= nx; ++i) {
        const double d = div(i, j);
        eps_sxx_(i, j) = eps_old_(i, j) * (mu * (2.0 * (u(i + 1, j) - u(i, j)) * inv_dx - 2.0 / 3.0 * d));
        eps_syy_(i, j) = eps_old_(i, j) * (mu * (2.0 * (v(i, j + 1) - v(i, j)) * inv_dy - 2.0 / 3.0 * d));
      }
      if (j < 0) continue;
      // Corners at (i dx, j dy): averages of the four cells around, and the shear stress.
      for (int i = 0; i <= nx; ++i) {
        er_corner_(i, j) =
            0.25 * (er_cell_(i - 1, j - 1) + er_cell_(i, j - 1) + er_cell_(i - 1, j) + er_cell_(i, j));
        const double eps_corner =
            0.25 * (eps_old_(i - 1, j - 1) + eps_old_(i, j - 1) + eps_old_(i - 1, j) + eps_old_(i, j));
        eps_sxy_(i, j) = eps_corner * (mu * ((u(i, j) - u(i, j - 1)) * inv_dy + (v(i, j) - v(i - 1, j)) * inv_dx));
      }
    }
  });
}

void GasSolver::predict_momentum(double dt, Vec2 g, Field2D& us, Field2D& vs) {
  const int nx = grid_.nx, ny = grid_.ny;
  const auto scheme = settings_.convection;
  const Field2D &u = u_, &v = v_, &p = p_;
  // Reciprocals of the spacings: about twenty divisions per face otherwise, which were
  // most of the predictor's time (docs/performance.md).
  const double inv_dx = 1.0 / dx_, inv_dy = 1.0 / dy_;
  cache_transport_fields();
  const Field2D &er = er_cell_, &er_corner = er_corner_;
  const Field2D &eps_sxx = eps_sxx_, &eps_syy = eps_syy_, &eps_sxy = eps_sxy_;
  // The transported value across a face, upwind of the mass flux, with its far neighbour.
  // Two faces' values at once (the east and west faces, or the north and south).
  auto pick = [&](FacePair flux, FacePair m2, FacePair m1, FacePair p1, FacePair p2) {
    return upwind_face_values_selected(flux, m2, m1, p1, p2, scheme);
  };

  // u faces: unknown where the side is not a prescribed-velocity boundary.
  const int i0 = periodic_x() || grid_.sides[kLeft].kind == GasBoundaryKind::outflow ? 0 : 1;
  const int i1 =
      periodic_x() ? nx - 1 : (grid_.sides[kRight].kind == GasBoundaryKind::outflow ? nx : nx - 1);
  for_rows(ny, [&](int row_begin, int row_end) {
    for (int j = row_begin; j < row_end; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const double er_f = 0.5 * (er(i - 1, j) + er(i, j));
        const double fe = er(i, j) * 0.5 * (u(i, j) + u(i + 1, j));
        const double fw = er(i - 1, j) * 0.5 * (u(i - 1, j) + u(i, j));
        const double fn = er_corner(i, j + 1) * 0.5 * (v(i - 1, j + 1) + v(i, j + 1));
        const double fs = er_corner(i, j) * 0.5 * (v(i - 1, j) + v(i, j));
        const auto [ue, uw] = pick({fe, fw}, {u(i - 1, j), u(std::max(i - 2, -1), j)}, {u(i, j), u(i - 1, j)},
                                   {u(i + 1, j), u(i, j)}, {u(std::min(i + 2, nx + 1), j), u(i + 1, j)});
        const auto [un, us_] = pick({fn, fs}, {u(i, std::max(j - 1, -1)), u(i, std::max(j - 2, -1))},
                                    {u(i, j), u(i, j - 1)}, {u(i, j + 1), u(i, j)}, {u(i, std::min(j + 2, ny)), u(i, j + 1)});
        const double conv = (fe * ue - fw * uw) * inv_dx + (fn * un - fs * us_) * inv_dy;
        const double visc = (eps_sxx(i, j) - eps_sxx(i - 1, j)) * inv_dx + (eps_sxy(i, j + 1) - eps_sxy(i, j)) * inv_dy;
        const double eps_f = 0.5 * (eps_next_(i - 1, j) + eps_next_(i, j));
        const double grad_p = (p(i, j) - p(i - 1, j)) * inv_dx;
        // Eq. 10: d(eps rho u)/dt = -div(eps rho u u) - eps grad p - S_p + div(eps sigma) + eps rho
        // g.
        // The drag b - beta u of the particles taken at the new velocity (implicit): then
        // no loading makes the exchange overshoot.
        const double m =
            er_f * u(i, j) + dt * (-conv + visc - eps_f * grad_p + er_f * g.x + src_u_(i, j) + drag_u_(i, j));
        const double er_next =
            0.5 * (eps_next_(i - 1, j) * rho_(i - 1, j) + eps_next_(i, j) * rho_(i, j));
        const double held = er_next + dt * beta_u_(i, j);
        us(i, j) = m / held;
        keep_u_(i, j) = er_next / held;
      }
    }
  });
  const int j0 = periodic_y() || grid_.sides[kBottom].kind == GasBoundaryKind::outflow ? 0 : 1;
  const int j1 =
      periodic_y() ? ny - 1 : (grid_.sides[kTop].kind == GasBoundaryKind::outflow ? ny : ny - 1);
  for_rows(j1 - j0 + 1, [&](int row_begin, int row_end) {
    for (int j = j0 + row_begin; j < j0 + row_end; ++j) {
      for (int i = 0; i < nx; ++i) {
        const double er_f = 0.5 * (er(i, j - 1) + er(i, j));
        const double fn = er(i, j) * 0.5 * (v(i, j) + v(i, j + 1));
        const double fs = er(i, j - 1) * 0.5 * (v(i, j - 1) + v(i, j));
        const double fe = er_corner(i + 1, j) * 0.5 * (u(i + 1, j - 1) + u(i + 1, j));
        const double fw = er_corner(i, j) * 0.5 * (u(i, j - 1) + u(i, j));
        const auto [vn, vs_] = pick({fn, fs}, {v(i, j - 1), v(i, std::max(j - 2, -1))}, {v(i, j), v(i, j - 1)},
                                    {v(i, j + 1), v(i, j)}, {v(i, std::min(j + 2, ny + 1)), v(i, j + 1)});
        const auto [ve, vw] = pick({fe, fw}, {v(std::max(i - 1, -1), j), v(std::max(i - 2, -1), j)},
                                   {v(i, j), v(i - 1, j)}, {v(i + 1, j), v(i, j)}, {v(std::min(i + 2, nx), j), v(i + 1, j)});
        const double conv = (fe * ve - fw * vw) * inv_dx + (fn * vn - fs * vs_) * inv_dy;
        const double visc = (eps_sxy(i + 1, j) - eps_sxy(i, j)) / dx_ + (eps_syy(i, j) - eps_syy(i, j - 1)) * inv_dy;
        const double eps_f = 0.5 * (eps_next_(i, j - 1) + eps_next_(i, j));
        const double grad_p = (p(i, j) - p(i, j - 1)) * inv_dy;
        const double m =
            er_f * v(i, j) + dt * (-conv + visc - eps_f * grad_p + er_f * g.y + src_v_(i, j) + drag_v_(i, j));
        const double er_next =
            0.5 * (eps_next_(i, j - 1) * rho_(i, j - 1) + eps_next_(i, j) * rho_(i, j));
        const double held = er_next + dt * beta_v_(i, j);
        vs(i, j) = m / held;
        keep_v_(i, j) = er_next / held;
      }
    }
  });
}

GasStepReport GasSolver::correct_pressure(double dt, Field2D& us, Field2D& vs) {
  // Continuity (Eq. 9) with rho^{n+1} = rho* + c p' and face fluxes eps_f rho_f u, where
  // u = u* - dt/rho_f grad p': a symmetric positive definite system for p'.
  const int nx = grid_.nx, ny = grid_.ny, n = nx * ny;
  const double c = gas_.compressibility();
  auto id = [nx](int i, int j) { return j * nx + i; };
  auto rho_face_x = [&](int i, int j) { return 0.5 * (rho_(i - 1, j) + rho_(i, j)); };
  auto rho_face_y = [&](int i, int j) { return 0.5 * (rho_(i, j - 1) + rho_(i, j)); };
  auto eps_face_x = [&](int i, int j) { return 0.5 * (eps_next_(i - 1, j) + eps_next_(i, j)); };
  auto eps_face_y = [&](int i, int j) { return 0.5 * (eps_next_(i, j - 1) + eps_next_(i, j)); };
  // The share of a correction a face keeps against its particles' drag (predict_momentum);
  // a periodic side's last face is its first.
  auto keep_x = [&](int i, int j) { return keep_u_(periodic_x() && i == nx ? 0 : i, j); };
  auto keep_y = [&](int i, int j) { return keep_v_(i, periodic_y() && j == ny ? 0 : j); };
  const bool out[4] = {grid_.sides[kLeft].kind == GasBoundaryKind::outflow,
                       grid_.sides[kRight].kind == GasBoundaryKind::outflow,
                       grid_.sides[kBottom].kind == GasBoundaryKind::outflow,
                       grid_.sides[kTop].kind == GasBoundaryKind::outflow};

  std::vector<double>& diag = pressure_->diag();
  std::vector<double>& west = pressure_->west();
  std::vector<double>& south = pressure_->south();
  Eigen::VectorXd& rhs = rhs_;
  rhs.resize(n);
  // Products with reciprocals, not divisions, in the assembly's inner loop.
  const double inv_dx = 1.0 / dx_, inv_dy = 1.0 / dy_, inv_dt = 1.0 / dt;
  const double dt_dx2 = dt / (dx_ * dx_), dt_dy2 = dt / (dy_ * dy_);
  for_rows(ny, [&](int row_begin, int row_end) {
    for (int j = row_begin; j < row_end; ++j) {
      for (int i = 0; i < nx; ++i) {
        const int row = id(i, j);
        // Mass residual with the predicted velocities.
        const double flux = (eps_face_x(i + 1, j) * rho_face_x(i + 1, j) * us(i + 1, j) -
                             eps_face_x(i, j) * rho_face_x(i, j) * us(i, j)) *
                                inv_dx +
                            (eps_face_y(i, j + 1) * rho_face_y(i, j + 1) * vs(i, j + 1) -
                             eps_face_y(i, j) * rho_face_y(i, j) * vs(i, j)) *
                                inv_dy;
        rhs[row] = -((eps_next_(i, j) * rho_(i, j) - eps_old_(i, j) * rho_old_(i, j)) * inv_dt + flux);
        double d = eps_next_(i, j) * c * inv_dt;
        // The coefficient of a face, dt eps_f / h^2; on an outflow face p' = 0 doubles it
        // into the diagonal.
        auto face = [&](bool interior, bool outflow, double eps_f, double dt_over_h2) {
          const double a = eps_f * dt_over_h2;
          if (interior)
            d += a;
          else if (outflow)
            d += 2.0 * a;
          return interior ? a : 0.0;
        };
        west[row] = face(i > 0 || periodic_x(), out[kLeft], eps_face_x(i, j) * keep_x(i, j), dt_dx2);
        face(i < nx - 1 || periodic_x(), out[kRight], eps_face_x(i + 1, j) * keep_x(i + 1, j), dt_dx2);
        south[row] = face(j > 0 || periodic_y(), out[kBottom], eps_face_y(i, j) * keep_y(i, j), dt_dy2);
        face(j < ny - 1 || periodic_y(), out[kTop], eps_face_y(i, j + 1) * keep_y(i, j + 1), dt_dy2);
        diag[row] = d;
      }
    }
  });
  Eigen::VectorXd& pc = pc_;
  const PressureSolveReport solved = pressure_->solve(rhs, settings_.tolerance, pc);

  GasStepReport rep;
  rep.iterations = solved.preconditioner_solves;
  rep.solver_residual = solved.relative_residual;
  Field2D& pcor = pcor_;
  // p' into the field with its ghosts: periodic wrap, minus the cell on an outflow face,
  // else zero gradient. Rows on their own, shared among the threads; the ghost rows below
  // and above need the first and last rows, so they follow.
  auto side_ghosts = [&](int j) {
    pcor(-1, j) = periodic_x() ? pcor(nx - 1, j) : (out[kLeft] ? -pcor(0, j) : pcor(0, j));
    pcor(nx, j) = periodic_x() ? pcor(0, j) : (out[kRight] ? -pcor(nx - 1, j) : pcor(nx - 1, j));
  };
  for_rows(ny, [&](int row_begin, int row_end) {
    for (int j = row_begin; j < row_end; ++j) {
      for (int i = 0; i < nx; ++i) pcor(i, j) = pc[id(i, j)];
      side_ghosts(j);
    }
  });
  for (int i = 0; i < nx; ++i) {
    pcor(i, -1) = periodic_y() ? pcor(i, ny - 1) : (out[kBottom] ? -pcor(i, 0) : pcor(i, 0));
    pcor(i, ny) = periodic_y() ? pcor(i, 0) : (out[kTop] ? -pcor(i, ny - 1) : pcor(i, ny - 1));
  }
  // Velocity correction on every face whose velocity is not prescribed (u = u* - dt/rho_f
  // grad p'); each face on its own, so rows are shared among the threads. The faces on
  // the sides are decided once, not per face, and the spacing is a reciprocal.
  const bool correct_left = periodic_x() || out[kLeft], correct_right = periodic_x() || out[kRight];
  const bool correct_bottom = periodic_y() || out[kBottom], correct_top = periodic_y() || out[kTop];
  for_rows(ny, [&](int row_begin, int row_end) {
    for (int j = row_begin; j < row_end; ++j) {
      auto correct_u = [&](int i) {
        us(i, j) -= dt / rho_face_x(i, j) * keep_x(i, j) * (pcor(i, j) - pcor(i - 1, j)) * inv_dx;
      };
      if (correct_left) correct_u(0);
      for (int i = 1; i < nx; ++i) correct_u(i);
      if (correct_right) correct_u(nx);
      for (int i = 0; i < nx; ++i) p_(i, j) += pcor(i, j);
    }
  });
  for_rows(ny + 1, [&](int row_begin, int row_end) {
    for (int j = row_begin; j < row_end; ++j) {
      if ((j == 0 && !correct_bottom) || (j == ny && !correct_top)) continue;
      for (int i = 0; i < nx; ++i)
        vs(i, j) -= dt / rho_face_y(i, j) * keep_y(i, j) * (pcor(i, j) - pcor(i, j - 1)) * inv_dy;
    }
  });
  return rep;
}

double GasSolver::continuity_residual(double dt) const {
  // The discrete Eq. 9 as the pressure correction posed it (face densities of the old
  // level), relative to rho/dt.
  const int nx = grid_.nx, ny = grid_.ny;
  const double c = gas_.compressibility();
  // Each row's worst, then the worst row: a maximum does not depend on the order.
  row_worst_.assign(ny, 0.0);
  for_rows(ny, [&](int row_begin, int row_end) {
    for (int j = row_begin; j < row_end; ++j) {
      double& worst = row_worst_[j];
      for (int i = 0; i < nx; ++i) {
        auto rfx = [&](int a, int b) { return 0.5 * (rho_old_(a - 1, b) + rho_old_(a, b)); };
        auto rfy = [&](int a, int b) { return 0.5 * (rho_old_(a, b - 1) + rho_old_(a, b)); };
        auto efx = [&](int a, int b) { return 0.5 * (eps_(a - 1, b) + eps_(a, b)); };
        auto efy = [&](int a, int b) { return 0.5 * (eps_(a, b - 1) + eps_(a, b)); };
        const double flux =
            (efx(i + 1, j) * rfx(i + 1, j) * u_(i + 1, j) - efx(i, j) * rfx(i, j) * u_(i, j)) /
                dx_ +
            (efy(i, j + 1) * rfy(i, j + 1) * v_(i, j + 1) - efy(i, j) * rfy(i, j) * v_(i, j)) / dy_;
        const double r = (eps_(i, j) * c * p_(i, j) - eps_old_(i, j) * rho_old_(i, j)) / dt + flux;
        worst = std::max(worst, std::abs(r) / (rho_old_(i, j) / dt));
      }
    }
  });
  return *std::max_element(row_worst_.begin(), row_worst_.end());
}

GasStepReport GasSolver::step(double dt, Vec2 g) {
  rho_old_ = rho_;
  eps_old_ = eps_;
  apply_scalar_boundaries(eps_next_, false);
  // Scratch fields kept between steps: an allocation per step costs more than the copy.
  Field2D& us = u_star_;
  Field2D& vs = v_star_;
  us = u_;
  vs = v_;
  apply_velocity_boundaries(u_, v_);
  predict_momentum(dt, g, us, vs);
  apply_velocity_boundaries(us, vs);
  GasStepReport rep = correct_pressure(dt, us, vs);
  std::swap(u_, u_star_);
  std::swap(v_, v_star_);
  eps_ = eps_next_;
  const double c = gas_.compressibility();
  for (int j = 0; j < grid_.ny; ++j)
    for (int i = 0; i < grid_.nx; ++i) rho_(i, j) = c * p_(i, j);
  apply_scalar_boundaries(p_, true);
  apply_scalar_boundaries(rho_, false);
  apply_scalar_boundaries(eps_, false);
  apply_velocity_boundaries(u_, v_);
  return rep;
}

double GasSolver::mass_per_depth() const {
  double m = 0.0;
  for (int j = 0; j < grid_.ny; ++j)
    for (int i = 0; i < grid_.nx; ++i) m += eps_(i, j) * rho_(i, j) * dx_ * dy_;
  return m;
}

double GasSolver::stable_dt() const {
  // Explicit convection and diffusion together in 2-D:
  // dt <= 1 / (2 nu (1/dx^2 + 1/dy^2) + max(|u|/dx + |v|/dy)).
  double rate = 0.0;
  for (int j = 0; j < grid_.ny; ++j) {
    for (int i = 0; i < grid_.nx; ++i) {
      const double uc = 0.5 * std::abs(u_(i, j) + u_(i + 1, j));
      const double vc = 0.5 * std::abs(v_(i, j) + v_(i, j + 1));
      rate = std::max(rate, uc / dx_ + vc / dy_);
    }
  }
  // Speeds the boundaries impose count from the first step, before the flow carries them.
  for (int s = 0; s < 4; ++s) {
    const double h = s < 2 ? dx_ : dy_;
    if (grid_.sides[s].kind == GasBoundaryKind::inflow ||
        grid_.sides[s].kind == GasBoundaryKind::no_slip)
      rate = std::max(rate, std::abs(grid_.sides[s].velocity_m_s) / h);
  }
  const double nu = gas_.viscosity_pa_s / gas_.density();
  return 1.0 / (2.0 * nu * (1.0 / (dx_ * dx_) + 1.0 / (dy_ * dy_)) + rate);
}

void GasSolver::save(ByteWriter& w) const {
  w.tag("gas");
  w.put<std::int32_t>(grid_.nx);
  w.put<std::int32_t>(grid_.ny);
  for (const Field2D* f :
       {&p_, &rho_, &eps_, &eps_next_, &rho_old_, &eps_old_, &u_, &v_})
    w.put_vector(f->values());
  pressure_->save(w);
}

void GasSolver::restore(ByteReader& r) {
  r.expect_tag("gas");
  const auto nx = r.get<std::int32_t>("the gas grid");
  const auto ny = r.get<std::int32_t>("the gas grid");
  if (nx != grid_.nx || ny != grid_.ny) r.fail("the gas grid", "it differs from the scene's");
  // What each field may hold: a restored state the solver cannot step (a density of zero,
  // a void fraction above one) is refused here, not found later as a singular pressure
  // operator.
  enum class Range { finite, positive, fraction };
  struct Stored {
    Field2D* field;
    const char* name;
    Range range;
  };
  const Stored fields[] = {{&p_, "the gas pressure", Range::finite},
                           {&rho_, "the gas density", Range::positive},
                           {&eps_, "the void fraction", Range::fraction},
                           {&eps_next_, "the next void fraction", Range::fraction},
                           {&rho_old_, "the previous gas density", Range::positive},
                           {&eps_old_, "the previous void fraction", Range::fraction},
                           {&u_, "the gas velocity u", Range::finite},
                           {&v_, "the gas velocity v", Range::finite}};
  for (const Stored& f : fields) {
    std::vector<double> values = r.get_vector<double>(f.name);
    if (values.size() != f.field->values().size()) r.fail(f.name, "its size differs from the grid's");
    for (const double x : values) {
      const bool ok = std::isfinite(x) && (f.range == Range::finite || x > 0.0) &&
                      (f.range != Range::fraction || x <= 1.0);
      if (!ok)
        r.fail(f.name, fmt::format("it holds {}, outside {}", x,
                                   f.range == Range::finite     ? "the finite numbers"
                                   : f.range == Range::positive ? "(0, inf)"
                                                                : "(0, 1]"));
    }
    f.field->values() = std::move(values);
  }
  pressure_->restore(r);
}

}  // namespace riser
