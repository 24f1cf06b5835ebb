// The cage: three loops round a sphere, each settled as a great circle, knotted at their six
// crossings — a net of degree 4 that balances at one tension; loops that touch no other are
// left out, and loops that cross nowhere make no net.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "ropenet/core/frame.h"
#include "ropenet/core/polyline.h"
#include "ropenet/intake/shapes.h"
#include "ropenet/loops/key_loops.h"
#include "ropenet/network/cage_net.h"
#include "ropenet/tighten/tighten.h"

namespace ropenet {
namespace {

TriMesh unit_sphere() {
  const TriMesh sphere = make_shape("sphere");
  return to_unit_frame(sphere, frame_of_box(bounding_box(sphere)));
}

// A loop round the sphere about `axis`, tipped a little and wobbling (not a geodesic).
Polyline loop_about(const Vec3& axis, double wobble) {
  const Vec3 a = (std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(axis).normalized();
  const Vec3 b = axis.cross(a);
  Polyline loop;
  for (int i = 0; i < 120; ++i) {
    const double phi = 2 * M_PI * i / 120;
    loop.push_back(0.5 * (std::cos(phi) * a + std::sin(phi) * b + wobble * std::sin(2 * phi + 0.3) * axis).normalized());
  }
  return loop;
}

CageOptions cage_options() {
  CageOptions o;
  o.geodesic.clearance = 0.01;
  o.geodesic.spacing = 0.02;
  o.geodesic.reach = 0.06;
  o.geodesic.tol = 0.02;
  o.knot_size = 0.06;
  return o;
}

TEST(CageNet, ThreeLoopsRoundASphereMakeSixKnotsOfDegreeFourThatBalanceAtOneTension) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  const CageResult cage = cage_net(distance, {loop_about(Vec3::UnitX(), 0.1), loop_about(Vec3::UnitY(), 0.1),
                                              loop_about(Vec3::UnitZ(), 0.1)}, cage_options());
  ASSERT_FALSE(cage.graph.nodes.empty()) << cage.why_not;
  EXPECT_EQ(cage.loops_in_net, 3);
  EXPECT_EQ(cage.graph.num_nodes(), 6);
  EXPECT_EQ(cage.graph.num_edges(), 12);
  EXPECT_EQ(connected_components(cage.graph), 1);
  const auto incident = incident_halfedges(cage.graph);
  for (int k = 0; k < cage.graph.num_nodes(); ++k) EXPECT_EQ(incident[k].size(), 4u);
  ASSERT_EQ(cage.graph.rotation.size(), 6u);
  for (const RopeEdge& e : cage.graph.edges) {
    EXPECT_EQ(e.polyline.front(), cage.graph.nodes[e.ends[0]]);
    EXPECT_EQ(e.polyline.back(), cage.graph.nodes[e.ends[1]]);
  }
  // Tightened as it is judged (one tension, friction half used), it holds.
  TightenOptions to;
  to.rope_radius = 0.01;
  to.tension_ratio = 1;
  to.one_tension_steps = 30;
  const TightenResult t = tighten_net(mesh, cage.graph, to);
  EXPECT_TRUE(t.stats.holds_at_one_tension) << t.stats.max_one_tension_friction_held;
  EXPECT_LT(t.stats.max_one_tension_frictionless, 0.05);
}

// Made again from the same starts with one loop left out: the loops come as settled (not
// settled again), the loop left out is in no knot, and each knot names the two loops crossing
// there.
TEST(CageNet, ACageMadeAgainWithoutALoopKeepsTheOthersAsSettled) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  const std::vector<Polyline> starts = {loop_about(Vec3::UnitX(), 0.1), loop_about(Vec3::UnitY(), 0.1),
                                        loop_about(Vec3::UnitZ(), 0.1)};
  const CageResult all = cage_net(distance, starts, cage_options());
  ASSERT_EQ(all.chosen, (std::vector<int>{0, 1, 2}));
  CageOptions o = cage_options();
  o.left_out = {1};
  std::vector<ClosedGeodesicResult> settled = all.loops;
  settled[0].max_pull = 0.123;  // marked: taken as given, not settled again
  const CageResult without = cage_net(distance, starts, o, settled);
  ASSERT_FALSE(without.graph.nodes.empty()) << without.why_not;
  EXPECT_EQ(without.chosen, (std::vector<int>{0, 2}));
  EXPECT_EQ(without.loops[0].max_pull, 0.123);
  EXPECT_EQ(without.graph.num_nodes(), 2);
  ASSERT_EQ(without.knot_loops.size(), 2u);
  for (const auto& pair : without.knot_loops) EXPECT_EQ(pair, (std::array<int, 2>{0, 2}));
}

TEST(CageNet, ALoopThatCrossesNoOtherIsLeftOut) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  // Two great circles cross twice; a third loop, wholly in the air away from the sphere, crosses neither.
  Polyline far;
  for (int i = 0; i < 60; ++i) {
    const double phi = 2 * M_PI * i / 60;
    far.push_back(Vec3(2 + 0.1 * std::cos(phi), 0.1 * std::sin(phi), 0));
  }
  const CageResult cage = cage_net(distance, {loop_about(Vec3::UnitX(), 0), loop_about(Vec3::UnitY(), 0), far},
                                   cage_options());
  ASSERT_FALSE(cage.graph.nodes.empty()) << cage.why_not;
  EXPECT_EQ(cage.loops_in_net, 2);
  EXPECT_EQ(cage.graph.num_nodes(), 2);
  EXPECT_EQ(cage.graph.num_edges(), 4);
}

