// Sparse primal–dual interior-point solver for  min ½ Σ qᵢxᵢ² + c·x  s.t.  A x = b,  x ≥ 0
// (src/backends/qp/qp.h), Eigen only. Written for this project from the references below.
//
// Method. Mehrotra's predictor–corrector (S. Mehrotra, "On the implementation of a primal-dual
// interior point method", SIAM J. Optim. 2(4), 1992), in the form of Nocedal & Wright,
// "Numerical Optimization", 2nd ed., ch. 16.6, from Mehrotra's starting point, but with
// separate primal and dual step lengths (as for LPs, ch. 14.2; see run_phase). Q is diagonal,
// so the Newton system reduces to the normal equations (A Θ Aᵀ + D + δI) Δy = r with
// Θ = (Q + X⁻¹Z)⁻¹ diagonal (D: the slacks below), factored by a sparse LDLᵀ (Eigen's
// SimplicialLDLT) whose AMD ordering and pattern are computed once per solve. δ is a tiny dual
// regularisation for rank-deficient A.
//
// Infeasibility (the net slips) is decided by an LP, not by watching iterates diverge:
//  1. Elastic QP: A x + s⁺ − s⁻ = b, s± ≥ 0, at an extra cost ρ Σ(s⁺ + s⁻). Always feasible.
//     The ℓ1 penalty is exact (Nocedal & Wright ch. 17.2): once ρ exceeds |yᵢ| for some optimal
//     multipliers y, the slacks vanish and x is the QP's optimum. The slacks only add the
//     diagonal D to the normal matrix, so they cost nearly nothing. Slacks below the
//     feasibility tolerance: kOptimal. This is the usual case, one run.
//  2. Otherwise the QP is infeasible or ρ was too small. If the slacks all but vanished (their
//     residual below 1e-4), ρ was most likely too small (multipliers that large come from a
//     near-mechanism of the net): the elastic QP with ρ × 10³ goes first, and an x it finds
//     within the tolerance proves the QP feasible (one run more instead of three).
//     Then phase 1, min Σ(s⁺ + s⁻) with x free of
//     cost, is a feasible and bounded LP, which the same method solves reliably; its optimum is
//     the least residual any x ≥ 0 achieves. Above the feasibility tolerance: kInfeasible,
//     with that x. (A phase 1 within 1e-5 of optimality with a residual above 100 times that
//     decides there: a degenerate LP can creep for its last digits to the iteration limit.
//     An elastic run within 1e-3 with slacks 100 times that stops there: phase 1 decides.)
//  3. Otherwise the QP is feasible with multipliers above ρ: the elastic QP again with ρ × 10³
//     (unless tried), then × 10⁶.
// A caller expecting infeasibility (QpOptions::expect_infeasible) has phase 1 run first: it
// depends on no earlier run, so where it decides clearly the result is the same, in one run.
// The verdicts agreed with GLPK's simplex on all of ~2700 cable-statics problems (the generator
// of bench/qp_compare.cpp, nets of 25–100 knots, 10–60 % of them slipping).
//
// Scaling. Rows of A are equilibrated, x is measured in units of max |b| and the objective in
// units of its largest coefficient, every factor a power of two (exact), so that newtons
// (b ~ 1e3) and compliances (q ~ 1e-6 m/N) both become O(1).
//
// Stopping. A run stops when the largest relative residual of the optimality conditions is
// below the tolerance, and returns its best iterate; when rounding stops progress within 100×
// the tolerance, that counts as converged (QpResult::optimality_error says how far it got).
//
// Determinism: no threads, no randomness, a fixed ordering: the same input gives bitwise the
// same output.
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/SparseCholesky>

#include "backends/qp/qp.h"

