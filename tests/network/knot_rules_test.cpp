// The knot rules of the selection (knot_rules.h) on curve networks built by hand round a
// sphere's equator: a knot whose ropes would all pull one way is never allowed, one whose
// ropes pull every way is; two candidate knots closer than two knot sizes are never both
// formed, whatever their kinds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "network/detail/knot_rules.h"
#include "ropenet/core/knot_geometry.h"
#include "ropenet/intake/intake.h"
#include "ropenet/loops/key_loop.h"
#include "support/test_support.h"

namespace ropenet {
namespace {

using namespace network_detail;

TEST(KnotRules, TheLargestAngularGapIsReadInTheTangentPlane) {
  const Vec3 up = Vec3::UnitZ();
  // A straight crossing: four right angles.
  EXPECT_NEAR(largest_angular_gap({Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0)}, up), M_PI / 2, 1e-12);
  // All four within a right angle: a gap of 3π/2.
  EXPECT_NEAR(largest_angular_gap({Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(1, 0.5, 0)}, up), 1.5 * M_PI, 1e-12);
  // Rising out of the plane changes nothing but the projection.
  EXPECT_NEAR(largest_angular_gap({Vec3(1, 0, 5), Vec3(0, 1, -2), Vec3(-1, 0, 1), Vec3(0, -1, 0)}, up), M_PI / 2, 1e-12);
}

// A sphere, its equator as the one key loop, and a loop node on it; candidates leave the node
// as short arcs on the sphere in given tangent directions (angle from the loop's forward
// direction, counter-clockwise seen from outside), on the side their angle puts them.
struct EquatorNetwork {
  TriMesh mesh;
  std::vector<KeyLoop> loops;
  CurveNetwork net;
  Vec3 node, forward, left;

  EquatorNetwork() {
    mesh = compute_intake(load_input("shape:sphere")).surface;
    const MeshAdjacency adj(mesh);
    loops.push_back(make_key_loop(mesh, adj, plane_sections(mesh, adj, Vec3::UnitZ(), 0).front(), LoopSource::kFallback));
    const std::vector<double> arc = arc_lengths(loops[0].curve);
    node = point_at_arc(loops[0].curve, arc, 0.25 * arc.back());
    forward = (point_at_arc(loops[0].curve, arc, 0.25 * arc.back() + 1e-3) - node).normalized();
    left = node.normalized().cross(forward);  // counter-clockwise from forward, seen from outside
    net.ending_side = {0};
    net.loop_lengths = {arc.back()};
    net.active = {1};
    Node n;
    n.kind = NodeKind::kLoopNode;
    n.position = node;
    n.loop = {0, -1};
    n.arc = {0.25 * arc.back(), 0};
    n.port = 0;
    net.nodes.push_back(n);
  }

  // A candidate from the node along the great circle leaving at `degrees`; its far end is a
  // node of its own that nothing forms (a node of no kind the rules read).
  int add_candidate(double degrees) {
    const double a = degrees * M_PI / 180;
    const Vec3 t = std::cos(a) * forward + std::sin(a) * left;
    const double radius = node.norm();
    Candidate c;
    for (int i = 0; i <= 20; ++i) {
      const double s = 0.02 * i;  // along the great circle, in radians
      c.polyline.push_back(radius * (std::cos(s) * node.normalized() + std::sin(s) * t));
    }
    c.arc = {0};
    for (size_t i = 1; i < c.polyline.size(); ++i) c.arc.push_back(c.arc.back() + (c.polyline[i] - c.polyline[i - 1]).norm());
    c.length = c.arc.back();
    c.start_node = 0;
    c.start_side = std::sin(a) > 0 ? +1 : -1;
    c.start_loop = c.end_loop = 0;
    Node far;
    far.kind = NodeKind::kCurveCrossing;  // with no crossing listed: never formed
    far.position = c.polyline.back();
    far.loop = {0, -1};
    c.end_node = static_cast<int>(net.nodes.size());
    c.end_side = -c.start_side;
    net.nodes.push_back(far);
    net.candidates.push_back(c);
    return static_cast<int>(net.candidates.size()) - 1;
  }