// The straightest pair, whose loops cross once on the surface (at their other crossing one
// rope passes over the other in the air), is no cage; a pair that crosses twice is chosen.
TEST(CageNet, APairThatCrossesOnceDoesNotKeepOutAPairThatCrossesTwice) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  const auto settled = [](Polyline loop, double pull) {  // on the rope's clearance, as settled loops are
    ClosedGeodesicResult c;
    for (Vec3& p : loop) p *= 1.02;
    loop.push_back(loop.front());
    c.loop = std::move(loop);
    c.max_pull = pull;
    c.length = polyline_length(c.loop);
    return c;
  };
  Polyline over = loop_about(Vec3::UnitX(), 0);  // through (0, ±0.5, 0), where it crosses the equator
  for (Vec3& p : over)
    if (p.y() < -0.4) p *= 1.3;  // lifted 0.15 off the sphere round (0, −0.5, 0)
  const std::vector<ClosedGeodesicResult> loops = {settled(loop_about(Vec3::UnitZ(), 0), 0.001), settled(over, 0.002),
                                                   settled(loop_about(Vec3::UnitY(), 0), 0.003)};
  std::vector<Polyline> starts;
  for (const ClosedGeodesicResult& l : loops) starts.push_back(l.loop);
  CageOptions o = cage_options();
  o.max_loops = 2;
  const CageResult cage = cage_net(distance, starts, o, loops);
  ASSERT_FALSE(cage.graph.nodes.empty()) << cage.why_not;
  EXPECT_EQ(cage.chosen, (std::vector<int>{0, 2}));
  EXPECT_EQ(cage.graph.num_nodes(), 2);
  EXPECT_EQ(cage.graph.num_edges(), 4);
}

TEST(CageNet, TheStraightestLoopDoesNotKeepOutACageItCannotJoin) {
  // A dumbbell's principal sections: the loop round its bar is the straightest, but any loop
  // crossing it crosses it twice a bar's width apart, closer than two knots; the two loops
  // along the dumbbell cross cleanly at its ends.
  const TriMesh shape = make_shape("dumbbell");
  const TriMesh mesh = to_unit_frame(shape, frame_of_box(bounding_box(shape)));
  const SurfaceDistance distance(mesh);
  CageOptions o = cage_options();
  o.geodesic.clearance = 0.005;
  o.geodesic.spacing = mean_edge_length(mesh);
  o.geodesic.reach = o.knot_size = 0.05;
  o.geodesic.tol = 0.005;
  const CageResult cage = cage_net(distance, cage_loop_starts(mesh, CageStarts::kPrincipalSections), o);
  ASSERT_FALSE(cage.graph.nodes.empty()) << cage.why_not;
  EXPECT_EQ(cage.loops_in_net, 2);
  for (const Vec3& a : cage.graph.nodes)
    for (const Vec3& b : cage.graph.nodes)
      if (a != b) EXPECT_GE((a - b).norm(), 2 * o.knot_size);
}