namespace ropenet {
namespace {

using Eigen::VectorXd;
using SpMat = Eigen::SparseMatrix<double>;

// All in scaled units, where x, b, q, c and the multipliers of a well-posed problem are O(1).
constexpr double kStepToBoundary = 0.995;     // fraction of the longest step keeping v, z > 0
constexpr double kDualRegularisation = 1e-14; // δ
constexpr double kPhaseOneProximal = 1e-10;   // ε of phase 1
constexpr double kDivergence = 1e12;          // |v| beyond this: the objective is unbounded
constexpr double kBlowUp = 1e6;               // error this far above the best: rounding rules
constexpr double kNearlyConverged = 100;      // × tolerance: converged as far as rounding lets
constexpr int kPatience = 5;                  // iterations without halving such an error: stop
constexpr double kVerdictError = 1e-5;        // phase 1 this close to optimal that leaves A x = b
constexpr double kSlacksStayError = 1e-3;     // (an elastic run: this close) unmet, relative to
constexpr double kVerdictMargin = 100;        // max |b|, by this many times its error, and at
constexpr double kNearlyFeasible = 1e-4;      // least this, stops (an elastic residual below this:
                                              // try a larger ρ first)

double pow2_near(double s) { return std::exp2(std::round(std::log2(s))); }
double max_abs(const VectorXd& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; }

// ---- checking and scaling ----------------------------------------------------------------

void check_input(const SparseQp& p) {
  const auto n = p.A.cols(), m = p.A.rows();
  if (p.q.size() != n || p.c.size() != n || p.b.size() != m)
    throw std::invalid_argument("solve_qp: sizes of q, c, b do not match A (" +
                                std::to_string(m) + " x " + std::to_string(n) + ")");
  if (!p.q.allFinite() || !p.c.allFinite() || !p.b.allFinite())
    throw std::invalid_argument("solve_qp: q, c or b is not finite");
  if ((p.q.array() < 0).any()) throw std::invalid_argument("solve_qp: q has a negative entry");
  for (int k = 0; k < p.A.outerSize(); ++k)
    for (SpMat::InnerIterator it(p.A, k); it; ++it)
      if (!std::isfinite(it.value())) throw std::invalid_argument("solve_qp: A is not finite");
}

/// The problem in scaled units: x = beta x̃; row i of A x = b times row[i] / beta; the objective
/// divided by gamma.
struct Scaled {
  SpMat A;
  VectorXd q, c, b, row;
  double beta = 1, gamma = 1;
};

/// Each row of A to a largest entry of about 1. Columns are left alone: scaling them would
/// rescale q column by column, and one large q̃ⱼ would then set the objective's unit for all.
Scaled scale(const SparseQp& p) {
  Scaled s;
  s.row = VectorXd::Zero(p.A.rows());
  for (int j = 0; j < p.A.outerSize(); ++j)
    for (SpMat::InnerIterator it(p.A, j); it; ++it)
      s.row[it.row()] = std::max(s.row[it.row()], std::abs(it.value()));
  for (int i = 0; i < s.row.size(); ++i) s.row[i] = s.row[i] > 0 ? pow2_near(1 / s.row[i]) : 1;
  s.A = s.row.asDiagonal() * p.A;
  s.A.makeCompressed();
  s.b = s.row.cwiseProduct(p.b);
  s.beta = max_abs(s.b) > 0 ? pow2_near(max_abs(s.b)) : 1;
  s.b /= s.beta;
  s.q = p.q * (s.beta * s.beta);
  s.c = p.c * s.beta;
  const double largest = std::max(max_abs(s.q), max_abs(s.c));
  s.gamma = largest > 0 ? pow2_near(largest) : 1;
  s.q /= s.gamma;
  s.c /= s.gamma;
  return s;
}

// ---- one run: the unknowns v = (x, s⁺, s⁻) ≥ 0 -------------------------------------------

/// min ½ Σ qᵢvᵢ² + c·v  s.t.  A x + s⁺ − s⁻ = b  (q and c over v).
struct Phase {
  const SpMat* A = nullptr;
  const VectorXd* b = nullptr;
  VectorXd q, c;
  int n() const { return static_cast<int>(A->cols()); }
  int m() const { return static_cast<int>(A->rows()); }
  int size() const { return n() + 2 * m(); }
};

// The products with [A I −I] write into `out`, sized once: a run's iterations allocate
// nothing (fresh vectors of this size cost page faults and a tenth of the solve).
void apply(const Phase& p, const VectorXd& v, VectorXd& out) {  // A x + s⁺ − s⁻
  out.noalias() = *p.A * v.head(p.n());
  out = out + v.segment(p.n(), p.m()) - v.tail(p.m());
}

VectorXd apply(const Phase& p, const VectorXd& v) {
  VectorXd out(p.m());
  apply(p, v, out);
  return out;
}

void apply_transpose(const Phase& p, const VectorXd& y, VectorXd& out) {  // (Aᵀy, y, −y)
  out.resize(p.size());
  out.head(p.n()).noalias() = p.A->transpose() * y;
  out.segment(p.n(), p.m()) = y;
  out.tail(p.m()) = -y;
}

VectorXd apply_transpose(const Phase& p, const VectorXd& y) {
  VectorXd out(p.size());
  apply_transpose(p, y, out);
  return out;
}

/// The QP with slacks at cost ρ.
Phase elastic_phase(const Scaled& s, double rho) {
  const int n = static_cast<int>(s.A.cols()), m = static_cast<int>(s.A.rows());
  Phase p{&s.A, &s.b, VectorXd::Zero(n + 2 * m), VectorXd::Constant(n + 2 * m, rho)};
  p.q.head(n) = s.q;
  p.c.head(n) = s.c;
  return p;
}

/// min Σ(s⁺ + s⁻) + ½ε|x|²: the ε term keeps the set of minimisers bounded (a pre-stressed net
/// is a direction x ≥ 0 with A x = 0; without it the iterates run off along it) and is too small
/// to change which residual is least (the ℓ1 penalty is exact for multipliers below 1).
Phase phase_one(const Scaled& s) {
  Phase p = elastic_phase(s, 1.0);
  p.c.head(p.n()).setZero();
  p.q.setZero();
  p.q.head(p.n()).setConstant(kPhaseOneProximal);
  return p;
}

// ---- the normal matrix A Θₓ Aᵀ + diag(θ⁺ + θ⁻) + δI ------------------------------------------

/// Its pattern is fixed; each column j of A adds θⱼ aᵢⱼ aₖⱼ to a fixed set of slots, so refilling
/// it is a scatter. The fill-reducing ordering (AMD) is computed once and applied to the slots:
/// the matrix is filled already permuted, as the upper triangle the factorisation works on, so
/// no iteration copies or permutes it (that was a fifth of the factorisation's time).
class NormalMatrix {
 public:
  explicit NormalMatrix(const SpMat& A)
      : n_(static_cast<int>(A.cols())), m_(static_cast<int>(A.rows())) {
    std::vector<Eigen::Triplet<double>> pattern;
    for (int i = 0; i < m_; ++i) pattern.emplace_back(i, i, 0.0);
    for (int j = 0; j < A.outerSize(); ++j)
      for (SpMat::InnerIterator a(A, j); a; ++a)
        for (SpMat::InnerIterator b(A, j); b; ++b)
          if (a.row() != b.row()) pattern.emplace_back(a.row(), b.row(), 0.0);
    SpMat full(m_, m_);
    full.setFromTriplets(pattern.begin(), pattern.end());
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse;
    Eigen::AMDOrdering<int>()(full, inverse);
    const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> forward = inverse.inverse();
    new_index_ = forward.indices();

    std::vector<Eigen::Triplet<double>> upper;
    for (const auto& t : pattern)
      if (to_new(t.row()) <= to_new(t.col())) upper.emplace_back(to_new(t.row()), to_new(t.col()), 0.0);
    M_.resize(m_, m_);
    M_.setFromTriplets(upper.begin(), upper.end());
    M_.makeCompressed();
    for (int i = 0; i < m_; ++i) diagonal_slot_.push_back(slot(i, i));
    column_start_.push_back(0);
    for (int j = 0; j < A.outerSize(); ++j) {
      for (SpMat::InnerIterator a(A, j); a; ++a)
        for (SpMat::InnerIterator b(A, j); b; ++b)
          if (a.row() >= b.row()) {
            slots_.push_back(slot(a.row(), b.row()));
            products_.push_back(a.value() * b.value());
          }
      column_start_.push_back(static_cast<int>(slots_.size()));
    }
    ldlt_.analyzePattern(M_);
    permuted_.resize(m_);
  }

