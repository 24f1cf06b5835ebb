// The layout rule for a rope that leaves its knot into the air (docs/decisions/019-layout-rules.md):
// it leaves the top of the knot's body in its place in the tie and
// may cross over its neighbours, so its projection may fall anywhere among theirs — but only
// if it rises clear of all of them, and only if the others keep their order. A flat knot
// (normal +z) with ropes east, north, west, south, tied in that counter-clockwise order.
#include <gtest/gtest.h>

#include <cmath>

#include "ropenet/core/knot_geometry.h"
#include "ropenet/tighten/tighten.h"

namespace ropenet {
namespace {

const Vec3 kUp(0, 0, 1);
constexpr double kReach = 0.01;

// Ropes from the origin to `far[i]`, rotation e0, e1, e2, e3 (counter-clockwise if the far
// points are east, north, west, south).
RopeGraph knot_with_ropes_to(const std::array<Vec3, 4>& far) {
  RopeGraph g;
  g.nodes = {Vec3::Zero()};
  for (int i = 0; i < 4; ++i) {
    g.nodes.push_back(far[i]);
    g.edges.push_back({{0, 1 + i}, {g.nodes[0], far[i]}, EdgeKind::kAssistant});
  }
  g.rotation.resize(g.nodes.size());
  g.rotation[0] = {HalfEdgeRef{0, 0}, HalfEdgeRef{1, 0}, HalfEdgeRef{2, 0}, HalfEdgeRef{3, 0}};
  for (int i = 0; i < 4; ++i) g.rotation[1 + i].fill(HalfEdgeRef{i, 1});
  return g;
}

bool allowed(const RopeGraph& g) { return geometry_allows_rotation(g, 0, kUp, kReach, g.rotation[0], kBundleAngle); }

TEST(AirRopeLayout, TheTiedOrderIsAllowedAndASwungRopeOnTheSurfaceIsNot) {
  EXPECT_TRUE(allowed(knot_with_ropes_to({Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0)})));
  // The north rope swung round past the west one, lying on the surface: slid across the knot.
  EXPECT_FALSE(allowed(knot_with_ropes_to({Vec3(1, 0, 0), Vec3(-1, -0.5, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0)})));
}

TEST(AirRopeLayout, ARopeRisingOverAllTheOthersMayCrossOverThem) {
  // The same swing, but the rope leaves steeply into the air (n · u = 0.74, as the teapot's rope
  // to its spout), the others on the surface: it passes over the west rope in the air.
  const Vec3 steep = Vec3(-1, -0.5, 0).normalized() * std::sqrt(1 - 0.74 * 0.74) + Vec3(0, 0, 0.74);
  EXPECT_TRUE(allowed(knot_with_ropes_to({Vec3(1, 0, 0), steep, Vec3(-1, 0, 0), Vec3(0, -1, 0)})));
}

TEST(AirRopeLayout, ARopeNotClearOfItsNeighboursOrOthersOutOfOrderAreStillRefused) {
  const Vec3 steep = Vec3(-1, -0.5, 0).normalized() * std::sqrt(1 - 0.74 * 0.74) + Vec3(0, 0, 0.74);
  // A neighbour rising nearly as steeply (0.6): the swung rope is not clear above it.
  const Vec3 rising_west = Vec3(-0.8, 0, 0.6);
  EXPECT_FALSE(allowed(knot_with_ropes_to({Vec3(1, 0, 0), steep, rising_west, Vec3(0, -1, 0)})));
  // Rising over the others does not excuse them: east and south swapped.
  EXPECT_FALSE(allowed(knot_with_ropes_to({Vec3(0, -1, 0), steep, Vec3(-1, 0, 0), Vec3(1, 0, 0)})));
}

}  // namespace
}  // namespace ropenet
