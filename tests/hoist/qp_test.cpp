// The convex QP of the cable statics (src/backends/qp/qp.h): analytic cases, closed forms, cable
// statics with known tensions, infeasible and unbounded problems, random problems checked by
// their optimality conditions, by brute force and (feasibility) by GLPK's simplex.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include <Eigen/Dense>

#include "backends/milp/milp.h"
#include "ropenet/core/rng.h"
#include "backends/qp/qp.h"

namespace ropenet {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

SparseQp make_qp(const MatrixXd& A, const VectorXd& b, const VectorXd& q, const VectorXd& c) {
  SparseQp p;
  p.A = A.sparseView();
  p.b = b;
  p.q = q;
  p.c = c;
  return p;
}

VectorXd vec(std::initializer_list<double> values) {
  VectorXd v(values.size());
  int i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

/// Largest violation of the optimality conditions at the result, from its multipliers y:
/// x ≥ 0, A x = b, z = q∘x + c − Aᵀy ≥ 0 and xᵢzᵢ = 0, each relative to the size of its terms.
double kkt_violation(const SparseQp& p, const QpResult& r) {
  const VectorXd z = p.q.cwiseProduct(r.x) + p.c - p.A.transpose() * r.y;
  const double force = std::max(1.0, p.b.lpNorm<Eigen::Infinity>());
  const double gradient = 1 + (p.q.cwiseProduct(r.x) + p.c).lpNorm<Eigen::Infinity>() +
                          (p.A.transpose() * r.y).lpNorm<Eigen::Infinity>();
  double worst = std::max(0.0, -r.x.minCoeff()) / force;
  worst = std::max(worst, (p.A * r.x - p.b).lpNorm<Eigen::Infinity>() / force);
  worst = std::max(worst, std::max(0.0, -z.minCoeff()) / gradient);
  worst = std::max(worst, r.x.cwiseProduct(z).cwiseAbs().maxCoeff() / (force * gradient));
  return worst;
}

/// The least-norm solution x = Q⁻¹Aᵀ(AQ⁻¹Aᵀ)⁻¹b of min ½ xᵀQx s.t. A x = b (no bounds).
VectorXd least_norm(const MatrixXd& A, const VectorXd& q, const VectorXd& b) {
  const MatrixXd AQ = A * q.cwiseInverse().asDiagonal();
  return q.cwiseInverse().asDiagonal() * A.transpose() * (AQ * A.transpose()).ldlt().solve(b);
}

/// Brute force for tiny problems: the stationary point of every face {xᵢ = 0, i ∉ S} (a dense
/// KKT solve), the least objective among those that are feasible. Exact for a convex QP.
double brute_force_optimum(const MatrixXd& A, const VectorXd& b, const VectorXd& q,
                           const VectorXd& c) {
  const int n = static_cast<int>(A.cols()), m = static_cast<int>(A.rows());
  double best = INFINITY;
  for (int mask = 0; mask < (1 << n); ++mask) {
    std::vector<int> free;
    for (int i = 0; i < n; ++i)
      if (mask >> i & 1) free.push_back(i);
    const int k = static_cast<int>(free.size());
    MatrixXd K = MatrixXd::Zero(k + m, k + m);
    VectorXd rhs(k + m);
    for (int a = 0; a < k; ++a) {
      K(a, a) = q[free[a]];
      rhs[a] = -c[free[a]];
      for (int i = 0; i < m; ++i) K(a, k + i) = K(k + i, a) = A(i, free[a]);
    }
    rhs.tail(m) = b;
    const Eigen::FullPivLU<MatrixXd> lu(K);
    const VectorXd s = lu.solve(rhs);
    if ((K * s - rhs).norm() > 1e-9 * (1 + rhs.norm())) continue;  // no stationary point
    VectorXd x = VectorXd::Zero(n);
    for (int a = 0; a < k; ++a) x[free[a]] = s[a];
    if (x.minCoeff() < -1e-12) continue;
    best = std::min(best, 0.5 * x.dot(q.cwiseProduct(x)) + c.dot(x));
  }
  return best;
}

// ---- analytic cases ------------------------------------------------------------------------

TEST(SolveQp, TwoVariablesWithKnownOptimum) {
  // min ½(x₁² + 2x₂²) s.t. x₁ + x₂ = 3: x₁ = 2y, ... → x = (2, 1), y = 2, f = 3.
  MatrixXd A(1, 2);
  A << 1, 1;
  const SparseQp p = make_qp(A, vec({3}), vec({1, 2}), vec({0, 0}));
  const QpResult r = solve_qp(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.x[0], 2, 1e-8);
  EXPECT_NEAR(r.x[1], 1, 1e-8);
  EXPECT_NEAR(r.y[0], 2, 1e-7);
  EXPECT_NEAR(r.objective, 3, 1e-8);
  EXPECT_LE(r.equality_residual, 1e-9);
  EXPECT_GT(r.iterations, 0);
}

TEST(SolveQp, ActiveBoundGetsAPositiveMultiplier) {
  // min ½(x₁² + x₂²) s.t. x₁ − x₂ = 1: unbounded optimum (½, −½); with x ≥ 0 it is (1, 0).
  MatrixXd A(1, 2);
  A << 1, -1;
  const SparseQp p = make_qp(A, vec({1}), vec({1, 1}), vec({0, 0}));
  const QpResult r = solve_qp(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.x[0], 1, 1e-8);
  EXPECT_NEAR(r.x[1], 0, 1e-8);
  EXPECT_NEAR(r.objective, 0.5, 1e-8);
  EXPECT_NEAR(r.z[1], 1, 1e-6);  // z₂ = 0 − (−1)·y, y = x₁ = 1
  EXPECT_NEAR(r.z[0], 0, 1e-6);
  EXPECT_LE(kkt_violation(p, r), 1e-8);
}

TEST(SolveQp, EqualityOnlyMatchesTheLeastNormClosedForm) {
  // Positive A and positive y₀ make x = Q⁻¹Aᵀy₀ > 0, so the bounds are inactive and the QP's
  // optimum is the closed form for b = A x.
  Rng rng(7);
  const int m = 6, n = 15;
  MatrixXd A(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = rng.uniform(0.1, 1.0);
  VectorXd q(n), y0(m);
  for (int j = 0; j < n; ++j) q[j] = rng.uniform(0.5, 2.0);
  for (int i = 0; i < m; ++i) y0[i] = rng.uniform(0.5, 1.5);
  const VectorXd b = A * q.cwiseInverse().asDiagonal() * A.transpose() * y0;
  const VectorXd expected = least_norm(A, q, b);
  ASSERT_GT(expected.minCoeff(), 0);
  const QpResult r = solve_qp(make_qp(A, b, q, VectorXd::Zero(n)));
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_LE((r.x - expected).lpNorm<Eigen::Infinity>(), 1e-7 * expected.lpNorm<Eigen::Infinity>());
  EXPECT_LE((r.y - y0).lpNorm<Eigen::Infinity>(), 1e-6);
}

TEST(SolveQp, DuplicateRowsGiveTheSameOptimum) {
  // Rank-deficient A: the first row twice and twice the second row as a third (b consistent).
  MatrixXd A(2, 3), D(4, 3);
  A << 1, 1, 1, 1, -1, 2;
  D << A.row(0), A.row(0), A.row(1), 2 * A.row(1);
  const VectorXd q = vec({1, 2, 3}), c = vec({0.1, 0, 0.2});
  const QpResult once = solve_qp(make_qp(A, vec({4, 1}), q, c));
  const SparseQp doubled = make_qp(D, vec({4, 4, 1, 2}), q, c);
  const QpResult twice = solve_qp(doubled);
  ASSERT_EQ(once.status, QpStatus::kOptimal);
  ASSERT_EQ(twice.status, QpStatus::kOptimal);
  EXPECT_LE((once.x - twice.x).lpNorm<Eigen::Infinity>(), 1e-7);
  EXPECT_NEAR(once.objective, twice.objective, 1e-8);
  EXPECT_LE(kkt_violation(doubled, twice), 1e-7);
}

TEST(SolveQp, ZeroCostVariablesStillFindTheOptimum) {
  // min ½x₁² + ½x₂ (q₂ = 0) s.t. x₁ + x₂ = 1: marginal costs equal at x₁ = ½ = x₂, f = ⅜.
  MatrixXd A(1, 2);
  A << 1, 1;
  const QpResult priced = solve_qp(make_qp(A, vec({1}), vec({1, 0}), vec({0, 0.5})));
  ASSERT_EQ(priced.status, QpStatus::kOptimal);
  EXPECT_NEAR(priced.x[0], 0.5, 1e-8);
  EXPECT_NEAR(priced.x[1], 0.5, 1e-8);
  EXPECT_NEAR(priced.objective, 0.375, 1e-8);
  // A free variable (q = c = 0) takes the whole load: x = (0, 1), f = 0. Here x₁ = 0 and its
  // multiplier z₁ = 0 too (not strictly complementary): an interior-point method closes in on
  // such a coordinate only like √gap, while the objective is as accurate as ever.
  const QpResult free = solve_qp(make_qp(A, vec({1}), vec({1, 0}), vec({0, 0})));
  ASSERT_EQ(free.status, QpStatus::kOptimal);
  EXPECT_NEAR(free.x[0], 0, 1e-4);
  EXPECT_NEAR(free.x[1], 1, 1e-4);
  EXPECT_NEAR(free.objective, 0, 1e-9);
}

TEST(SolveQp, LinearProgramWithOnlyZeroCurvature) {
  // min x₁ + 2x₂ + 3x₃ s.t. x₁ + x₂ + x₃ = 1, x₂ + x₃ = 0.5: optimum (0.5, 0.5, 0), f = 1.5.
  MatrixXd A(2, 3);
  A << 1, 1, 1, 0, 1, 1;
  const SparseQp p = make_qp(A, vec({1, 0.5}), VectorXd::Zero(3), vec({1, 2, 3}));
  const QpResult r = solve_qp(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.x[0], 0.5, 1e-8);
  EXPECT_NEAR(r.x[1], 0.5, 1e-8);
  EXPECT_NEAR(r.x[2], 0, 1e-8);
  EXPECT_NEAR(r.objective, 1.5, 1e-8);
}

// ---- infeasible, unbounded, degenerate -----------------------------------------------------

TEST(SolveQp, NegativeSumOfNonNegativesIsInfeasible) {
  MatrixXd A(1, 2);
  A << 1, 1;
  const QpResult r = solve_qp(make_qp(A, vec({-1}), vec({1, 1}), vec({0, 0})));
  EXPECT_EQ(r.status, QpStatus::kInfeasible);
  EXPECT_NEAR(r.equality_residual, 1, 1e-6);  // the best x ≥ 0 is 0
  EXPECT_GE(r.x.minCoeff(), 0);
  EXPECT_LE(r.x.maxCoeff(), 1e-6);
}

TEST(SolveQp, InfeasibleReportsHowFarItGot) {
  // x₁ + x₂ = 1 and x₁ − x₂ = 3 need x₂ = −1. With x ≥ 0 the least max-residual is 1 (x = (2, 0),
  // residuals ±1) and the least sum is 2 (any x₁ ∈ [1, 3], x₂ = 0): relative to max |b| = 3 the
  // reported residual lies in [1/3, 2/3].
  MatrixXd A(2, 2);
  A << 1, 1, 1, -1;
  const QpResult r = solve_qp(make_qp(A, vec({1, 3}), vec({1, 1}), vec({0, 0})));
  EXPECT_EQ(r.status, QpStatus::kInfeasible);
  EXPECT_GE(r.equality_residual, 1.0 / 3 - 1e-9);
  EXPECT_LE(r.equality_residual, 2.0 / 3 + 1e-6);
  // Phase 1 stops once it is within 1e-5 of optimal (relative to max |b|): x to that accuracy.
  EXPECT_NEAR(r.x[1], 0, 1e-5 * 3);
}

TEST(SolveQp, APhaseOneShortOfItsLastDigitsStillDecidesAClearCase) {
  // The same problem with a tolerance no run can reach: phase 1 stalls at the limit of double
  // precision, far closer than needed to tell a residual of 1/3 from zero.
  MatrixXd A(2, 2);
  A << 1, 1, 1, -1;
  QpOptions options;
  options.tolerance = 1e-30;
  const QpResult r = solve_qp(make_qp(A, vec({1, 3}), vec({1, 1}), vec({0, 0})), options);
  EXPECT_EQ(r.status, QpStatus::kInfeasible);
  EXPECT_GE(r.equality_residual, 1.0 / 3 - 1e-9);
  // A feasible problem at that tolerance is no verdict of infeasibility.
  MatrixXd B(1, 2);
  B << 1, 1;
  EXPECT_NE(solve_qp(make_qp(B, vec({1}), vec({1, 1}), vec({0, 0})), options).status, QpStatus::kInfeasible);
}

TEST(SolveQp, APhaseOneShortOfItsLastDigitsDecidesAResidualFarAboveItsError) {
  // x₁ = 1 and x₁ + 10⁻³ x₂ = 1 − 4·10⁻⁴ (x₂ would have to be −0.4): a least residual between
  // 10⁻⁴ and 10⁻³, below the clear-case residual, yet a hundred times the error phase 1 reaches
  // long before it stalls (as the knight's statics did, creeping to the iteration limit).
  MatrixXd A(2, 2);
  A << 1, 0, 1, 1e-3;
  QpOptions options;
  options.tolerance = 1e-30;
  const QpResult r = solve_qp(make_qp(A, vec({1, 1 - 4e-4}), vec({1, 1}), vec({0, 0})), options);
  EXPECT_EQ(r.status, QpStatus::kInfeasible);
  EXPECT_GT(r.equality_residual, 1e-4);
  EXPECT_LT(r.equality_residual, 1e-3);
}

TEST(SolveQp, ContradictoryDuplicateRowsAreInfeasible) {
  MatrixXd A(2, 2);
  A << 1, 1, 1, 1;
  const QpResult r = solve_qp(make_qp(A, vec({1, 2}), vec({1, 1}), vec({0, 0})));
  EXPECT_EQ(r.status, QpStatus::kInfeasible);
  EXPECT_GE(r.equality_residual, 0.25 - 1e-9);  // |x₁+x₂ − 1| or |x₁+x₂ − 2| ≥ ½, over 2
}

TEST(SolveQp, BarelyInfeasibleIsStillDetected) {
  // x₁ = 1 and x₁ + 10⁻⁵ x₂ = 1 − 10⁻⁵ (x₂ would have to be −1): residual 10⁻⁵ ≫ 10⁻⁷.
  MatrixXd A(2, 2);
  A << 1, 0, 1, 1e-5;
  const QpResult r = solve_qp(make_qp(A, vec({1, 1 - 1e-5}), vec({1, 1}), vec({0, 0})));
  EXPECT_EQ(r.status, QpStatus::kInfeasible);
  EXPECT_GT(r.equality_residual, 1e-7);
  EXPECT_LT(r.equality_residual, 1e-4);
}

TEST(SolveQp, UnboundedObjectiveIsReported) {
  // min −x₁ s.t. x₁ − x₂ = 0 with no curvature: x₁ = x₂ → ∞.
  MatrixXd A(1, 2);
  A << 1, -1;
  const QpResult r = solve_qp(make_qp(A, vec({0}), vec({0, 0}), vec({-1, 0})));
  EXPECT_EQ(r.status, QpStatus::kUnbounded);
}

TEST(SolveQp, FeasibleOnlyAtABoundAndEmptyRows) {
  // x₁ + x₂ = 0 forces x = 0 (no interior point: multipliers unbounded); an empty row with b = 0.
  MatrixXd A(2, 2);
  A << 1, 1, 0, 0;
  const QpResult r = solve_qp(make_qp(A, vec({0, 0}), vec({1, 0}), vec({0, 0})));
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_LE(r.x.lpNorm<Eigen::Infinity>(), 1e-7);
  // The same empty row with b ≠ 0 can never be met.
  const QpResult bad = solve_qp(make_qp(A, vec({0, 1}), vec({1, 0}), vec({0, 0})));
  EXPECT_EQ(bad.status, QpStatus::kInfeasible);
}

TEST(SolveQp, IterationLimitIsReported) {
  MatrixXd A(1, 2);
  A << 1, 1;
  QpOptions options;
  options.max_iterations = 1;
  const QpResult r = solve_qp(make_qp(A, vec({3}), vec({1, 2}), vec({0, 0})), options);
  EXPECT_EQ(r.status, QpStatus::kIterationLimit);
  EXPECT_STREQ(to_string(r.status), "iteration limit");
}

TEST(SolveQp, NoConstraintsOrNoVariables) {
  SparseQp free;
  free.A.resize(0, 3);
  free.b.resize(0);
  free.q = vec({2, 1, 0});
  free.c = vec({-4, 1, 0});
  const QpResult r = solve_qp(free);  // each xᵢ alone: max(0, −cᵢ/qᵢ)
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_DOUBLE_EQ(r.x[0], 2);
  EXPECT_DOUBLE_EQ(r.x[1], 0);
  SparseQp none;
  none.A.resize(2, 0);
  none.b = vec({0, 1});
  none.q.resize(0);
  none.c.resize(0);
  EXPECT_EQ(solve_qp(none).status, QpStatus::kInfeasible);
}

TEST(SolveQp, BadInputThrows) {
  MatrixXd A(1, 2);
  A << 1, 1;
  EXPECT_THROW(solve_qp(make_qp(A, vec({1}), vec({1, -1}), vec({0, 0}))), std::invalid_argument);
  EXPECT_THROW(solve_qp(make_qp(A, vec({1, 2}), vec({1, 1}), vec({0, 0}))), std::invalid_argument);
  EXPECT_THROW(solve_qp(make_qp(A, vec({NAN}), vec({1, 1}), vec({0, 0}))), std::invalid_argument);
}

// ---- cable statics -------------------------------------------------------------------------

constexpr double kEA = 1.6e5;  // N, a 10 mm nylon rope

/// A knot at the origin hung from anchors: rope i pulls along uᵢ (towards its anchor) with
/// tension tᵢ ≥ 0 at cost ½ (Lᵢ/EA) tᵢ²; the knot carries weight W: Σ tᵢuᵢ = (0, 0, W).
SparseQp hanging_knot(const std::vector<Eigen::Vector3d>& anchors, double weight) {
  MatrixXd A(3, anchors.size());
  VectorXd q(anchors.size());
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    A.col(i) = anchors[i].normalized();
    q[i] = anchors[i].norm() / kEA;
  }
  return make_qp(A, vec({0, 0, weight}), q, VectorXd::Zero(anchors.size()));
}

TEST(SolveQp, SymmetricSlingsCarryHalfTheWeightOverSinAlpha) {
  const double weight = 9.81e3;
  for (double degrees : {30.0, 45.0, 60.0, 75.0}) {
    const double a = degrees * M_PI / 180;
    const SparseQp p = hanging_knot({{-std::cos(a), 0, std::sin(a)}, {std::cos(a), 0, std::sin(a)}},
                                    weight);  // row y is empty: A is rank deficient
    const QpResult r = solve_qp(p);
    ASSERT_EQ(r.status, QpStatus::kOptimal) << degrees;
    const double expected = weight / (2 * std::sin(a));
    EXPECT_NEAR(r.x[0], expected, 1e-7 * expected) << degrees;
    EXPECT_NEAR(r.x[1], expected, 1e-7 * expected) << degrees;
  }
}

TEST(SolveQp, IndeterminateThreeRopesMinimiseComplementaryEnergy) {
  // Three ropes of different lengths in a vertical plane: statically indeterminate; the
  // tensions minimise Σ tᵢ²Lᵢ/2EA, t = Q⁻¹Aᵀ(AQ⁻¹Aᵀ)⁻¹b, and the multipliers are the knot's
  // displacement: each rope stretches by qᵢtᵢ = uᵢ·y (compatibility).
  const std::vector<Eigen::Vector3d> anchors = {
      {-2.0, 0, 1.0}, {0.3, 0, 1.5}, {1.0, 0, 0.8}};
  const double weight = 5e3;
  SparseQp p = hanging_knot(anchors, weight);
  MatrixXd A(2, 3);  // the x and z rows; y is empty
  for (int i = 0; i < 3; ++i) A.col(i) << anchors[i].normalized().x(), anchors[i].normalized().z();
  const VectorXd expected = least_norm(A, p.q, vec({0, weight}));
  ASSERT_GT(expected.minCoeff(), 0);
  const QpResult r = solve_qp(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_LE((r.x - expected).lpNorm<Eigen::Infinity>(), 1e-7 * weight);
  const VectorXd stretch = p.q.cwiseProduct(r.x), compatible = p.A.transpose() * r.y;
  EXPECT_LE((stretch - compatible).lpNorm<Eigen::Infinity>(), 1e-6 * stretch.maxCoeff());
  // Any other tensions that balance the weight (here: two of the ropes alone, where they can)
  // store more complementary energy.
  int admissible = 0;
  for (int drop = 0; drop < 3; ++drop) {
    MatrixXd A2(2, 2);
    VectorXd q2(2);
    for (int i = 0, k = 0; i < 3; ++i)
      if (i != drop) A2.col(k) = A.col(i), q2[k++] = p.q[i];
    const VectorXd t = A2.lu().solve(vec({0, weight}));
    if (t.minCoeff() < 0) continue;
    ++admissible;
    EXPECT_GT(0.5 * t.dot(q2.cwiseProduct(t)), r.objective);
  }
  EXPECT_GE(admissible, 1);
}

TEST(SolveQp, RopeThatWouldPushGoesSlack) {
  // A third rope down to the floor could only help as a strut (the unbounded least-norm
  // solution compresses it); a rope cannot push, so it goes slack and the other two carry all.
  const double a = 50 * M_PI / 180, weight = 2e3;
  const std::vector<Eigen::Vector3d> anchors = {
      {-std::cos(a), 0, std::sin(a)}, {std::cos(a), 0, std::sin(a)}, {0, 0, -1.2}};
  SparseQp p = hanging_knot(anchors, weight);
  MatrixXd A(2, 3);
  for (int i = 0; i < 3; ++i) A.col(i) << anchors[i].normalized().x(), anchors[i].normalized().z();
  ASSERT_LT(least_norm(A, p.q, vec({0, weight}))[2], 0);
  const QpResult r = solve_qp(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.x[2], 0, 1e-6 * weight);
  EXPECT_NEAR(r.x[0], weight / (2 * std::sin(a)), 1e-7 * weight);
  EXPECT_GT(r.z[2], 0);
  EXPECT_LE(kkt_violation(p, r), 1e-8);
}

TEST(SolveQp, ScaleOfForcesAndCompliancesDoesNotMatter) {
  // The same statics in newtons and compliances of 1e-6 m/N, or in units of 1: x scales with b.
  Rng rng(3);
  const int m = 8, n = 30;
  MatrixXd A = MatrixXd::Zero(m, n);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < 3; ++k) A(static_cast<int>(rng.below(m)), j) = rng.uniform(-1, 1);
  VectorXd x0(n), q(n);
  for (int j = 0; j < n; ++j) x0[j] = rng.uniform() < 0.3 ? 0 : rng.uniform(0, 1);
  for (int j = 0; j < n; ++j) q[j] = rng.uniform() < 0.3 ? 0 : rng.uniform(0.5, 1.5);
  const VectorXd b = A * x0, c = VectorXd::Constant(n, 0.01);
  const QpResult unit = solve_qp(make_qp(A, b, q, c));
  const QpResult physical = solve_qp(make_qp(A, 1e3 * b, 1e-6 * q, 1e-3 * c));
  ASSERT_EQ(unit.status, QpStatus::kOptimal);
  ASSERT_EQ(physical.status, QpStatus::kOptimal);
  EXPECT_LE((physical.x / 1e3 - unit.x).lpNorm<Eigen::Infinity>(), 1e-6);
}

// ---- random problems -----------------------------------------------------------------------

/// Sparse A with a few nonzeros per column of either sign, b = A x₀ with x₀ ≥ 0 (feasible),
/// q ≥ 0 with zeros, c ≥ 0 (bounded below).
SparseQp random_feasible(int m, int n, std::uint64_t seed) {
  Rng rng(seed);
  MatrixXd A = MatrixXd::Zero(m, n);
  for (int j = 0; j < n; ++j) {
    const int k = 1 + static_cast<int>(rng.below(6));
    for (int e = 0; e < k; ++e) A(static_cast<int>(rng.below(m)), j) = rng.uniform(-1, 1);
  }
  VectorXd x0(n), q(n), c(n);
  for (int j = 0; j < n; ++j) {
    x0[j] = rng.uniform() < 0.4 ? 0 : rng.uniform(0, 100);
    q[j] = rng.uniform() < 0.4 ? 0 : rng.uniform(0.1, 2);
    c[j] = rng.uniform() < 0.5 ? 0 : rng.uniform(0, 1);
  }
  return make_qp(A, A * x0, q, c);
}

TEST(SolveQp, RandomFeasibleProblemsMeetTheOptimalityConditions) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const int m = 10 + static_cast<int>(seed % 4) * 20, n = 3 * m;
    const SparseQp p = random_feasible(m, n, seed);
    const QpResult r = solve_qp(p);
    ASSERT_EQ(r.status, QpStatus::kOptimal) << "seed " << seed;
    EXPECT_GE(r.x.minCoeff(), 0);
    EXPECT_LE(r.equality_residual, 1e-7) << "seed " << seed;
    EXPECT_LE(kkt_violation(p, r), 1e-6) << "seed " << seed;
  }
}