  /// Factorises with θ over v = (x, s⁺, s⁻). Near the optimum θ spans 30 orders of magnitude;
  /// where A is rank deficient a pivot can then round to exactly zero despite δ: retry with δ
  /// above the rounding of the largest entries (rare, and only for that iteration).
  bool factorize(const VectorXd& theta) {
    fill(theta, kDualRegularisation);
    ldlt_.factorize(M_);
    if (ldlt_.info() == Eigen::Success) return true;
    double largest = 0;
    for (int slot : diagonal_slot_) largest = std::max(largest, M_.valuePtr()[slot]);
    for (double relative : {1e-14, 1e-11, 1e-8}) {
      fill(theta, kDualRegularisation + relative * largest);
      ldlt_.factorize(M_);
      if (ldlt_.info() == Eigen::Success) return true;
    }
    return false;
  }

  void solve(const VectorXd& r, VectorXd& out) {
    for (int i = 0; i < m_; ++i) permuted_[new_index_[i]] = r[i];
    solved_ = ldlt_.solve(permuted_);
    out.resize(m_);
    for (int i = 0; i < m_; ++i) out[i] = solved_[new_index_[i]];
  }

  VectorXd solve(const VectorXd& r) {
    VectorXd out(m_);
    solve(r, out);
    return out;
  }

