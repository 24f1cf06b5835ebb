// The pieces of the selection: Fréchet distance, MDS, k-means and the elbow; the MILP backend.
#include <gtest/gtest.h>

#include <cmath>

#include "backends/milp/milp.h"
#include "ropenet/network/clustering.h"

namespace ropenet {
namespace {

Polyline line_at(double y, double x0 = 0, double x1 = 1, int n = 11) {
  Polyline p;
  for (int i = 0; i < n; ++i) p.push_back(Vec3(x0 + (x1 - x0) * i / (n - 1), y, 0));
  return p;
}

TEST(Clustering, FrechetOfParallelAndReversedLines) {
  EXPECT_NEAR(discrete_frechet(line_at(0), line_at(0.3)), 0.3, 1e-12);
  EXPECT_NEAR(discrete_frechet(line_at(0), line_at(0)), 0.0, 1e-12);
  // The same line walked the other way: the ends must be matched, distance 1.
  EXPECT_NEAR(discrete_frechet(line_at(0), reversed(line_at(0))), 1.0, 1e-12);
  EXPECT_NEAR(discrete_frechet(line_at(0), resample(line_at(0, 0, 1, 3), 11)), 0.0, 1e-12);
}

TEST(Clustering, MdsRecoversPlanarDistances) {
  const std::vector<Eigen::Vector2d> pts = {{0, 0}, {1, 0}, {0, 2}, {3, 1}, {-1, -1}};
  const int n = static_cast<int>(pts.size());
  Eigen::MatrixXd d(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) d(i, j) = (pts[i] - pts[j]).norm();
  const Eigen::MatrixXd e = classical_mds(d, 2);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) EXPECT_NEAR((e.row(i) - e.row(j)).norm(), d(i, j), 1e-9);
}

TEST(Clustering, SeparatedBundlesOfCurvesFormClusters) {
  std::vector<Polyline> curves;
  for (int bundle = 0; bundle < 3; ++bundle)
    for (int i = 0; i < 6; ++i) curves.push_back(line_at(bundle * 5.0 + i * 0.01));
  const std::vector<int> label = cluster_curves(curves, 8, 1);
  for (int bundle = 0; bundle < 3; ++bundle)
    for (int i = 1; i < 6; ++i) EXPECT_EQ(label[bundle * 6 + i], label[bundle * 6]);
  EXPECT_NE(label[0], label[6]);
  EXPECT_NE(label[6], label[12]);
  EXPECT_EQ(cluster_curves(curves, 8, 1), label);  // same seed, same clusters
}

TEST(Clustering, ElbowFindsTheKnee) {
  EXPECT_EQ(elbow({100, 10, 8, 7, 6.5, 6}), 2);
  EXPECT_EQ(elbow({100, 60, 20, 18, 17, 16}), 3);
  EXPECT_EQ(elbow({5, 5, 5}), 1);
}

TEST(Milp, SolvesASmallKnapsack) {
  milp::Problem p;
  const double value[] = {10, 13, 7, 8}, weight[] = {5, 7, 4, 3};
  milp::Row cap{{}, -1e300, 10, "capacity"};
  for (int i = 0; i < 4; ++i) {
    p.add_variable({0, 1, value[i], true, "x" + std::to_string(i)});
    cap.terms.push_back({i, weight[i]});
  }
  p.add_row(cap);
  const milp::Solution s = milp::solve(p);
  ASSERT_EQ(s.status, milp::Status::kOptimal);
  EXPECT_NEAR(s.objective, 21, 1e-9);  // items 1 and 3: 13 + 8 at weight 10
  EXPECT_NEAR(s.x[1] + s.x[3], 2, 1e-9);
}

// A knapsack whose items all have nearly the same value per weight: branch and bound needs
// many subproblems to prove its optimum.
milp::Problem hard_knapsack(long node_limit) {
  milp::Problem p;
  p.node_limit = node_limit;
  p.relative_gap = 0;
  milp::Row cap{{}, -1e300, 0, "capacity"};
  for (int i = 0; i < 14; ++i) {
    const double weight = 1000 + (i * 37) % 101;
    p.add_variable({0, 1, weight + 0.01 * ((i * 53) % 17), true, "x" + std::to_string(i)});
    cap.terms.push_back({i, weight});
    cap.upper += weight / 2;
  }
  p.add_row(cap);
  return p;
}

TEST(Milp, TheNodeLimitStopsTheSearchTheSameWayEveryTime) {
  // A count, not a clock, ends the search: the same incumbent on any machine.
  const milp::Solution a = milp::solve(hard_knapsack(20)), b = milp::solve(hard_knapsack(20));
  ASSERT_EQ(a.status, milp::Status::kFeasible);
  EXPECT_EQ(a.limit, "node limit");
  EXPECT_GE(a.nodes, 20);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.objective, b.objective);
  // With room to finish, the search proves a better or equal optimum.
  const milp::Solution full = milp::solve(hard_knapsack(1000000));
  ASSERT_EQ(full.status, milp::Status::kOptimal);
  EXPECT_GE(full.objective, a.objective - 1e-9);
  EXPECT_GT(full.nodes, a.nodes);
}

TEST(Milp, InfeasibleIsReportedNotAborted) {
  milp::Problem p;
  p.add_variable({0, 1, 1, true, "x"});
  p.add_row({{{0, 1}}, 2, 3, "x>=2"});
  EXPECT_EQ(milp::solve(p).status, milp::Status::kInfeasible);
}

TEST(Milp, MalformedModelsAreRefusedBeforeGlpkSeesThem) {
  milp::Problem p;
  EXPECT_THROW(milp::check(p), std::invalid_argument);  // no variables
  p.add_variable({0, 1, 1, true, "x"});
  p.add_row({{{3, 1}}, 0, 1, "bad index"});
  EXPECT_THROW(milp::solve(p), std::invalid_argument);
  p.rows.clear();
  p.add_row({{{0, NAN}}, 0, 1, "nan"});
  EXPECT_THROW(milp::solve(p), std::invalid_argument);
  p.rows.clear();
  p.add_row({{{0, 1}, {0, 2}}, 0, 1, "twice"});
  EXPECT_THROW(milp::solve(p), std::invalid_argument);
  p.rows.clear();
  p.variables[0].lower = 2;  // lower > upper
  EXPECT_THROW(milp::solve(p), std::invalid_argument);
}

}  // namespace
}  // namespace ropenet