TEST(SolveQp, TinyRandomProblemsMatchBruteForce) {
  Rng rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 3 + trial % 5, m = 1 + trial % 3;
    MatrixXd A(m, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = rng.uniform(-1, 1);
    VectorXd x0(n), q(n), c(n);
    for (int j = 0; j < n; ++j) {
      x0[j] = rng.uniform() < 0.3 ? 0 : rng.uniform(0, 2);
      q[j] = rng.uniform(0.2, 2);  // positive: every face has one stationary point
      c[j] = rng.uniform(-1, 1);
    }
    const VectorXd b = A * x0;
    const QpResult r = solve_qp(make_qp(A, b, q, c));
    ASSERT_EQ(r.status, QpStatus::kOptimal) << "trial " << trial;
    const double expected = brute_force_optimum(A, b, q, c);
    EXPECT_NEAR(r.objective, expected, 1e-7 * (1 + std::abs(expected))) << "trial " << trial;
  }
}

/// min Σ(s⁺ + s⁻) s.t. A x + s⁺ − s⁻ = b, x, s ≥ 0 by GLPK's simplex: the least ℓ1 residual.
double glpk_least_residual(const SparseQp& p) {
  milp::Problem lp;
  lp.maximize = false;
  const int n = static_cast<int>(p.A.cols()), m = static_cast<int>(p.A.rows());
  for (int j = 0; j < n + 2 * m; ++j)
    lp.add_variable({0, 1e300, j < n ? 0.0 : 1.0, false, "v" + std::to_string(j)});
  const MatrixXd A(p.A);
  for (int i = 0; i < m; ++i) {
    milp::Row row{{}, p.b[i], p.b[i], "r" + std::to_string(i)};
    for (int j = 0; j < n; ++j)
      if (A(i, j) != 0) row.terms.emplace_back(j, A(i, j));
    row.terms.emplace_back(n + i, 1.0);
    row.terms.emplace_back(n + m + i, -1.0);
    lp.add_row(row);
  }
  const milp::Solution s = milp::solve(lp);
  EXPECT_EQ(s.status, milp::Status::kOptimal);
  return s.objective;
}

