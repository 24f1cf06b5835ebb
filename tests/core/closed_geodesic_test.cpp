// Closed geodesics found as roots of the one-tension balance: on a sphere a wobbly loop settles
// as a great circle; on an ellipsoid a twisted loop settles as the middle principal section — a
// saddle of the length, which shortening would leave for the shortest section.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "ropenet/core/closed_geodesic.h"
#include "ropenet/core/frame.h"
#include "ropenet/core/shortest_rope.h"
#include "ropenet/intake/shapes.h"

namespace ropenet {
namespace {

TriMesh unit_sphere() {
  const TriMesh sphere = make_shape("sphere");
  return to_unit_frame(sphere, frame_of_box(bounding_box(sphere)));  // radius 0.5 about the origin
}

// Largest distance of the loop's points from the plane through the origin that fits them best.
double off_plane(const Polyline& loop) {
  Eigen::MatrixXd m(loop.size(), 3);
  for (size_t i = 0; i < loop.size(); ++i) m.row(i) = loop[i].transpose();
  const Vec3 normal = Eigen::JacobiSVD<Eigen::MatrixXd>(m, Eigen::ComputeThinV).matrixV().col(2);
  double worst = 0;
  for (const Vec3& p : loop) worst = std::max(worst, std::abs(p.dot(normal)));
  return worst;
}

ClosedGeodesicOptions options_for_tests() {
  ClosedGeodesicOptions o;
  o.clearance = 0.01;
  o.spacing = 0.02;
  o.reach = 0.06;
  o.tol = 0.01;
  return o;
}

TEST(ClosedGeodesic, AWobblyLoopOnASphereSettlesAsAGreatCircle) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  Polyline start;
  for (int i = 0; i < 90; ++i) {
    const double phi = 2 * M_PI * i / 90;
    start.push_back(0.5 * Vec3(std::cos(phi), std::sin(phi), 0.25 * std::sin(3 * phi)).normalized());
  }
  ASSERT_GT(off_plane(start), 0.1);
  const ClosedGeodesicResult r = closed_geodesic_near(distance, start, options_for_tests());
  EXPECT_TRUE(r.settled) << r.max_pull;
  EXPECT_LT(off_plane(r.loop), 0.02);  // of a plane through the centre (the start: over 0.1)
  EXPECT_NEAR(r.length, 2 * M_PI * 0.51, 0.02 * 2 * M_PI * 0.51);  // the icosphere is a little flatter
  for (const Vec3& p : r.loop) EXPECT_GE(distance.query(p).signed_distance, 0.01 - 1e-6);
}

TEST(ClosedGeodesic, ATwistedLoopOnAnEllipsoidSettlesAsTheMiddleSectionASaddle) {
  TriMesh mesh = unit_sphere();
  mesh.V.col(1) *= 0.7;  // semi-axes 0.5, 0.35, 0.25
  mesh.V.col(2) *= 0.5;
  const SurfaceDistance distance(mesh);
  // The (x, z) section, semi-axes 0.5 and 0.25, is the middle one: shorter loops exist (the
  // (y, z) section) and nearby loops tilted towards them are shorter, so it is not a minimum.
  Polyline start;
  for (int i = 0; i < 120; ++i) {
    const double phi = 2 * M_PI * i / 120;
    start.push_back(Vec3(0.5 * std::cos(phi), 0.06 * std::sin(2 * phi), 0.25 * std::sin(phi)));
  }
  ClosedGeodesicOptions o = options_for_tests();
  o.tol = 0.02;  // the squashed icosphere's facets tilt more
  const ClosedGeodesicResult r = closed_geodesic_near(distance, start, o);
  EXPECT_TRUE(r.settled) << r.max_pull;
  double off = 0;
  for (const Vec3& p : r.loop) off = std::max(off, std::abs(p.y()));
  EXPECT_LT(off, 0.015);
  // Ramanujan's perimeter of the ellipse at the clearance (semi-axes 0.51, 0.26).
  const double a = 0.51, b = 0.26, h = (a - b) * (a - b) / ((a + b) * (a + b));
  const double perimeter = M_PI * (a + b) * (1 + 3 * h / (10 + std::sqrt(4 - 3 * h)));
  EXPECT_NEAR(r.length, perimeter, 0.02 * perimeter);
}

TEST(ClosedGeodesic, TheLoopPullOfAGreatCircleIsNearlyNothingAndOfASmallCircleItsTurn) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  const auto circle = [&](double height) {  // a circle of latitude at the rope's clearance
    Polyline loop;
    const double r = std::sqrt(0.51 * 0.51 - height * height);
    for (int i = 0; i < 200; ++i) {
      const double phi = 2 * M_PI * i / 200;
      loop.push_back(onto_offset(distance, Vec3(r * std::cos(phi), r * std::sin(phi), height), 0.01));
    }
    loop.push_back(loop.front());
    return loop;
  };
  EXPECT_LT(max_loop_pull(distance, circle(0), 0.06, 0.0101), 0.02);
  // At latitude 30°, read 0.06 either side, the loop pulls sideways by its geodesic curvature
  // tan(30°) / 0.51 times 0.06.
  const double pull = max_loop_pull(distance, circle(0.51 * 0.5), 0.06, 0.0101);
  EXPECT_NEAR(pull, 0.06 * std::tan(M_PI / 6) / 0.51, 0.015);
}