 private:
  int to_new(int row) const { return new_index_[row]; }

  void fill(const VectorXd& theta, double delta) {
    double* value = M_.valuePtr();
    std::fill(value, value + M_.nonZeros(), 0.0);
    for (int j = 0; j < n_; ++j)
      for (int k = column_start_[j]; k < column_start_[j + 1]; ++k)
        value[slots_[k]] += theta[j] * products_[k];
    for (int i = 0; i < m_; ++i)
      value[diagonal_slot_[i]] += delta + theta[n_ + i] + theta[n_ + m_ + i];
  }

  /// Index in M_'s values of the entry (row, col) of the unpermuted matrix (either triangle).
  int slot(int row, int col) const {
    const int r = std::min(to_new(row), to_new(col)), c = std::max(to_new(row), to_new(col));
    for (int k = M_.outerIndexPtr()[c]; k < M_.outerIndexPtr()[c + 1]; ++k)
      if (M_.innerIndexPtr()[k] == r) return k;
    throw std::logic_error("NormalMatrix: entry outside the pattern");
  }

  int n_, m_;
  Eigen::VectorXi new_index_;  // row i of the unpermuted matrix is row new_index_[i] of M_
  SpMat M_;                    // upper triangle, permuted
  VectorXd permuted_, solved_;
  std::vector<int> diagonal_slot_, column_start_, slots_;
  std::vector<double> products_;
  Eigen::SimplicialLDLT<SpMat, Eigen::Upper, Eigen::NaturalOrdering<int>> ldlt_;
};

// ---- the interior-point iteration ----------------------------------------------------------

struct Iterate {
  VectorXd v, y, z;  // primal, equality multipliers, bound multipliers
};

// kResidualStays: x leaves A x = b unmet by far more than the run's error (run_phase).
enum class PhaseEnd { kConverged, kIterationLimit, kStalled, kDiverged, kResidualStays };

struct PhaseOutcome {
  Iterate at;                // the best iterate
  double error = INFINITY;   // its optimality_error
  PhaseEnd end = PhaseEnd::kIterationLimit;
  int iterations = 0;
};

struct Residuals {
  VectorXd primal, dual;  // A v − b;  Q v + c − Aᵀy − z
  VectorXd aty;           // Aᵀy (over v), which the optimality error measures the dual by
};

void residuals(const Phase& p, const Iterate& it, Residuals& r) {
  apply(p, it.v, r.primal);
  r.primal -= *p.b;
  apply_transpose(p, it.y, r.aty);
  r.dual = p.q.cwiseProduct(it.v) + p.c - r.aty - it.z;
}

struct Direction {
  VectorXd v, y, z;
};

/// What a direction's computation needs besides its inputs, kept across iterations.
struct Scratch {
  VectorXd w, theta_w, rows, aty;
};

/// Newton direction for the complementarity target V Z e + ΔV Z e + V ΔZ e = V Z e + rc
/// (Nocedal & Wright eq. 16.58, Q diagonal): Δv = Θ(AᵀΔy + V⁻¹rc − rd), Δz = V⁻¹(rc − ZΔv).
void direction(const Phase& p, NormalMatrix& normal, const Iterate& it, const Residuals& r,
               const VectorXd& theta, const VectorXd& rc, Scratch& k, Direction& d) {
  k.w = rc.cwiseQuotient(it.v) - r.dual;
  k.theta_w = theta.cwiseProduct(k.w);
  apply(p, k.theta_w, k.rows);
  k.rows = -r.primal - k.rows;
  normal.solve(k.rows, d.y);
  apply_transpose(p, d.y, k.aty);
  d.v = theta.cwiseProduct(k.aty + k.w);
  d.z = (rc - it.z.cwiseProduct(d.v)).cwiseQuotient(it.v);
}

/// Longest α ≤ 1 with v + αΔv ≥ 0 (v: the primal or the dual vector). It divides only where
/// the step so far would cross zero (rarely: a division per entry was a tenth of the solve).
double longest_step(const VectorXd& v, const VectorXd& dv) {
  double alpha = 1.0;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (v[i] + alpha * dv[i] < 0) alpha = std::min(alpha, -v[i] / dv[i]);
  return alpha;
}

/// Mehrotra's starting point (1992, §7), with Θ = I: least-norm v, least-squares y, then shifted
/// into the interior and balanced so that vᵢzᵢ are alike.
Iterate starting_point(const Phase& p, NormalMatrix& normal) {
  const int size = p.size();
  normal.factorize(VectorXd::Ones(size));  // A Aᵀ + 2I: positive definite
  Iterate it;
  it.v = apply_transpose(p, normal.solve(*p.b));
  it.y = normal.solve(apply(p, p.c));
  it.z = p.c - apply_transpose(p, it.y);
  it.v.array() += std::max(-1.5 * it.v.minCoeff(), 0.0);
  it.z.array() += std::max(-1.5 * it.z.minCoeff(), 0.0);
  const double vz = it.v.dot(it.z);
  it.v.array() += 0.5 * vz / std::max(it.z.sum(), 1e-300);
  it.z.array() += 0.5 * vz / std::max(it.v.sum(), 1e-300);
  // Degenerate data (b = 0 or c = 0) leave zeros: start those at 1.
  it.v = it.v.cwiseMax(1e-2 * std::max(1.0, max_abs(it.v)));
  it.z = it.z.cwiseMax(1e-2 * std::max(1.0, max_abs(it.z)));
  return it;
}

double objective_of(const Phase& p, const VectorXd& v) {
  return 0.5 * v.dot(p.q.cwiseProduct(v)) + p.c.dot(v);
}

/// The largest of the relative residuals of the optimality conditions: primal, dual (x and
/// slack blocks apart, each relative to the size of its terms: the slacks' cost ρ would swamp
/// the x block), and the duality gap vᵀz. Converged when ≤ the tolerance.
double optimality_error(const Phase& p, const Iterate& it, const Residuals& r) {
  const int n = p.n();
  const double primal = max_abs(r.primal) / (1 + max_abs(*p.b) + max_abs(it.v));
  const double dual_scale =
      1 + std::max({max_abs(p.c.head(n)), max_abs(p.q.head(n).cwiseProduct(it.v.head(n))),
                    max_abs(r.aty.head(n))});
  double dual = max_abs(r.dual.head(n)) / dual_scale;
  dual = std::max(dual, max_abs(r.dual.tail(2 * p.m())) / (1 + p.c[n]));  // slacks: cost ρ
  const double gap = it.v.dot(it.z) / (1 + std::abs(objective_of(p, it.v)));
  return std::max({primal, dual, gap});
}

/// One interior-point run from Mehrotra's starting point. Returns the best iterate seen (by
/// optimality_error): when rounding takes over near the end, later iterates can get worse.
/// `row_weight`: the factor per row that turns a scaled residual of A x = b (of x alone, without
/// the slacks) into the caller's relative one. Once the run is within `verdict_error` of
/// optimal and that residual exceeds kVerdictMargin times the error (the optimum's is short of
/// the iterate's by about the error at most) and kNearlyFeasible, the outcome is clear and the
/// run stops there (kResidualStays): for phase 1 the least residual is far above the tolerance,
/// the net slips (kVerdictError: its x is the one reported, to a few digits); for an elastic
/// run its slacks stay, and phase 1 decides (kSlacksStayError: its x is thrown away). (A degenerate phase
/// 1 can creep on to the iteration limit at errors of 1e-7, giving no verdict after hundreds of
/// iterations; an elastic run whose slacks stay spends a third of its iterations on the digits of
/// an x that is then thrown away; docs/decisions/035-qp-interior-point.md.)
PhaseOutcome run_phase(const Phase& p, NormalMatrix& normal, const QpOptions& options,
                       const VectorXd* row_weight = nullptr, double verdict_error = kVerdictError) {
  PhaseOutcome out;
  Iterate it = starting_point(p, normal);
  const double size = p.size();
  int short_steps = 0, k = 0, best_at = 0;
  // Rounding can stop the last digits: a run that stops making progress within a factor of
  // kNearlyConverged of the tolerance has converged as far as double precision lets it.
  auto stop = [&](PhaseEnd end) {
    if (end != PhaseEnd::kDiverged && out.error <= kNearlyConverged * options.tolerance)
      end = PhaseEnd::kConverged;
    out.end = end;
    out.iterations = k;
    return out;
  };
  Residuals r;
  Scratch scratch;
  Direction affine, d;
  VectorXd theta, rc;
  for (;; ++k) {
    residuals(p, it, r);
    const double error = optimality_error(p, it, r);
    if (error < 0.5 * out.error) best_at = k;  // progress
    if (error < out.error) out.error = error, out.at = it;
    if (error <= options.tolerance) return stop(PhaseEnd::kConverged);
    if (row_weight && error <= verdict_error) {
      const VectorXd unmet = (*p.A * it.v.head(p.n()) - *p.b).cwiseProduct(*row_weight);
      if (max_abs(unmet) >= std::max(kNearlyFeasible, kVerdictMargin * error))
        return stop(PhaseEnd::kResidualStays);
    }
    if (max_abs(it.v) > kDivergence) return stop(PhaseEnd::kDiverged);
    if (k >= options.max_iterations) return stop(PhaseEnd::kIterationLimit);
    const bool endgame = out.error <= kNearlyConverged * options.tolerance;
    if ((endgame && k - best_at > kPatience) || error > kBlowUp * out.error)
      return stop(PhaseEnd::kStalled);

    theta = (p.q + it.z.cwiseQuotient(it.v)).cwiseInverse();
    if (!normal.factorize(theta)) return stop(PhaseEnd::kStalled);
    const double mu = it.v.dot(it.z) / size;

    // Predictor: the affine-scaling direction, aiming at vᵢzᵢ = 0.
    rc = -it.v.cwiseProduct(it.z);
    direction(p, normal, it, r, theta, rc, scratch, affine);
    const double mu_affine = (it.v + longest_step(it.v, affine.v) * affine.v)
                                 .dot(it.z + longest_step(it.z, affine.z) * affine.z) / size;
    const double sigma = std::min(1.0, std::pow(mu_affine / mu, 3));

    // Corrector: centring σμ plus the second-order term ΔVᵃΔZᵃe.
    rc = (-it.v.cwiseProduct(it.z) - affine.v.cwiseProduct(affine.z)).array() + sigma * mu;
    direction(p, normal, it, r, theta, rc, scratch, d);
    // Separate primal and dual step lengths: the primal step is usually the one cut short (by
    // x near a bound) and a common step held the dual back with it (measured on large nets: a
    // fifth fewer iterations, the same plans). The dual residual mixes the two steps (through Qx), so it
    // no longer shrinks by a known factor; the stopping test reads it as recomputed each
    // iteration, so a run it kept from converging would end without a verdict, not a wrong one.
    const double alpha_primal = std::min(1.0, kStepToBoundary * longest_step(it.v, d.v));
    const double alpha_dual = std::min(1.0, kStepToBoundary * longest_step(it.z, d.z));
    it.v += alpha_primal * d.v;
    it.y += alpha_dual * d.y;
    it.z += alpha_dual * d.z;
    short_steps = std::min(alpha_primal, alpha_dual) < 1e-8 ? short_steps + 1 : 0;
    if (short_steps >= 3) return stop(PhaseEnd::kStalled);
  }
}

// ---- back to the caller's units ------------------------------------------------------------

QpResult unscale(const SparseQp& problem, const Scaled& s, const PhaseOutcome& phase) {
  const int n = static_cast<int>(s.A.cols()), m = static_cast<int>(s.A.rows());
  QpResult r;
  r.x = (s.beta * phase.at.v.head(n)).cwiseMax(0.0);
  // Lagrangian of the scaled problem times gamma / beta (see scale()).
  r.y = (s.gamma / s.beta) * s.row.cwiseProduct(phase.at.y.head(m));
  r.z = (s.gamma / s.beta) * phase.at.z.head(n);
  r.objective = 0.5 * r.x.dot(problem.q.cwiseProduct(r.x)) + problem.c.dot(r.x);
  r.optimality_error = phase.error;
  r.equality_residual =
      max_abs(problem.A * r.x - problem.b) / std::max(1.0, max_abs(problem.b));
  return r;
}

QpResult without_constraints(const SparseQp& p) {  // m = 0: each xᵢ on its own
  QpResult r;
  r.status = QpStatus::kOptimal;
  r.x = VectorXd::Zero(p.q.size());
  r.z = VectorXd::Zero(p.q.size());
  r.y = VectorXd::Zero(0);
  for (int i = 0; i < p.q.size(); ++i) {
    if (p.q[i] > 0) r.x[i] = std::max(0.0, -p.c[i] / p.q[i]);
    else if (p.c[i] < 0) r.status = QpStatus::kUnbounded;
    r.z[i] = p.q[i] * r.x[i] + p.c[i];
  }
  r.objective = 0.5 * r.x.dot(p.q.cwiseProduct(r.x)) + p.c.dot(r.x);
  return r;
}

QpResult without_variables(const SparseQp& p, double feasibility_tolerance) {  // n = 0
  QpResult r;
  r.x = r.z = VectorXd::Zero(0);
  r.y = VectorXd::Zero(p.b.size());
  r.equality_residual = max_abs(p.b) / std::max(1.0, max_abs(p.b));
  r.status = r.equality_residual <= feasibility_tolerance ? QpStatus::kOptimal
                                                          : QpStatus::kInfeasible;
  return r;
}

QpStatus status_of(PhaseEnd end) {
  switch (end) {
    case PhaseEnd::kConverged: return QpStatus::kOptimal;
    case PhaseEnd::kDiverged: return QpStatus::kUnbounded;
    default: return QpStatus::kIterationLimit;
  }
}

}  // namespace

QpResult solve_qp(const SparseQp& problem, const QpOptions& options) {
  check_input(problem);
  if (problem.A.cols() == 0) return without_variables(problem, options.feasibility_tolerance);
  if (problem.A.rows() == 0) return without_constraints(problem);

  const Scaled s = scale(problem);
  NormalMatrix normal(s.A);
  int iterations = 0;
  struct Attempt {
    PhaseEnd end;
    QpResult result;
  };
  auto run = [&](const Phase& phase, const VectorXd* row_weight, double verdict_error) {
    PhaseOutcome out = run_phase(phase, normal, options, row_weight, verdict_error);
    iterations += out.iterations;
    Attempt a{out.end, unscale(problem, s, out)};
    a.result.iterations = iterations;
    a.result.status = status_of(out.end);
    return a;
  };

  // Phase 1 (step 3 below) does not depend on the runs before it, so it can go first: where it
  // finds the least residual clearly above the tolerance (≥ kNearlyFeasible, so that no
  // elastic run could have met the tolerance either) the verdict and x are those of the usual
  // order, else the usual order follows and takes this run's outcome at step 3.
  const VectorXd row_weight = (s.beta / std::max(1.0, max_abs(problem.b))) * s.row.cwiseInverse();
  auto decides_infeasible = [&](const Attempt& least) {
    return (least.end == PhaseEnd::kConverged || least.end == PhaseEnd::kResidualStays) &&
           least.result.equality_residual > options.feasibility_tolerance;
  };
  auto infeasible = [&](Attempt least) {
    least.result.status = QpStatus::kInfeasible;
    least.result.iterations = iterations;
    least.result.y.setZero();
    least.result.z.setZero();
    return least.result;
  };
  std::optional<Attempt> early;
  if (options.expect_infeasible) {
    early = run(phase_one(s), &row_weight, kVerdictError);
    if (decides_infeasible(*early) && early->result.equality_residual >= kNearlyFeasible) return infeasible(*early);
  }

  // 1. Elastic QP: the slacks vanish when the QP is feasible and ρ exceeds its multipliers.
  auto solved = [&](const Attempt& a) {
    return a.end == PhaseEnd::kConverged &&
           a.result.equality_residual <= options.feasibility_tolerance;
  };
  const double rho = options.first_penalty;
  auto elastic = [&](double penalty) {
    Attempt a = run(elastic_phase(s, penalty), &row_weight, kSlacksStayError);
    a.result.penalty = penalty;
    return a;
  };
  Attempt attempt = elastic(rho);
  if (solved(attempt)) return attempt.result;

  // 2. Slacks all but gone: the multipliers most likely exceed ρ (a near-mechanism of the net),
  // so the larger ρ goes first. Its x, if it meets A x = b, proves feasibility whatever phase 1
  // would say (phase 1 can stop a little above the least residual when that is near zero).
  double tried_rho = 0;
  if (attempt.result.equality_residual < kNearlyFeasible) {
    tried_rho = rho * 1e3;
    attempt = elastic(tried_rho);
    if (solved(attempt)) return attempt.result;
  }

  // 3. Phase 1: the least residual any x ≥ 0 achieves. An LP with a degenerate optimum can
  // creep for the last digits to the iteration limit; once it is close (error ≤ kVerdictError)
  // with a residual far above the tolerance (≥ kVerdictMargin × error), the least residual, short
  // of the iterate's by no more than about the error, is too: infeasible, and it stops there.
  const Attempt least = early ? *early : run(phase_one(s), &row_weight, kVerdictError);
  if (decides_infeasible(least)) return infeasible(least);

  // 4. Feasible: the multipliers exceed ρ (unbounded when a rope is forced slack, as a knot
  // whose ropes all lie on one side: it could move off freely), or the elastic QP was unbounded
  // for this ρ. A larger ρ takes the slacks below the tolerance.
  for (double larger : {rho * 1e3, rho * 1e6}) {
    if (larger == tried_rho) continue;
    attempt = elastic(larger);
    if (solved(attempt)) return attempt.result;
  }
  attempt.result.penalty = 0;
  attempt.result.status =
      attempt.end == PhaseEnd::kDiverged ? QpStatus::kUnbounded : QpStatus::kIterationLimit;
  return attempt.result;
}

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal: return "optimal";
    case QpStatus::kInfeasible: return "infeasible";
    case QpStatus::kUnbounded: return "unbounded";
    case QpStatus::kIterationLimit: return "iteration limit";
  }
  return "unknown";
}

}  // namespace ropenet
