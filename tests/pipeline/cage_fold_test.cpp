// A cage loop that folds once its arcs are shortened between its knots is found and left out:
// on a sphere, a small circle crossing the equator twice has no shortest arcs of its own between
// those crossings (both slide onto the equator's arc), while great circles keep theirs.
#include <gtest/gtest.h>

#include <cmath>

#include "support/test_support.h"

#include "pipeline/stage_calls.h"
#include "ropenet/core/errors.h"
#include "ropenet/core/frame.h"
#include "ropenet/loops/key_loops.h"
#include "ropenet/pipeline.h"
#include "ropenet/intake/shapes.h"
#include "ropenet/network/cage_net.h"
#include "ropenet/tighten/tighten.h"

namespace ropenet {
namespace {

using testing::unit_sphere;

constexpr double kClearance = 0.01;

// The circle of the sphere of radius r whose plane is `axis` · p = offset (closed polyline).
ClosedGeodesicResult circle(const Vec3& axis, double offset, double r, double max_pull) {
  const Vec3 a = (std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(axis).normalized();
  const Vec3 b = axis.cross(a);
  const double radius = std::sqrt(r * r - offset * offset);
  ClosedGeodesicResult c;
  for (int i = 0; i <= 160; ++i) {
    const double phi = 2 * M_PI * (i % 160) / 160;
    c.loop.push_back(offset * axis + radius * (std::cos(phi) * a + std::sin(phi) * b));
  }
  c.max_pull = max_pull;
  c.settled = max_pull < 0.01;
  return c;
}

CageOptions cage_options() {
  CageOptions o;
  o.geodesic.clearance = kClearance;
  o.geodesic.spacing = 0.02;
  o.geodesic.reach = 0.06;
  o.geodesic.tol = 0.005;
  o.knot_size = 0.06;
  return o;
}

CageResult cage_of(const SurfaceDistance& distance, const std::vector<ClosedGeodesicResult>& loops) {
  std::vector<Polyline> starts;
  for (const ClosedGeodesicResult& l : loops) starts.push_back(l.loop);
  return cage_net(distance, starts, cage_options(), loops);
}

TEST(CageFold, ASmallCircleWhoseArcsSlideOntoTheEquatorIsTheLoopThatFolds) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  const double r = 0.5 + kClearance;
  // The equator, a meridian, and a small circle 60° across (plane x = r/2) that crosses the
  // equator at two knots 120° apart: each of its arcs between them, shortened without friction,
  // is the equator's. With friction (½ μ = 0.15 on the ropes) each stops short of it, where it
  // bends sideways by no more than 0.15 of its press: nothing folds.
  const std::vector<ClosedGeodesicResult> loops = {circle(Vec3::UnitZ(), 0, r, 0), circle(Vec3::UnitX(), 0, r, 0),
                                                   circle(Vec3::UnitX(), 0.5 * r, r, 0.3)};
  const CageResult cage = cage_of(distance, loops);
  ASSERT_FALSE(cage.graph.nodes.empty()) << cage.why_not;
  ASSERT_EQ(cage.chosen, (std::vector<int>{0, 1, 2}));
  ASSERT_EQ(cage.graph.num_nodes(), 4);
  EXPECT_EQ(folded_cage_loop(mesh, kClearance, 0, cage), 2);
  EXPECT_EQ(folded_cage_loop(mesh, kClearance, 0.3, cage), -1);
  // Without it, the two great circles keep their arcs: nothing folds.
  const CageResult without = cage_of(distance, {loops[0], loops[1]});
  ASSERT_EQ(without.graph.num_nodes(), 2);
  EXPECT_EQ(folded_cage_loop(mesh, kClearance, 0, without), -1);
}

TEST(CageFold, ThreeGreatCirclesHaveNoLoopThatFolds) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  const double r = 0.5 + kClearance;
  const CageResult cage = cage_of(distance, {circle(Vec3::UnitX(), 0, r, 0), circle(Vec3::UnitY(), 0, r, 0),
                                             circle(Vec3::UnitZ(), 0, r, 0)});
  ASSERT_EQ(cage.graph.num_nodes(), 6);
  EXPECT_EQ(folded_cage_loop(mesh, kClearance, 0, cage), -1);
}

// The one-tension settling moves only knots friction does not hold: an equator and a small
// circle 0.14 R off a great circle, knotted where they cross. The small circle turns sideways
// by 0.14 of its bend over the sphere, within the ropes' ½ μ = 0.15, so friction holds its rope;
// at each knot its strand is kinked sideways (about 0.017 of the tension, read over the knot's
// size: more than the settling's tolerance without friction) but both loops press the knot on
// the sphere, and ½ μ of that press holds it. Aimed at frictionless balance, the settling moved
// such knots, trading them against knots that friction does not hold.
TEST(OneTensionSettle, KnotsThatFrictionHoldsStayWhereTheyAre) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  const double r = 0.5 + kClearance;
  const CageResult cage = cage_of(distance, {circle(Vec3::UnitZ(), 0, r, 0), circle(Vec3::UnitX(), 0.14 * r, r, 0)});
  ASSERT_EQ(cage.graph.num_nodes(), 2);
  TightenOptions to;
  to.rope_radius = kClearance;
  to.friction = 0.3;
  to.tension_ratio = 1;
  to.one_tension_steps = 30;
  const TightenResult t = tighten_net(mesh, cage.graph, to);
  EXPECT_TRUE(t.stats.holds_at_one_tension) << t.stats.max_one_tension_friction_held;
  EXPECT_GT(t.stats.max_one_tension_frictionless, 0.5 * to.residual_tol);
  for (int k = 0; k < cage.graph.num_nodes(); ++k)
    EXPECT_LT((t.graph.nodes[k] - cage.graph.nodes[k]).norm(), 1e-6) << "knot " << k;
}

