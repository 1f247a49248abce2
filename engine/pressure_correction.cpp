#include "engine/pressure_correction.hpp"

#include <algorithm>
#include <span>
#include <stdexcept>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "engine/banded_spd_solver.hpp"
#include "engine/split_band_solver.hpp"

namespace riser {
namespace {

// After a solve of this many preconditioned iterations the factor is renewed for the next
// step; if even kMaxStaleIterations do not reach the tolerance it is renewed at once. On
// the riser 4 beats 5 and 3 (docs/performance.md): the iterations go from 2 to 3 within
// a few steps of a renewal and stay at 3 for tens of steps, while a factorisation costs
// about six solves.
constexpr int kRefactoriseAfter = 4;
constexpr int kMaxStaleIterations = 8;

}  // namespace

// Without a periodic wrap in y the operator is banded with half-bandwidth nx: split by its
// middle grid row, its halves are factorised by LAPACK's band Cholesky and solved side by
// side on the two threads (engine/split_band_solver.hpp; the triangular solves are
// latency-bound, so halving their length halves their time). With a wrap, the first and
// last rows couple and Eigen's sparse LDL^T factorises it (natural ordering: a
// fill-reducing permutation would only cost time here). Grids of fewer than three rows
// keep one band.
struct PressureCorrection::Factor {
  enum class Kind { band, split_band, sparse } kind = Kind::band;
  BandedSpdSolver band;
  SplitBandSolver split;
  Eigen::SparseMatrix<double> matrix;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt;

  void apply_inverse(Eigen::VectorXd& x, WorkerPool* pool) const {
    const std::span<double> v{x.data(), static_cast<std::size_t>(x.size())};
    switch (kind) {
      case Kind::band: band.solve_in_place(v); break;
      case Kind::split_band: split.solve_in_place(v, pool); break;
      case Kind::sparse: x = ldlt.solve(x); break;
    }
  }
};

PressureCorrection::PressureCorrection(int nx, int ny, bool periodic_x, bool periodic_y)
    : nx_(nx), ny_(ny), n_(nx * ny), periodic_x_(periodic_x), periodic_y_(periodic_y),
      diag_(n_, 0.0), west_(n_, 0.0), south_(n_, 0.0) {}

PressureCorrection::~PressureCorrection() = default;
PressureCorrection::PressureCorrection(PressureCorrection&&) noexcept = default;
PressureCorrection& PressureCorrection::operator=(PressureCorrection&&) noexcept = default;

void PressureCorrection::multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  y.resize(n_);
  for (int j = 0; j < ny_; ++j) {
    const int row0 = j * nx_;
    const int jn = j + 1 < ny_ ? j + 1 : 0, js = j > 0 ? j - 1 : ny_ - 1;
    const double* xs = x.data() + js * nx_;
    const double* xn = x.data() + jn * nx_;
    const double* south_n = south_.data() + jn * nx_;
    auto row_entry = [&](int i, int iw, int ie) {
      const int r = row0 + i;
      return diag_[r] * x[r] - west_[r] * x[row0 + iw] - west_[row0 + ie] * x[row0 + ie] - south_[r] * xs[i] -
             south_n[i] * xn[i];
    };
    // Boundary couplings are zero in the stencil, so the wrapped indices of the first and
    // last columns only matter where the grid is periodic; the columns between have no
    // wrap and the loop over them vectorises.
    y[row0] = row_entry(0, nx_ - 1, nx_ > 1 ? 1 : 0);
    for (int i = 1; i + 1 < nx_; ++i) y[row0 + i] = row_entry(i, i - 1, i + 1);
    if (nx_ > 1) y[row0 + nx_ - 1] = row_entry(nx_ - 1, nx_ - 2, 0);
  }
}

void PressureCorrection::factorise() {
  if (!factor_) {
    factor_ = std::make_unique<Factor>();
    using Kind = Factor::Kind;
    factor_->kind = periodic_y_ ? Kind::sparse : (ny_ >= 3 ? Kind::split_band : Kind::band);
    if (factor_->kind == Kind::band) factor_->band = BandedSpdSolver(n_, nx_);
    if (factor_->kind == Kind::split_band) factor_->split = SplitBandSolver(nx_, ny_);
  }
  Factor& f = *factor_;
  // Each face once: (row, its west neighbour) and (row, its south neighbour), stored in
  // the lower triangle.
  auto for_each_entry = [&](auto&& add) {
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const int r = j * nx_ + i;
        add(r, r, diag_[r]);
        if (west_[r] != 0.0) {
          const int c = j * nx_ + (i > 0 ? i - 1 : nx_ - 1);
          add(std::max(r, c), std::min(r, c), -west_[r]);
        }
        if (south_[r] != 0.0) {
          const int c = (j > 0 ? j - 1 : ny_ - 1) * nx_ + i;
          add(std::max(r, c), std::min(r, c), -south_[r]);
        }
      }
  };
  if (f.kind == Factor::Kind::band) {
    f.band.clear();
    for_each_entry([&](int r, int c, double v) { f.band.add_lower(r, c, v); });
    if (!f.band.factorize()) throw PressureOperatorError("the pressure-correction operator is not positive definite");
  } else if (f.kind == Factor::Kind::split_band) {
    f.split.clear();
    for_each_entry([&](int r, int c, double v) { f.split.add_lower(r, c, v); });
    if (!f.split.factorize(pool_))
      throw PressureOperatorError("the pressure-correction operator is not positive definite");
  } else {
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(3 * static_cast<std::size_t>(n_));
    for_each_entry([&](int r, int c, double v) { entries.emplace_back(r, c, v); });
    const bool first = f.matrix.rows() == 0;
    f.matrix.resize(n_, n_);
    f.matrix.setFromTriplets(entries.begin(), entries.end());
    if (first) f.ldlt.analyzePattern(f.matrix);  // the pattern never changes
    f.ldlt.factorize(f.matrix);
    if (f.ldlt.info() != Eigen::Success)
      throw PressureOperatorError("the pressure-correction operator is not positive definite");
  }
  factor_diag_ = diag_;
  factor_west_ = west_;
  factor_south_ = south_;
  refactorise_next_ = false;
  ++factorisations_;
}

