// A convex QP with a diagonal quadratic term, equality constraints and x ≥ 0 — the cable statics
// of the hoist stage (DESIGN §3 "Hoist plan"): rope tensions cost ½ (L/EA) t² (the complementary
// energy), contact and friction generators cost nothing, each knot, anchor and the hook balances
// its forces (3 rows each). Our own sparse primal–dual interior-point solver, Eigen only
// (interior_point.cpp); about 1 ms for 400 variables and 150 rows. Private to the backends, as
// milp/milp.h is: the hoist stage reaches it through cable_statics.h.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace ropenet {

/// minimise ½ Σᵢ qᵢ xᵢ² + c·x  subject to  A x = b,  x ≥ 0.
struct SparseQp {
  Eigen::VectorXd q;              ///< size n, every qᵢ ≥ 0 (0: the variable costs nothing)
  Eigen::VectorXd c;              ///< size n
  Eigen::SparseMatrix<double> A;  ///< m × n; may be rank deficient
  Eigen::VectorXd b;              ///< size m
};

struct QpOptions {
  /// Relative accuracy of the optimum: residuals of the optimality conditions and the duality
  /// gap, in the solver's scaled units (forces in units of max |b|).
  double tolerance = 1e-9;
  /// A problem is infeasible when no x ≥ 0 brings the equality residual (as in
  /// QpResult::equality_residual) below this.
  double feasibility_tolerance = 1e-7;
  /// Interior-point iterations per run. A solve makes one run (typically 15–25 iterations), two
  /// when the problem is infeasible, up to four when its multipliers are very large.
  int max_iterations = 100;
  /// The caller expects no x ≥ 0 to meet A x = b (the previous, similar problem had none): the
  /// least-residual run goes first, and only if it finds the problem feasible, or nearly so,
  /// does the usual order follow. It changes no result, only the time: one run instead of two
  /// for an infeasible problem, one more for a feasible one.
  bool expect_infeasible = false;
  /// The elastic penalty ρ of the first run, in the solver's scaled units (× 10³ and × 10⁶ follow
  /// if the slacks do not vanish). A problem whose multipliers exceed 10⁴ (a net near a
  /// mechanism) solves in one run from a larger first ρ instead of two.
  double first_penalty = 1e4;
};

enum class QpStatus {
  kOptimal,  ///< x is the minimiser (A x = b within feasibility_tolerance)
  /// No x ≥ 0 meets A x = b within feasibility_tolerance (the net would slip). x comes as close
  /// as any (it minimises Σᵢ |A x − b|ᵢ with the rows equilibrated), equality_residual says how
  /// close, and the rows where A x − b is large are the balances that fail.
  kInfeasible,
  kUnbounded,       ///< feasible, but the objective decreases without bound
  kIterationLimit,  ///< not converged within max_iterations: no verdict; x is the best iterate
};

struct QpResult {
  QpStatus status = QpStatus::kIterationLimit;
  Eigen::VectorXd x;             ///< size n, x ≥ 0
  /// Multipliers of A x = b and of x ≥ 0: q∘x + c = Aᵀy + z, z ≥ 0, xᵢzᵢ = 0 at the optimum.
  /// For cable statics −y is the displacement of each balance point under the load: a taut
  /// rope stretches by qᵢxᵢ = (Aᵀy)ᵢ (compatibility).
  Eigen::VectorXd y;             ///< size m (meaningful when status is kOptimal)
  Eigen::VectorXd z;             ///< size n (meaningful when status is kOptimal)
  double objective = 0;          ///< ½ Σ qᵢ xᵢ² + c·x at x
  double equality_residual = 0;  ///< max |A x − b| / max(1, max |b|) at x
  /// Largest relative residual of the optimality conditions reached (scaled units): ≤ tolerance,
  /// or within 100 × tolerance when rounding stopped the last digits.
  double optimality_error = 0;
  int iterations = 0;            ///< interior-point iterations, all phases
  double penalty = 0;            ///< ρ of the run that solved it (kOptimal), else 0
};

/// Solves the QP. Deterministic: the same problem gives bitwise the same result. Throws
/// std::invalid_argument on inconsistent sizes, a negative or non-finite q, or non-finite data.
QpResult solve_qp(const SparseQp& problem, const QpOptions& options = {});

const char* to_string(QpStatus status);

}  // namespace ropenet
