// The whole net shortened at once (joint_settle.h): on a sphere, two great circles knotted where
// they cross balance and stay; a rope stays where friction holds it (tighten_test.cpp: a neck
// loop carried down the neck by these steps alone until friction holds it).
#include <gtest/gtest.h>

#include <cmath>

#include "support/test_support.h"

#include "ropenet/core/frame.h"
#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/intake/shapes.h"
#include "ropenet/tighten/joint_settle.h"

namespace ropenet {
namespace {

using testing::unit_sphere;

constexpr double kClearance = 0.01;

// The shorter arc of the sphere of radius r from a to b (on it), sampled every ~step.
Polyline arc(const Vec3& a, const Vec3& b, double r, double step, const Vec3& through = Vec3::Zero()) {
  Polyline line;
  const Vec3 mid = through.norm() > 0 ? through : Vec3(a + b);
  // Two halves: a → mid → b, each the great-circle arc (slerp), so half-turn arcs are drawn too.
  for (const auto& [p, q] : {std::pair<Vec3, Vec3>{a, r * mid.normalized()}, {r * mid.normalized(), b}}) {
    const double angle = std::acos(std::clamp(p.normalized().dot(q.normalized()), -1.0, 1.0));
    const int n = std::max(2, static_cast<int>(std::ceil(angle * r / step)));
    for (int i = line.empty() ? 0 : 1; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      const Vec3 v = (std::sin((1 - t) * angle) * p.normalized() + std::sin(t * angle) * q.normalized()) / std::sin(angle);
      line.push_back(r * v.normalized());
    }
  }
  return line;
}

// Two knots at a and b (opposite each other when balanced), joined by four arcs through the
// four points `via` (the equator's and a meridian's halves when the knots are the poles).
RopeGraph two_circle_net(const Vec3& a, const Vec3& b, double r) {
  RopeGraph net;
  net.nodes = {a, b};
  for (const Vec3& via : {Vec3(r, 0, 0), Vec3(0, r, 0), Vec3(-r, 0, 0), Vec3(0, -r, 0)}) {
    RopeEdge e;
    e.ends = {0, 1};
    e.polyline = arc(a, r * via.normalized(), r, 0.02);
    const Polyline rest = arc(r * via.normalized(), b, r, 0.02);
    e.polyline.insert(e.polyline.end(), rest.begin() + 1, rest.end());
    net.edges.push_back(e);
  }
  net.rotation = {{HalfEdgeRef{0, 0}, HalfEdgeRef{1, 0}, HalfEdgeRef{2, 0}, HalfEdgeRef{3, 0}},
                  {HalfEdgeRef{3, 1}, HalfEdgeRef{2, 1}, HalfEdgeRef{1, 1}, HalfEdgeRef{0, 1}}};
  return net;
}

JointSettleOptions options() {
  JointSettleOptions o;
  o.clearance = kClearance;
  o.spacing = 0.02;
  o.min_edge = 0.06;
  o.max_iterations = 200;
  return o;
}

// Largest |Σ u| over the knots: each rope's unit direction read a knot size along it, the
// part along the surface normal (which the sphere takes) removed.
double worst_imbalance(const RopeGraph& net) {
  double worst = 0;
  for (int k = 0; k < net.num_nodes(); ++k) {
    Vec3 sum = Vec3::Zero();
    for (const RopeEdge& e : net.edges)
      for (int end : {0, 1})
        if (e.ends[end] == k) {
          const Polyline line = end == 0 ? e.polyline : reversed(e.polyline);
          sum += (point_at_arc_length(line, 0.06) - line.front()).normalized();
        }
    const Vec3 n = net.nodes[k].normalized();
    worst = std::max(worst, (sum - sum.dot(n) * n).norm());
  }
  return worst;
}

TEST(JointSettle, TwoGreatCirclesKnottedAtTheirCrossingsStay) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  const double r = 0.5 + kClearance;
  RopeGraph net = two_circle_net(Vec3(0, 0, r), Vec3(0, 0, -r), r);
  const double before = net.total_length();
  const auto any_layout = [](int) { return true; };
  settle_net_jointly(distance, net, options(), any_layout, [](int) { return false; }, [] { return false; });
  // The icosphere's offset is a little shorter than the round sphere's great circles.
  EXPECT_NEAR(net.total_length(), before, 0.02 * before);
  EXPECT_LT(worst_imbalance(net), 0.05);
  for (const Vec3& k : net.nodes) EXPECT_NEAR(std::abs(k.z()), r, 0.02);
}

// One rope round the sphere along the circle of latitude `latitude` (radians), from a knot on
// it back to the knot. The circle bends sideways in the surface by tan(latitude) of what it
// presses on it (κ_g / κ_n), towards the pole, where it would shrink to the knot.
RopeGraph latitude_loop(double latitude, double r) {
  RopeGraph net;
  const double z = r * std::sin(latitude), rho = r * std::cos(latitude);
  net.nodes = {Vec3(rho, 0, z)};
  RopeEdge e;
  e.ends = {0, 0};
  const int n = static_cast<int>(std::ceil(2 * M_PI * rho / 0.02));
  for (int i = 0; i <= n; ++i) {
    const double a = 2 * M_PI * i / n;
    e.polyline.push_back(Vec3(rho * std::cos(a), rho * std::sin(a), z));
  }
  net.edges.push_back(e);
  return net;
}

// Coulomb friction on the rope points: a rope stays where its sideways pull is within μ of its
// press on the surface (tan 4° = 0.07 < μ = 0.15) and slides where it is not (tan 20° = 0.36),
// as it does without friction.
TEST(JointSettle, AHeldKnotsRopeStaysWhereFrictionHoldsItAndSlidesWhereItCannot) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  const double r = 0.5 + kClearance;
  const auto settled_length = [&](double latitude_deg, double friction) {
    RopeGraph net = latitude_loop(latitude_deg * M_PI / 180, r);
    JointSettleOptions o = options();
    o.rope_friction = friction;
    settle_net_jointly(distance, net, o, [](int) { return true; }, [](int) { return true; }, [] { return false; });
    return net.total_length() / latitude_loop(latitude_deg * M_PI / 180, r).total_length();
  };
  EXPECT_GT(settled_length(4, 0.15), 0.98);
  EXPECT_LT(settled_length(4, 0), 0.9);
  EXPECT_LT(settled_length(20, 0.15), 0.9);
}

}  // namespace
}  // namespace ropenet