// A cube's spreads are one along every axis, so its principal axes are whatever the
// triangulation makes them; the cage's sections are turned to the directions its faces face:
// three belts across its faces (each 4 sides long, through four face centres), however the cube
// is turned.
TEST(CageNet, ACubesSectionsAreBeltsAcrossItsFacesHoweverItIsTurned) {
  TriMesh cube = make_shape("cube");
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (int v = 0; v < cube.num_vertices(); ++v) cube.V.row(v) = (turn * Vec3(cube.V.row(v).transpose())).transpose();
  const double side = 1.0;  // the built-in cube
  const std::vector<Polyline> starts = cage_loop_starts(cube, CageStarts::kPrincipalSections);
  ASSERT_EQ(starts.size(), 3u);
  for (const Polyline& s : starts) {
    EXPECT_NEAR(polyline_length(s), 4 * side, 1e-3 * side);
    // In a plane normal to one of the turned cube's face normals.
    Vec3 centre = Vec3::Zero(), area = Vec3::Zero();
    for (const Vec3& p : s) centre += p / static_cast<double>(s.size());
    for (size_t i = 0; i + 1 < s.size(); ++i) area += (s[i] - centre).cross(s[i + 1] - centre);
    const Vec3 normal = area.normalized();
    double best = 0;
    for (int i = 0; i < 3; ++i) best = std::max(best, std::abs(normal.dot(turn.col(i))));
    EXPECT_NEAR(best, 1.0, 1e-6);
  }
}

// A great circle round the sphere about `axis` (a closed geodesic).
Polyline great_circle(const Vec3& axis) { return loop_about(axis.normalized(), 0); }

// Where the caller's test says which cages slings can take (here: rope within a tenth of the
// radius of the top), a cage it accepts is chosen over the one the loops alone would give: of
// two loops low round the sphere and one over its top, at most two loops, the cage keeps the
// one over the top, though it is the least straight.
TEST(CageNet, ACageSlingsCanReachIsChosenOverOneTheyCannot) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  const double tip = 20 * M_PI / 180;
  // The loop over the top wobbles and is taken as it starts (no steps), so it is the least
  // straight: seeded by the straightest, the cage is the two low loops.
  const std::vector<Polyline> starts = {great_circle(Vec3::UnitZ()),
                                        great_circle(Vec3(std::sin(tip), 0, std::cos(tip))),
                                        loop_about(Vec3::UnitY(), 0.05)};
  CageOptions o = cage_options();
  o.max_loops = 2;
  o.geodesic.max_steps = 0;
  const CageResult plain = cage_net(distance, starts, o);
  ASSERT_FALSE(plain.graph.nodes.empty()) << plain.why_not;
  EXPECT_EQ(plain.chosen, (std::vector<int>{0, 1}));  // the first two: the test below changes it
  EXPECT_FALSE(plain.offers_slings);
  int asked = 0;
  o.offers_slings = [&](const RopeGraph& loops) {
    ++asked;
    for (const RopeEdge& e : loops.edges)
      for (const Vec3& p : e.polyline)
        if (p.z() > 0.45) return true;
    return false;
  };
  const CageResult lifting = cage_net(distance, starts, o);
  ASSERT_FALSE(lifting.graph.nodes.empty()) << lifting.why_not;
  EXPECT_GT(asked, 0);
  EXPECT_TRUE(lifting.offers_slings);
  ASSERT_EQ(lifting.chosen.size(), 2u);
  EXPECT_EQ(lifting.chosen.back(), 2);
  EXPECT_EQ(lifting.graph.num_nodes(), 2);
}

// The lifting loops' starts lie in vertical planes through the plumb line (through the centre
// of gravity, not the surface's centroid: the mug's handle moves it) and run over the top.
TEST(CageNet, LiftingLoopsRunOverTheTopInVerticalPlanesThroughThePlumbLine) {
  const TriMesh shape = make_shape("mug");
  const TriMesh mesh = to_unit_frame(shape, frame_of_box(bounding_box(shape)));
  const Vec3 up = Vec3::UnitZ(), cog(0.03, -0.02, -0.05);  // off the centroid on purpose
  double top = -1e300;
  for (int v = 0; v < mesh.num_vertices(); ++v) top = std::max(top, mesh.vertex(v).dot(up));
  const std::vector<Polyline> starts = lifting_loop_starts(mesh, cog, up, CageStarts::kPrincipalHulls);
  ASSERT_EQ(starts.size(), 4u);
  for (const Polyline& s : starts) {
    Vec3 centre = Vec3::Zero(), area = Vec3::Zero();
    for (const Vec3& p : s) centre += p / static_cast<double>(s.size());
    for (size_t i = 0; i + 1 < s.size(); ++i) area += (s[i] - centre).cross(s[i + 1] - centre);
    const Vec3 normal = area.normalized();
    EXPECT_NEAR(normal.dot(up), 0, 1e-9);  // a vertical plane ...
    double off = 0, highest = -1e300;
    for (const Vec3& p : s) {
      off = std::max(off, std::abs((p - cog).dot(normal)));  // ... through the centre of gravity
      highest = std::max(highest, p.dot(up));
    }
    EXPECT_LT(off, 1e-9);
    EXPECT_GT(highest, top - 0.05);
  }
}

