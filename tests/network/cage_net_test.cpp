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

TEST(CageNet, LoopsThatCrossNowhereMakeNoNet) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  const CageResult cage = cage_net(distance, {loop_about(Vec3::UnitZ(), 0)}, cage_options());
  EXPECT_TRUE(cage.graph.nodes.empty());
  EXPECT_FALSE(cage.why_not.empty());
}

}  // namespace
}  // namespace ropenet
