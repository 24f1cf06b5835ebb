// A knot whose ropes leave it out of order once its edges are made shortest is moved, by the
// smallest step that restores the order (tighten.cpp, restore_layouts). On the flat top of a
// box: knot 0 ties ropes to A (east), B (north), C (west) and D, in that counter-clockwise
// order; D lies just north of the rope to C, so shortened between fixed knots the rope to D
// leaves between B and C — out of order. Moving knot 0 a little north(-west) puts it back.
#include <gtest/gtest.h>

#include <cmath>

#include "ropenet/core/knot_geometry.h"
#include "ropenet/tighten/tighten.h"

namespace ropenet {
namespace {

TriMesh box_below_the_plane() {  // [-1, 1]² × [-1, 0]: its top face is z = 0
  TriMesh m;
  m.V.resize(8, 3);
  m.V << -1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1, -1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0;
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5;
  return m;
}

TEST(RestoreLayout, AKnotWhoseRopesLeaveOutOfOrderIsMovedTillTheyKeepIt) {
  // A thin rope (r = 1 mm) on a knot of 3 cm: the ropes to C and D come no nearer than 2r
  // beyond the knot, so they are not taken for crossed ropes that meet again.
  const double r = 0.001;
  RopeGraph g;
  g.nodes = {Vec3(0, 0, r), Vec3(0.5, 0, r), Vec3(0, 0.5, r), Vec3(-0.5, 0, r), Vec3(-0.1, 0.012, r)};
  for (int i = 1; i <= 3; ++i) g.edges.push_back({{0, i}, {g.nodes[0], g.nodes[i]}, EdgeKind::kAssistant});
  // The rope to D is drawn leaving south-west, then bending round to D.
  g.edges.push_back({{0, 4}, {g.nodes[0], Vec3(-0.03, -0.02, r), Vec3(-0.07, -0.01, r), g.nodes[4]}, EdgeKind::kAssistant});
  g.rotation.resize(5);
  g.rotation[0] = {HalfEdgeRef{0, 0}, HalfEdgeRef{1, 0}, HalfEdgeRef{2, 0}, HalfEdgeRef{3, 0}};
  for (int i = 1; i <= 4; ++i) g.rotation[i].fill(HalfEdgeRef{i - 1, 1});  // one rope each: not judged
  const auto up = [](const Vec3&) { return Vec3(0, 0, 1); };
  ASSERT_TRUE(geometry_allows_rotation(g, 0, Vec3(0, 0, 1), 0.01, g.rotation[0], kBundleAngle));

  TightenOptions opt;
  opt.rope_radius = r;
  opt.spacing = 0.01;
  opt.knot_size = 0.03;
  opt.max_rounds = 0;  // no balancing rounds: only the restoring move
  TightenOptions fixed = opt;
  fixed.move_knots = false;
  // Between fixed knots the rope to D is straight and leaves between B and C.
  const TightenResult still = tighten_net(box_below_the_plane(), g, fixed);
  EXPECT_FALSE(layout_allowed(still.graph, 0, 0, up, 0.01, kBundleAngle));
  EXPECT_FALSE(still.stats.layout_kept);

  const TightenResult t = tighten_net(box_below_the_plane(), g, opt);
  EXPECT_EQ(t.stats.restored_knots, 1);
  EXPECT_TRUE(layout_allowed(t.graph, 0, 0, up, 0.01, kBundleAngle));
  // Moved (north-west: the ropes to C and D then leave side by side, in either order) by at
  // most four knot sizes,
  EXPECT_GT(t.graph.nodes[0].y(), 0.005);
  EXPECT_LE((t.graph.nodes[0] - g.nodes[0]).norm(), 0.121);
  EXPECT_LE(t.stats.length_after, t.stats.length_before);    // and the net is no longer
  for (int k = 1; k <= 4; ++k) EXPECT_EQ(t.graph.nodes[k], still.graph.nodes[k]);  // the others stay
}

}  // namespace
}  // namespace ropenet
