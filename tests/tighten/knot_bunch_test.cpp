// The layout rule for touching knots (docs/method/tighten.md, "Layout"): two knots
// joined by an edge shorter than their size are judged as one bunch — the cyclic order of their
// six outer ropes round the pair against the contracted rotation — because the short edge's own
// direction is read inside the knots and means nothing. Tested on a flat pair (normal +z).
#include <gtest/gtest.h>

#include <cmath>

#include "ropenet/core/knot_geometry.h"
#include "ropenet/tighten/tighten.h"

namespace ropenet {
namespace {

const Vec3 kUp(0, 0, 1);
const auto kNormal = [](const Vec3&) { return kUp; };
constexpr double kReach = 0.01, kTouch = 1.25 * 0.03;

// k0 at the origin, k1 at (0.01, 0, 0), edge 0 between them. k0's ropes: e1 north-west, e2
// west, e3 south-west; k1's: e4 south-east, e5 east, e6 north-east; each to a far knot.
RopeGraph touching_pair() {
  RopeGraph g;
  g.nodes = {Vec3(0, 0, 0), Vec3(0.01, 0, 0)};
  g.edges.push_back({{0, 1}, {g.nodes[0], g.nodes[1]}, EdgeKind::kAssistant});
  const std::array<Vec3, 6> far = {Vec3(-0.2, 1, 0), Vec3(-1, 0, 0), Vec3(-0.2, -1, 0),
                                   Vec3(0.21, -1, 0), Vec3(1, 0, 0),  Vec3(0.21, 1, 0)};
  for (int i = 0; i < 6; ++i) {
    const int from = i < 3 ? 0 : 1;
    g.nodes.push_back(far[i]);
    g.edges.push_back({{from, 2 + i}, {g.nodes[from], far[i]}, EdgeKind::kAssistant});
  }
  g.rotation.resize(g.nodes.size());
  g.rotation[0] = {HalfEdgeRef{0, 0}, HalfEdgeRef{1, 0}, HalfEdgeRef{2, 0}, HalfEdgeRef{3, 0}};
  g.rotation[1] = {HalfEdgeRef{0, 1}, HalfEdgeRef{4, 0}, HalfEdgeRef{5, 0}, HalfEdgeRef{6, 0}};
  // The far knots' rotations are never read (their edges are long); any listing will do.
  for (int i = 0; i < 6; ++i) g.rotation[2 + i].fill(HalfEdgeRef{1 + i, 1});
  return g;
}

// Bends the short edge so that it leaves k0 at about 127°, beyond k0's north-west rope (101°):
// k0 alone then reads the wrong order, though no rope round the pair has moved.
void bend_short_edge(RopeGraph& g) {
  g.edges[0].polyline = {g.nodes[0], Vec3(-0.006, 0.008, 0), g.nodes[1]};
}

TEST(KnotBunch, TouchingKnotsAreOneBunchWithTheContractedRotation) {
  const RopeGraph g = touching_pair();
  EXPECT_EQ(knot_bunch(g, 0, kTouch), (std::vector<int>{0, 1}));
  EXPECT_EQ(knot_bunch(g, 1, kTouch), (std::vector<int>{1, 0}));
  EXPECT_EQ(knot_bunch(g, 0, 0.005), std::vector<int>{0});  // the edge (0.01) is longer: apart
  const std::vector<HalfEdgeRef> merged = bunch_rotation(g, knot_bunch(g, 0, kTouch), kTouch);
  const std::vector<HalfEdgeRef> expected = {{4, 0}, {5, 0}, {6, 0}, {1, 0}, {2, 0}, {3, 0}};
  EXPECT_EQ(merged, expected);
  for (int k : {0, 1}) EXPECT_TRUE(layout_allowed(g, k, kTouch, kNormal, kReach, kBundleAngle));
}

TEST(KnotBunch, AShortEdgeSwingingInsideThePairKeepsTheLayout) {
  RopeGraph g = touching_pair();
  bend_short_edge(g);
  // Judged alone, k0's short edge now leaves on the wrong side of its north-west rope ...
  EXPECT_FALSE(geometry_allows_rotation(g, 0, kUp, kReach, g.rotation[0], kBundleAngle));
  // ... and with knots that do not touch that is what counts ...
  EXPECT_FALSE(layout_allowed(g, 0, 0.015, kNormal, kReach, kBundleAngle));
  // ... but the pair touches: its six ropes leave it in the contracted rotation's order.
  for (int k : {0, 1}) EXPECT_TRUE(layout_allowed(g, k, kTouch, kNormal, kReach, kBundleAngle));
}

TEST(KnotBunch, RopesSwappedRoundThePairChangeTheLayout) {
  // k0's north-west and south-west ropes exchanged: the pair's order is wrong, at both knots.
  RopeGraph g = touching_pair();
  std::swap(g.nodes[2], g.nodes[4]);
  g.edges[1].polyline.back() = g.nodes[2];
  g.edges[3].polyline.back() = g.nodes[4];
  for (int k : {0, 1}) EXPECT_FALSE(layout_allowed(g, k, kTouch, kNormal, kReach, kBundleAngle));
  // A rope of k1 swung across one of k0's: k1 alone still reads its own order, the pair does not.
  RopeGraph h = touching_pair();
  h.nodes[7] = Vec3(-1, 0.5, 0);  // e6, k1's north-east rope, now leaves between e1 and e2
  h.edges[6].polyline.back() = h.nodes[7];
  EXPECT_TRUE(geometry_allows_rotation(h, 1, kUp, kReach, h.rotation[1], kBundleAngle));
  for (int k : {0, 1}) EXPECT_FALSE(layout_allowed(h, k, kTouch, kNormal, kReach, kBundleAngle));
}

TEST(KnotBunch, ARopeCurledUpInsideTheBunchLeavesItNowhere) {
  // Three knots, k0 and k1 and k1 and k2 touching; the rope from k0 to k2 (0.045, longer than
  // a touching edge) runs north of k0 and east to k2 without ever leaving the bunch. The six
  // outer ropes leave radially, two per knot.
  RopeGraph g;
  g.nodes = {Vec3(0, 0, 0), Vec3(0.03, 0, 0), Vec3(0.015, 0.026, 0)};
  g.edges.push_back({{0, 1}, {g.nodes[0], g.nodes[1]}, EdgeKind::kAssistant});                     // e0
  g.edges.push_back({{1, 2}, {g.nodes[1], g.nodes[2]}, EdgeKind::kAssistant});                     // e1
  g.edges.push_back({{0, 2}, {g.nodes[0], Vec3(0, 0.03, 0), g.nodes[2]}, EdgeKind::kAssistant});  // e2
  const std::array<std::pair<int, double>, 6> outer = {
      {{0, 200}, {0, 250}, {1, -70}, {1, -20}, {2, 60}, {2, 120}}};  // e3 … e8: knot, degrees
  for (const auto& [knot, degrees] : outer) {
    const double a = degrees * M_PI / 180;
    g.nodes.push_back(g.nodes[knot] + Vec3(std::cos(a), std::sin(a), 0));
    g.edges.push_back({{knot, g.num_nodes() - 1}, {g.nodes[knot], g.nodes.back()}, EdgeKind::kAssistant});
  }
  g.rotation.resize(g.nodes.size());
  g.rotation[0] = {HalfEdgeRef{0, 0}, HalfEdgeRef{2, 0}, HalfEdgeRef{3, 0}, HalfEdgeRef{4, 0}};
  g.rotation[1] = {HalfEdgeRef{1, 0}, HalfEdgeRef{0, 1}, HalfEdgeRef{5, 0}, HalfEdgeRef{6, 0}};
  g.rotation[2] = {HalfEdgeRef{7, 0}, HalfEdgeRef{8, 0}, HalfEdgeRef{2, 1}, HalfEdgeRef{1, 1}};
  for (int i = 3; i < g.num_nodes(); ++i) g.rotation[i].fill(HalfEdgeRef{i, 1});
  EXPECT_EQ(knot_bunch(g, 0, kTouch), (std::vector<int>{0, 1, 2}));
  const std::vector<HalfEdgeRef> merged = bunch_rotation(g, knot_bunch(g, 0, kTouch), kTouch);
  const std::vector<HalfEdgeRef> expected = {{5, 0}, {6, 0}, {7, 0}, {8, 0}, {2, 1}, {2, 0}, {3, 0}, {4, 0}};
  EXPECT_EQ(merged, expected);
  // Read from the centre the curled rope would point at its own two knots, out of order.
  for (int k : {0, 1, 2}) EXPECT_TRUE(layout_allowed(g, k, kTouch, kNormal, kReach, kBundleAngle));
  // Pulled out of the bunch it is an outer rope again: north-west, between k2's ropes and
  // k0's, it is where the rotation has it; south-east, between k1's, it is not.
  g.edges[2].polyline[1] = Vec3(-0.05, 0.05, 0);
  for (int k : {0, 1, 2}) EXPECT_TRUE(layout_allowed(g, k, kTouch, kNormal, kReach, kBundleAngle));
  g.edges[2].polyline[1] = Vec3(0.06, -0.03, 0);
  for (int k : {0, 1, 2}) EXPECT_FALSE(layout_allowed(g, k, kTouch, kNormal, kReach, kBundleAngle));
}

}  // namespace
}  // namespace ropenet
