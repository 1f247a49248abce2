#pragma once
// The pressure-correction operator of the gas solver (MODEL.md 5): a five-point stencil
// on the cell grid, symmetric positive definite, and its solution to a relative residual.
//
// The operator changes a little every step (it carries the void fraction), but a
// factorisation of last step's operator is an excellent preconditioner for this step's:
// conjugate gradients preconditioned with it converge in two to four iterations, each a
// pair of triangular solves, against a factorisation that costs about six. The factor is
// renewed when the iterations grow (docs/performance.md).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "engine/worker_pool.hpp"

#include "engine/checkpoint_io.hpp"

namespace riser {

// The operator of a step cannot be factorised: a coefficient of the gas or of the drag it
// holds is not finite, so the state has gone beyond what the solver can step.
class PressureOperatorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PressureSolveReport {
  int preconditioner_solves = 0;
  double relative_residual = 0.0;
};

class PressureCorrection {
 public:
  // Cells numbered row by row, n = nx ny; a periodic y couples the first and last rows.
  PressureCorrection(int nx, int ny, bool periodic_x, bool periodic_y);
  ~PressureCorrection();
  PressureCorrection(PressureCorrection&&) noexcept;
  PressureCorrection& operator=(PressureCorrection&&) noexcept;

  // The stencil, set anew every step: A(r, r) = diag, A(r, west of r) = -west, A(r, south
  // of r) = -south (zero where the face is a boundary). East and north couplings are the
  // west and south of the neighbours, so A is symmetric by construction.
  std::vector<double>& diag() { return diag_; }
  std::vector<double>& west() { return west_; }
  std::vector<double>& south() { return south_; }

  // Threads for the factorisation and the triangular solves (none: the caller alone). The
  // split of the operator does not depend on it, so neither do the results.
  void set_worker_pool(WorkerPool* pool) { pool_ = pool; }

  // Solves A x = b to the relative residual `tolerance`.
  PressureSolveReport solve(const Eigen::VectorXd& b, double tolerance, Eigen::VectorXd& x);

  // Totals since construction (not checkpointed: they describe this process's work).
  std::uint64_t factorisations() const { return factorisations_; }
  std::uint64_t preconditioner_solves() const { return solves_; }
  std::uint64_t solves() const { return calls_; }

  // y = A x with the current stencil.
  void multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const;

  // The factorised operator is state: a restarted run must precondition with the same one
  // to continue bit for bit.
  void save(ByteWriter& w) const;
  void restore(ByteReader& r);

 private:
  struct Factor;
  void factorise();
  PressureSolveReport solve_counted(const Eigen::VectorXd& b, double tolerance, Eigen::VectorXd& x);
  PressureSolveReport solve_direct(const Eigen::VectorXd& b, double tolerance, Eigen::VectorXd& x);

  int nx_, ny_, n_;
  bool periodic_x_, periodic_y_;
  std::vector<double> diag_, west_, south_;
  // The stencil the factor was computed from (empty before the first factorisation).
  std::vector<double> factor_diag_, factor_west_, factor_south_;
  std::unique_ptr<Factor> factor_;
  Eigen::VectorXd r_, z_, p_, ap_;  // scratch of the iterations
  bool refactorise_next_ = false;
  WorkerPool* pool_ = nullptr;
  std::uint64_t factorisations_ = 0, solves_ = 0, calls_ = 0;
};

}  // namespace riser