TriMesh unit_cube() {
  const TriMesh cube = make_shape("cube");
  return to_unit_frame(cube, frame_of_box(bounding_box(cube)));  // [-0.5, 0.5]^3, sharp edges
}

// The belt round a box's four sides at height z, on the rope's clearance (its corners rounded).
Polyline belt(const SurfaceDistance& distance, double z, double tilt) {
  Polyline loop;
  for (int i = 0; i < 400; ++i) {
    const double phi = 2 * M_PI * i / 400;
    Vec3 p(std::cos(phi), std::sin(phi), 0);
    p /= p.cwiseAbs().maxCoeff();  // on the square of half-side 1
    p *= 0.5;
    p.z() = z + tilt * p.x();
    loop.push_back(onto_offset(distance, p, 0.01));
  }
  loop.push_back(loop.front());
  return loop;
}

TEST(ClosedGeodesic, ABeltRoundABoxPullsNothingWhereItBendsOverTheSharpEdges) {
  // Over an edge the rope lies on the offset's rounded cylinder: the surface pushes along every
  // normal there, so a straight belt balances at its corners as on its faces.
  const TriMesh mesh = unit_cube();
  const SurfaceDistance distance(mesh);
  EXPECT_LT(max_loop_pull(distance, belt(distance, 0.1, 0), 0.06, 0.0101), 0.01);
  // A belt that climbs the front face and drops down the back bends sideways at the side faces'
  // edges: there it pulls, by about the kink of its path unfolded.
  EXPECT_GT(max_loop_pull(distance, belt(distance, 0.1, 0.3), 0.06, 0.0101), 0.1);
}

TEST(ClosedGeodesic, ALoopCrossingABoxsSharpEdgesAslantSettlesStraight) {
  const TriMesh mesh = unit_cube();
  const SurfaceDistance distance(mesh);
  ClosedGeodesicOptions o = options_for_tests();
  const ClosedGeodesicResult r = closed_geodesic_near(distance, belt(distance, 0.1, 0.3), o);
  EXPECT_TRUE(r.settled) << r.max_pull;
  EXPECT_LE(r.max_pull, o.tol);
  for (const Vec3& p : r.loop) EXPECT_GE(distance.query(p).signed_distance, 0.01 - 1e-6);
  // No shorter than the box's girth (a loop round it, at the clearance).
  EXPECT_GT(r.length, 4.0);
}

}  // namespace
}  // namespace ropenet