  // The candidate's start moved off the node, to a node of its own far away: a curve that
  // only passes by.
  void detach(int c) {
    Node far;
    far.kind = NodeKind::kCurveCrossing;
    far.position = Vec3(10.0 + c, 0, 0);
    far.loop = {0, -1};
    net.candidates[c].start_node = static_cast<int>(net.nodes.size());
    net.nodes.push_back(far);
  }
};

bool has_pair(const std::vector<std::pair<int, int>>& pairs, int a, int b) {
  return std::find(pairs.begin(), pairs.end(), std::pair<int, int>(std::min(a, b), std::max(a, b))) != pairs.end();
}

TEST(KnotRules, AKnotWhoseRopesWouldAllPullOneWayIsNeverAllowed) {
  EquatorNetwork e;
  const int up = e.add_candidate(90);         // straight up from the loop
  const int down = e.add_candidate(-90);      // straight down: a crossing of four right angles
  const int grazing = e.add_candidate(-10);   // down, but almost along the loop
  const double knot = 0.03, margin = M_PI / 6;
  const OneSidedKnots rule = one_sided_knots(TriangleTree(e.mesh), e.loops, e.net, knot, margin);
  // Up and grazing leave 0°, 90°, 180° and 350°: a gap of 170° > 150°, all pulling away from
  // the lower half-plane but a sliver. The grazing curve does so with any partner: it is kept
  // out alone.
  const auto& out = rule.curves;
  EXPECT_NE(std::find(out.begin(), out.end(), grazing), out.end());
  EXPECT_EQ(std::find(out.begin(), out.end(), up), out.end());
  EXPECT_EQ(std::find(out.begin(), out.end(), down), out.end());
  EXPECT_FALSE(has_pair(rule.pairs, up, down));
}

TEST(KnotRules, TwoCurvesCrossingAtAGrazingAngleMakeAOneSidedPair) {
  EquatorNetwork e;
  const int a = e.add_candidate(60), b = e.add_candidate(120), c = e.add_candidate(100);
  Crossing x;
  x.curve = {a, b};
  x.angle = M_PI / 3;  // crossing at 60°: gaps of 60° and 120°
  x.node = 0;
  e.net.crossings.push_back(x);
  Crossing y = x;
  y.curve = {a, c};
  y.angle = 0.2;  // at 11°: a gap of 169°
  e.net.crossings.push_back(y);
  const auto pairs = one_sided_knots(TriangleTree(e.mesh), e.loops, e.net, 0.03, M_PI / 6).pairs;
  EXPECT_FALSE(has_pair(pairs, a, b));
  EXPECT_TRUE(has_pair(pairs, a, c));
}

// Whether a 0/1 choice of candidates meets every row.
bool meets(const std::vector<CandidateRow>& rows, const std::vector<int>& chosen) {
  for (const CandidateRow& r : rows) {
    double sum = 0;
    for (const auto& [c, k] : r.terms) sum += k * std::count(chosen.begin(), chosen.end(), c);
    if (sum > r.upper + 1e-9) return false;
  }
  return true;
}

std::vector<char> choice(const CurveNetwork& net, const std::vector<int>& chosen) {
  std::vector<char> x(net.candidates.size(), 0);
  for (int c : chosen) x[c] = 1;
  return x;
}

TEST(KnotRules, TwoKnotsWithinTwoKnotSizesAreNeverBothFormed) {
  EquatorNetwork e;
  const int up = e.add_candidate(90), down = e.add_candidate(-90);
  const int a = e.add_candidate(45), b = e.add_candidate(135);
  e.detach(a);
  e.detach(b);
  const double knot = 0.03;
  const TriangleTree tree(e.mesh);
  // a and b cross a knot's size from the loop node (formed when up and down are chosen).
  Crossing x;
  x.curve = {a, b};
  x.angle = M_PI / 2;
  x.node = static_cast<int>(e.net.nodes.size());
  Node n;
  n.kind = NodeKind::kCurveCrossing;
  n.position = e.node + knot * e.left;
  e.net.nodes.push_back(n);
  e.net.crossings.push_back(x);
  // Both formed: the rows found rule out this choice, and neither knot alone.
  const auto rows = crowded_knot_rows(e.net, choice(e.net, {up, down, a, b}), knot, tree);
  ASSERT_FALSE(rows.empty());
  EXPECT_FALSE(meets(rows, {up, down, a, b}));
  EXPECT_TRUE(meets(rows, {up, down, a})) << "the crossing is not formed without b";
  EXPECT_TRUE(meets(rows, {a, b})) << "the loop node is not formed without a curve there";
  // One formed: nothing to rule out.
  EXPECT_TRUE(crowded_knot_rows(e.net, choice(e.net, {up, down, a}), knot, tree).empty());
  // Moved three knot sizes off, both may be formed.
  e.net.nodes[x.node].position = e.node + 3 * knot * e.left;
  EXPECT_TRUE(crowded_knot_rows(e.net, choice(e.net, {up, down, a, b}), knot, tree).empty());
  // A loop crossing (always formed) beside the loop node: no curve may end there.
  Node lc;
  lc.kind = NodeKind::kLoopCrossing;
  lc.position = e.node + 0.5 * knot * e.forward;
  e.net.nodes.push_back(lc);
  const auto with_crossing = crowded_knot_rows(e.net, choice(e.net, {up, down}), knot, tree);
  ASSERT_FALSE(with_crossing.empty());
  EXPECT_FALSE(meets(with_crossing, {up, down}));
  EXPECT_TRUE(meets(with_crossing, {a, b}));
}

}  // namespace
}  // namespace ropenet