// Random problems with random right-hand sides: some reachable with x ≥ 0, some not.
std::vector<SparseQp> reachable_or_not() {
  Rng rng(5);
  std::vector<SparseQp> out;
  for (int trial = 0; trial < 40; ++trial) {
    const int m = 4 + trial % 7, n = m + 2 + trial % 5;
    SparseQp p = random_feasible(m, n, 100 + trial);
    for (int i = 0; i < m; ++i) p.b[i] = rng.uniform(-10, 30);
    out.push_back(std::move(p));
  }
  return out;
}

TEST(SolveQp, InfeasibilityAgreesWithTheSimplexMethod) {
  // GLPK decides which are reachable.
  const std::vector<SparseQp> problems = reachable_or_not();
  int infeasible = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const SparseQp& p = problems[trial];
    const int m = static_cast<int>(p.A.rows());
    const double least = glpk_least_residual(p) / std::max(1.0, p.b.lpNorm<Eigen::Infinity>());
    if (least > 1e-9 && least < 1e-5) continue;  // too close to the tolerance to call
    const QpResult r = solve_qp(p);
    const bool slips = least >= 1e-5;
    infeasible += slips;
    EXPECT_EQ(r.status, slips ? QpStatus::kInfeasible : QpStatus::kOptimal)
        << "trial " << trial << ", least ℓ1 residual " << least;
    if (slips) {  // no x ≥ 0 leaves less than the least ℓ1 residual over m in the max norm
      EXPECT_GE(r.equality_residual, least / m - 1e-9) << "trial " << trial;
    }
  }
  EXPECT_GT(infeasible, 5);  // the test exercises both outcomes
  EXPECT_LT(infeasible, 35);
}