// Two cages as made are the same where their knots and rope paths match within the tolerance.
TEST(CageMemo, TheSameCageIsTheOneWhoseKnotsAndPathsMatchWithinTheTolerance) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  const double r = 0.5 + kClearance;
  const CageResult three = cage_of(distance, {circle(Vec3::UnitX(), 0, r, 0), circle(Vec3::UnitY(), 0, r, 0),
                                              circle(Vec3::UnitZ(), 0, r, 0)});
  ASSERT_EQ(three.graph.num_nodes(), 6);
  EXPECT_TRUE(same_cage(three.graph, three.graph, 1e-9));
  RopeGraph moved = three.graph;
  for (Vec3& p : moved.nodes) p += Vec3(0.004, 0, 0);
  for (RopeEdge& e : moved.edges)
    for (Vec3& p : e.polyline) p += Vec3(0.004, 0, 0);
  EXPECT_TRUE(same_cage(three.graph, moved, 0.005));
  EXPECT_FALSE(same_cage(three.graph, moved, 0.003));
  // The same knots, but one rope between two of them runs another way round.
  RopeGraph rerouted = three.graph;
  for (Vec3& p : rerouted.edges[0].polyline)
    if (p != rerouted.edges[0].polyline.front() && p != rerouted.edges[0].polyline.back()) p *= 1.2;
  EXPECT_FALSE(same_cage(three.graph, rerouted, 0.005));
  const CageResult two = cage_of(distance, {circle(Vec3::UnitX(), 0, r, 0), circle(Vec3::UnitY(), 0, r, 0)});
  EXPECT_FALSE(same_cage(three.graph, two.graph, 0.005));
}

// A run's cage tries share their work: a start settled once is not settled again, and a cage
// already tightened is not made again.
TEST(CageMemo, ACageTriedOnceIsNotMadeAgainAndItsStartsAreNotSettledAgain) {
  RunOptions opt;
  opt.stop_after = Stage::kIntake;
  opt.target_faces = 2000;
  const RunResult run = run_pipeline(load_input("shape:sphere"), "shape:sphere", opt);
  NetState net;
  net.cage = true;
  net.cage_starts = cage_loop_starts(run.intake.surface, CageStarts::kPrincipalSections);
  ASSERT_GE(net.cage_starts.size(), 2u);
  CageMemo memo;
  NetState first = net;
  const SelectResult made = call_cage(run.intake, first, opt, nullptr, &memo);
  ASSERT_GT(made.graph.num_nodes(), 0);
  EXPECT_EQ(memo.settled.size(), net.cage_starts.size());
  // Taken from the memo, the starts are the ones it settled: mark one and see it come back.
  memo.settled[0].second.max_pull = 0.123;
  NetState again = net;
  const SelectResult remade = call_cage(run.intake, again, opt, nullptr, &memo);
  EXPECT_EQ(memo.settled.size(), net.cage_starts.size());
  EXPECT_EQ(again.cage_settled[0].max_pull, 0.123);
  EXPECT_TRUE(same_cage(made.graph, remade.graph, 1e-12));
  memo.tightened.push_back(made.graph);
  NetState third = net;
  EXPECT_THROW(call_cage(run.intake, third, opt, nullptr, &memo), NoNetError);
}

}  // namespace
}  // namespace ropenet
