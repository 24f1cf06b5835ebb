// A knot in the air: two ropes wrapped round a bottle whose bottom is pushed in (a punt) cross
// in mid-air below the dish, spanning it straight from rim to rim. Started kinked (the knot
// pushed up into the dish), the net tightened at one tension must bring the knot back down to
// where both ropes pass straight through it: it balances only by moving along the surface's
// normal, which a knot on the surface may not do.
#include <gtest/gtest.h>

#include <cmath>

#include "intake/detail/shape_revolve.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/tighten/tighten.h"

namespace ropenet {
namespace {

constexpr double kRadius = 0.25, kHeight = 0.6, kPunt = 0.06, kClearance = 0.01;

// A closed bottle about z: the side at radius kRadius from z = 0 to kHeight, a flat top, and
// a bottom that rises from the rim (z = 0) to kPunt on the axis.
TriMesh punted_bottle() {
  using intake_detail::Vec2;
  intake_detail::ProfileBuilder profile(Vec2(0, kPunt), 0.03);
  profile.line_to(Vec2(kRadius, 0));
  profile.line_to(Vec2(kRadius, kHeight));
  profile.line_to(Vec2(0, kHeight));
  return intake_detail::revolve_profile(profile.finish(), 48);
}

// The rope from the top knot over the rim, down the side in direction `side` and in under the
// bottom to the bottom knot at `bottom`, every ~0.01.
Polyline rope_down_one_side(const Vec3& side, const Vec3& bottom) {
  const double r = kRadius + kClearance, top = kHeight + kClearance, low = -kClearance;
  Polyline line;
  const auto segment = [&](const Vec3& a, const Vec3& b) {
    const int n = std::max(2, static_cast<int>(std::ceil((b - a).norm() / 0.01)));
    for (int i = line.empty() ? 0 : 1; i <= n; ++i) line.push_back(a + (b - a) * (static_cast<double>(i) / n));
  };
  segment(Vec3(0, 0, top), r * side + Vec3(0, 0, top));
  segment(r * side + Vec3(0, 0, top), r * side + Vec3(0, 0, low));
  segment(r * side + Vec3(0, 0, low), bottom);
  return line;
}

TEST(AirKnot, AKnotPushedIntoAHollowComesBackToWhereItsRopesPassStraight) {
  const TriMesh mesh = punted_bottle();
  const SurfaceDistance distance(mesh);
  // Straight spans from rim to rim cross at z = −clearance; the knot starts 0.03 up the dish.
  const Vec3 bottom(0.004, -0.003, -kClearance + 0.03);
  RopeGraph net;
  net.nodes = {Vec3(0, 0, kHeight + kClearance), bottom};
  for (const Vec3& side : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0)}) {
    RopeEdge e;
    e.ends = {0, 1};
    e.kind = EdgeKind::kKeyLoop;
    e.polyline = rope_down_one_side(side, bottom);
    net.edges.push_back(e);
  }
  // Counter-clockwise about the outward normal: up at the top knot, down at the bottom one.
  net.rotation = {{HalfEdgeRef{0, 0}, HalfEdgeRef{1, 0}, HalfEdgeRef{2, 0}, HalfEdgeRef{3, 0}},
                  {HalfEdgeRef{3, 1}, HalfEdgeRef{2, 1}, HalfEdgeRef{1, 1}, HalfEdgeRef{0, 1}}};
  ASSERT_GT(distance.query(bottom).signed_distance, 2 * kClearance);  // in the air, under the dish

  TightenOptions o;
  o.rope_radius = kClearance;
  o.spacing = 0.02;
  o.tension_ratio = 1;
  o.one_tension_steps = 30;
  const TightenResult t = tighten_net(mesh, net, o);
  ASSERT_TRUE(t.stats.layout_changed_knots.empty());
  const Vec3 knot = t.graph.nodes[1];
  EXPECT_NEAR(knot.z(), -kClearance, 0.005);  // the height of the straight spans
  // Sideways it may go anywhere near the axis: the ropes can turn round the bottle together.
  EXPECT_LT(std::hypot(knot.x(), knot.y()), 0.05);
  EXPECT_GT(distance.query(knot).signed_distance, 2 * kClearance);  // still in the air
  ASSERT_EQ(t.stats.one_tension.size(), 2u);
  EXPECT_LE(t.stats.one_tension[1].frictionless, o.residual_tol);
  EXPECT_TRUE(t.stats.holds_at_one_tension);

  // The settling at one tension alone (no single-knot moves) moves the knot in the air along
  // the normal too: it comes down to the spans' height.
  o.max_rounds = 0;
  const TightenResult settled = tighten_net(mesh, net, o);
  EXPECT_GT(settled.stats.settle_steps, 0);
  EXPECT_NEAR(settled.graph.nodes[1].z(), -kClearance, 0.005);
}

}  // namespace
}  // namespace ropenet