// Two crossings of a pair of loops drawn together as a cage is tightened leave two ropes between
// the same knots on one path: refused like ropes that cross without a knot. Apart by more than a
// rope's diameter, or between other knots, they are two ropes.
TEST(CageNet, TwoRopesOnOnePathBetweenTheSameKnotsAreRefused) {
  const double radius = 0.005;
  RopeGraph net;
  net.nodes = {Vec3(0, 0, 0), Vec3(0.02, 0, 0), Vec3(0.5, 0, 0)};
  const auto edge = [](int a, int b, Polyline line) {
    RopeEdge e;
    e.ends = {a, b};
    e.polyline = std::move(line);
    return e;
  };
  const RopeEdge one = edge(0, 1, {Vec3(0, 0, 0), Vec3(0.01, 0.002, 0), Vec3(0.02, 0, 0)});
  const RopeEdge same = edge(1, 0, {Vec3(0.02, 0, 0), Vec3(0.01, 0, 0), Vec3(0, 0, 0)});
  const RopeEdge apart = edge(0, 1, {Vec3(0, 0, 0), Vec3(0.01, 3 * radius, 0), Vec3(0.02, 0, 0)});
  const RopeEdge elsewhere = edge(0, 2, {Vec3(0, 0, 0), Vec3(0.01, 0, 0), Vec3(0.5, 0, 0)});
  EXPECT_TRUE(ropes_lie_on_each_other(one, same, radius));
  EXPECT_FALSE(ropes_lie_on_each_other(one, apart, radius));
  EXPECT_FALSE(ropes_lie_on_each_other(one, elsewhere, radius));
  net.edges = {one, same};
  const auto meet = ropes_meeting_away_from_knots(net, radius, 6 * radius);  // both wholly in the knots' reach
  ASSERT_TRUE(meet.has_value());
  EXPECT_EQ(*meet, std::make_pair(0, 1));
  net.edges = {one, apart};
  EXPECT_FALSE(ropes_meeting_away_from_knots(net, radius, 6 * radius).has_value());
}

TEST(CageNet, LoopsThatCrossNowhereMakeNoNet) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  const CageResult cage = cage_net(distance, {loop_about(Vec3::UnitZ(), 0)}, cage_options());
  EXPECT_TRUE(cage.graph.nodes.empty());
  EXPECT_FALSE(cage.why_not.empty());
}

// A knot where two loops cross: loop 0 passes straight through, loop 1's ropes are 120° apart
// (60° from straight). The more bent strand is loop 1's; paired the other way, a strand whose
// ropes are 60° apart turns back.
TEST(CageNet, TheMoreBentStrandAtAKnotIsTheOneThatTurnsMost) {
  RopeGraph net;
  net.nodes = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0.5, 0.866, 0), Vec3(0.5, -0.866, 0)};
  const auto edge = [](int a, int b, const Vec3& pa, const Vec3& pb) {
    RopeEdge e;
    e.ends = {a, b};
    e.polyline = {pa, 0.5 * (pa + pb), pb};
    return e;
  };
  for (int far = 1; far <= 4; ++far) net.edges.push_back(edge(0, far, net.nodes[0], net.nodes[far]));
  const StrandAtKnot bent = more_bent_strand_at(net, 0, {0, 0, 1, 1}, 0.1);
  EXPECT_EQ(bent.loop, 1);
  EXPECT_NEAR(bent.cos_between, -0.5, 1e-3);
  EXPECT_EQ(more_bent_strand_at(net, 0, {1, 1, 0, 0}, 0.1).loop, 0);
  const StrandAtKnot back = more_bent_strand_at(net, 0, {0, 1, 0, 1}, 0.1);  // loop 0: to +x and (0.5, 0.866)
  EXPECT_EQ(back.loop, 0);
  EXPECT_NEAR(back.cos_between, 0.5, 1e-3);
  EXPECT_EQ(more_bent_strand_at(net, 0, {0, 0, 0, 1}, 0.1).loop, -1);  // not two strands of two ropes each
  EXPECT_EQ(more_bent_strand_at(net, 0, {0, 0}, 0.1).loop, -1);        // edges without loops
}

}  // namespace
}  // namespace ropenet
