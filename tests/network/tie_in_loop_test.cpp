// Tying a reinforcement loop into a tightened net (docs/decisions/039-tie-in-loop.md):
// a knot of four ropes wherever the loop crosses a rope, the drawing kept.
#include <gtest/gtest.h>

#include <cmath>

#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/hoist/reinforcement_loops.h"
#include "ropenet/network/tie_in_loop.h"
#include "ropenet/pipeline.h"

namespace ropenet {
namespace {

const RunResult& tightened_sphere() {
  static const RunResult r = [] {
    RunOptions o;
    o.stop_after = Stage::kTighten;
    o.repair_budget = 0;  // the paper's net, of field-aligned curves (with repairs the cage leads)
    return run_pipeline(load_input("shape:sphere"), "shape:sphere", o);
  }();
  return r;
}

// The Euler characteristic of the drawing the rotation describes.
int euler_characteristic(const RopeGraph& g) { return g.num_nodes() - g.num_edges() + rotation_faces(g); }

TEST(TieInLoop, ALoopTiedIntoASpheresNetMakesFourRopeKnotsAndKeepsTheDrawing) {
  const RunResult& r = tightened_sphere();
  const RopeGraph& net = *r.net;
  ASSERT_EQ(euler_characteristic(net), 2);
  // A field-aligned loop through a point between the net's knots.
  const Polyline& line = net.edges[0].polyline;
  const Vec3 through = point_at_arc_length(line, 0.5 * polyline_length(line));
  const ReinforcementLoops added = reinforcement_loops(r.intake.surface, *r.field, {}, {through});
  ASSERT_FALSE(added.loops.empty());
  const SurfaceDistance distance(r.intake.surface);
  TieInOptions opt;
  opt.clearance = rope_clearance_unit(r.intake, RunOptions{});
  opt.min_gap = 6 * opt.clearance;
  opt.max_rise = opt.min_gap;
  const TieInResult t = tie_in_loop(distance, net, added.loops[0].curve, opt);
  ASSERT_TRUE(t.net.has_value()) << t.why_not;
  const RopeGraph& tied = *t.net;
  EXPECT_GE(t.crossings, 2);
  EXPECT_EQ(tied.num_nodes(), net.num_nodes() + t.crossings);
  EXPECT_EQ(tied.num_edges(), net.num_edges() + 2 * t.crossings);
  EXPECT_EQ(connected_components(tied), 1);
  // Four ropes at every knot, each half-edge named once, every edge's ends at its knots.
  const auto incident = incident_halfedges(tied);
  for (int k = 0; k < tied.num_nodes(); ++k) {
    ASSERT_EQ(incident[k].size(), 4u) << "knot " << k;
    for (const HalfEdgeRef& h : tied.rotation[k])
      EXPECT_NE(std::find(incident[k].begin(), incident[k].end(), h), incident[k].end()) << "knot " << k;
  }
  for (const RopeEdge& e : tied.edges) {
    EXPECT_EQ(e.polyline.front(), tied.nodes[e.ends[0]]);
    EXPECT_EQ(e.polyline.back(), tied.nodes[e.ends[1]]);
  }
  // Crossings became knots, so the drawing is still one on the sphere.
  EXPECT_EQ(euler_characteristic(tied), 2);
  // The old knots and the rope are where they were.
  for (int k = 0; k < net.num_nodes(); ++k) EXPECT_EQ(tied.nodes[k], net.nodes[k]);
  double old_rope = 0;
  for (const RopeEdge& e : tied.edges)
    if (e.kind != EdgeKind::kReinforcement) old_rope += polyline_length(e.polyline);
  EXPECT_NEAR(old_rope, net.total_length(), 1e-9 * net.total_length());
}

}  // namespace
}  // namespace ropenet