// Expecting infeasibility only reorders the runs: on problems that slip and on ones that hold
// (the same random right-hand sides as above), the status, x and its residual are bitwise those
// of the usual order.
TEST(SolveQp, ExpectingInfeasibilityChangesNoResult) {
  const std::vector<SparseQp> problems = reachable_or_not();
  int slipped = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const SparseQp& p = problems[trial];
    QpOptions expecting;
    expecting.expect_infeasible = true;
    const QpResult usual = solve_qp(p), hinted = solve_qp(p, expecting);
    slipped += usual.status == QpStatus::kInfeasible;
    ASSERT_EQ(hinted.status, usual.status) << "trial " << trial;
    ASSERT_EQ(hinted.x.size(), usual.x.size());
    EXPECT_EQ(std::memcmp(hinted.x.data(), usual.x.data(), sizeof(double) * usual.x.size()), 0) << "trial " << trial;
    EXPECT_EQ(hinted.equality_residual, usual.equality_residual) << "trial " << trial;
  }
  EXPECT_GT(slipped, 5);
  EXPECT_LT(slipped, 35);
}

// The run that solved a problem reports its penalty; a larger first penalty reaches the same
// optimum (the ℓ1 penalty is exact once ρ exceeds the multipliers; every qᵢ > 0 here, as in
// the cable statics, so the optimum is one point).
TEST(SolveQp, TheFirstPenaltyIsAStartNotAnAnswer) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SparseQp p = random_feasible(20, 60, seed);
    p.q = p.q.cwiseMax(0.05);
    const QpResult usual = solve_qp(p);
    QpOptions large;
    large.first_penalty = 1e7;
    const QpResult started = solve_qp(p, large);
    ASSERT_EQ(usual.status, QpStatus::kOptimal);
    ASSERT_EQ(started.status, QpStatus::kOptimal);
    EXPECT_EQ(usual.penalty, 1e4);
    EXPECT_EQ(started.penalty, 1e7);
    // To the optimality test's accuracy, whose slack block is relative to 1 + ρ.
    EXPECT_LE((usual.x - started.x).lpNorm<Eigen::Infinity>(), 1e-5 * std::max(1.0, usual.x.lpNorm<Eigen::Infinity>()));
    EXPECT_LE(started.equality_residual, 1e-7);
  }
}

TEST(SolveQp, SameInputGivesBitwiseTheSameResult) {
  const SparseQp p = random_feasible(40, 120, 99);
  const SparseQp copy = p;
  const QpResult a = solve_qp(p), b = solve_qp(copy);
  ASSERT_EQ(a.x.size(), b.x.size());
  EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), sizeof(double) * a.x.size()), 0);
  EXPECT_EQ(std::memcmp(a.y.data(), b.y.data(), sizeof(double) * a.y.size()), 0);
  EXPECT_EQ(a.iterations, b.iterations);
}

}  // namespace
}  // namespace ropenet