PressureSolveReport PressureCorrection::solve_direct(const Eigen::VectorXd& b, double tolerance,
                                                     Eigen::VectorXd& x) {
  // The factor of this very operator: one solve, then iterative refinement to the tolerance.
  PressureSolveReport rep;
  const double b_norm = std::max(b.norm(), 1e-300);
  x = b;
  factor_->apply_inverse(x, pool_);
  Eigen::VectorXd &ax = ap_, &r = r_;
  multiply(x, ax);
  r = b - ax;
  rep.preconditioner_solves = 1;
  rep.relative_residual = r.norm() / b_norm;
  while (rep.relative_residual > tolerance && rep.preconditioner_solves < 4) {
    factor_->apply_inverse(r, pool_);
    x += r;
    multiply(x, ax);
    r = b - ax;
    rep.relative_residual = r.norm() / b_norm;
    ++rep.preconditioner_solves;
  }
  return rep;
}

PressureSolveReport PressureCorrection::solve(const Eigen::VectorXd& b, double tolerance, Eigen::VectorXd& x) {
  const PressureSolveReport rep = solve_counted(b, tolerance, x);
  ++calls_;
  solves_ += static_cast<std::uint64_t>(rep.preconditioner_solves);
  return rep;
}

PressureSolveReport PressureCorrection::solve_counted(const Eigen::VectorXd& b, double tolerance,
                                                      Eigen::VectorXd& x) {
  const bool same_operator = factor_ && diag_ == factor_diag_ && west_ == factor_west_ && south_ == factor_south_;
  if (!factor_ || refactorise_next_) {
    factorise();
    return solve_direct(b, tolerance, x);
  }
  if (same_operator) return solve_direct(b, tolerance, x);

  // Conjugate gradients preconditioned with the factor of an earlier operator.
  PressureSolveReport rep;
  const double b_norm = std::max(b.norm(), 1e-300);
  x.setZero(n_);
  Eigen::VectorXd &r = r_, &z = z_, &ap = ap_, &p = p_;
  r = b;
  z = b;
  factor_->apply_inverse(z, pool_);
  rep.preconditioner_solves = 1;
  p = z;
  double rz = r.dot(z);
  for (int it = 1;; ++it) {
    multiply(p, ap);
    const double pap = p.dot(ap);
    if (!(pap > 0.0)) break;
    const double alpha = rz / pap;
    x += alpha * p;
    r -= alpha * ap;
    rep.relative_residual = r.norm() / b_norm;
    if (rep.relative_residual <= tolerance) {
      if (it >= kRefactoriseAfter) refactorise_next_ = true;
      return rep;
    }
    if (it == kMaxStaleIterations) break;
    z = r;
    factor_->apply_inverse(z, pool_);
    ++rep.preconditioner_solves;
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  // The old factor is too far from this operator: renew it now.
  factorise();
  const int stale = rep.preconditioner_solves;
  rep = solve_direct(b, tolerance, x);
  rep.preconditioner_solves += stale;
  return rep;
}

void PressureCorrection::save(ByteWriter& w) const {
  w.tag("pressure correction");
  w.put<std::uint8_t>(factor_ ? 1 : 0);
  w.put<std::uint8_t>(refactorise_next_ ? 1 : 0);
  if (factor_) {
    w.put_vector(factor_diag_);
    w.put_vector(factor_west_);
    w.put_vector(factor_south_);
  }
}

void PressureCorrection::restore(ByteReader& r) {
  r.expect_tag("pressure correction");
  const bool has_factor = r.get<std::uint8_t>("the pressure factor flag") != 0;
  const bool refactorise_next = r.get<std::uint8_t>("the pressure factor flag") != 0;
  factor_.reset();
  factor_diag_.clear();
  if (!has_factor) return;
  std::vector<double> d = r.get_vector<double>("the pressure stencil");
  std::vector<double> w = r.get_vector<double>("the pressure stencil");
  std::vector<double> s = r.get_vector<double>("the pressure stencil");
  if (d.size() != diag_.size() || w.size() != diag_.size() || s.size() != diag_.size())
    r.fail("the pressure stencil", "its size differs from the grid's");
  for (double v : d)
    if (!(v > 0.0)) r.fail("the pressure stencil", "a diagonal that is not positive");
  // A coupling across a side that does not wrap would leave the band (and the split).
  for (int j = 0; j < ny_; ++j)
    if (!periodic_x_ && w[static_cast<std::size_t>(j) * nx_] != 0.0)
      r.fail("the pressure stencil", "a coupling across a side wall");
  for (int i = 0; i < nx_ && !periodic_y_; ++i)
    if (s[static_cast<std::size_t>(i)] != 0.0) r.fail("the pressure stencil", "a coupling across the bottom");
  // Refactorising the saved stencil reproduces the factor bit for bit.
  const std::vector<double> current_d = diag_, current_w = west_, current_s = south_;
  diag_ = std::move(d);
  west_ = std::move(w);
  south_ = std::move(s);
  try {
    factorise();
  } catch (const PressureOperatorError&) {
    r.fail("the pressure stencil", "it is not positive definite");
  }
  diag_ = current_d;
  west_ = current_w;
  south_ = current_s;
  refactorise_next_ = refactorise_next;
}

}  // namespace riser
