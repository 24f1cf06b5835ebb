// The shortest rope between fixed ends (on a sphere: a great-circle arc at the rope's clearance)
// and the exchange of two crossed ropes' parts.
#include <gtest/gtest.h>

#include <cmath>

#include "ropenet/core/frame.h"
#include "ropenet/core/shortest_rope.h"
#include "ropenet/intake/shapes.h"

namespace ropenet {
namespace {

TEST(ShortestRope, WrapsASphereAsAGreatCircleArcAtItsClearance) {
  const TriMesh sphere = make_shape("sphere");
  const TriMesh mesh = to_unit_frame(sphere, frame_of_box(bounding_box(sphere)));
  const SurfaceDistance distance(mesh);
  // From the north pole to the equator by a detour through a point 60° round the equator.
  const double rho = 0.51;
  Polyline line;
  for (int i = 0; i <= 60; ++i) {
    const double t = i / 60.0, lat = M_PI / 2 * (1 - t), lon = M_PI / 3 * std::sin(M_PI * t);
    line.push_back(rho * Vec3(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)));
  }
  ShortenOptions opt;
  opt.clearance = 0.01;
  opt.spacing = 0.01;
  const ShortenReport report = shorten_between_fixed_ends(distance, line, opt);
  EXPECT_TRUE(report.converged);
  EXPECT_FALSE(report.blocked);
  // A quarter of the great circle of radius 0.51, within the icosphere's flattening.
  EXPECT_NEAR(polyline_length(line), rho * M_PI / 2, 0.005);
  for (const Vec3& p : line) EXPECT_GE(distance.query(p).signed_distance, opt.clearance - 1e-6);
}

// Half a circle of latitude between fixed ends bends sideways in the surface by tan(latitude) of
// what it presses on it (κ_g / κ_n). Coulomb friction μ holds it where that is within μ
// (tan 4° = 0.07 < 0.15) and lets it slide towards the great circle where it is not (tan 20°).
TEST(ShortestRope, FrictionHoldsARopeWhoseSidewaysPullIsWithinMuOfItsPress) {
  const TriMesh sphere = make_shape("sphere");
  const TriMesh mesh = to_unit_frame(sphere, frame_of_box(bounding_box(sphere)));
  const SurfaceDistance distance(mesh);
  const auto shortened = [&](double latitude_deg, double friction) {
    const double rho = 0.51, lat = latitude_deg * M_PI / 180;
    Polyline line;
    for (int i = 0; i <= 80; ++i) {
      const double lon = M_PI * i / 80;
      line.push_back(rho * Vec3(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)));
    }
    const double before = polyline_length(line);
    ShortenOptions opt;
    opt.clearance = 0.01;
    opt.spacing = 0.01;
    opt.friction = friction;
    shorten_between_fixed_ends(distance, line, opt);
    return polyline_length(line) / before;
  };
  // Without friction, the great-circle arc over the pole: (π − 2·lat) / (π cos lat) of the half circle.
  const auto great_arc = [](double deg) { return (M_PI - 2 * deg * M_PI / 180) / (M_PI * std::cos(deg * M_PI / 180)); };
  EXPECT_GT(shortened(4, 0.15), 0.995);
  EXPECT_NEAR(shortened(4, 0), great_arc(4), 0.005);
  EXPECT_LT(shortened(20, 0.15), 0.99);
  EXPECT_NEAR(shortened(20, 0), great_arc(20), 0.01);
}

// A rope whose ends and start lie far out in the air is pulled onto the sphere over its top:
// two tangents from the ends and the great-circle arc between them, at the clearance — points
// that start far out reach the surface without passing into it.
TEST(ShortestRope, FromFarInTheAirOntoTheSphereByTangentsAndAnArc) {
  const TriMesh sphere = make_shape("sphere");
  const TriMesh mesh = to_unit_frame(sphere, frame_of_box(bounding_box(sphere)));
  const SurfaceDistance distance(mesh);
  const double far = 1.5, rho = 0.51;
  Polyline line;
  for (int i = 0; i <= 40; ++i) {
    const double t = M_PI * i / 40;
    line.push_back(far * Vec3(std::cos(t), 0, std::sin(t)));
  }
  ShortenOptions opt;
  opt.clearance = 0.01;
  opt.spacing = 0.02;
  opt.max_iterations = 2000;
  const ShortenReport report = shorten_between_fixed_ends(distance, line, opt);
  EXPECT_FALSE(report.blocked);
  const double tangent = std::sqrt(far * far - rho * rho), arc = rho * (M_PI - 2 * std::acos(rho / far));
  EXPECT_NEAR(polyline_length(line), 2 * tangent + arc, 0.01);
  for (const Vec3& p : line) EXPECT_GE(distance.query(p).signed_distance, opt.clearance * 0.5);
}

TEST(ShortestRope, StraightWhereNothingIsInTheWay) {
  const TriMesh sphere = make_shape("sphere");
  const TriMesh mesh = to_unit_frame(sphere, frame_of_box(bounding_box(sphere)));
  const SurfaceDistance distance(mesh);
  Polyline line = {Vec3(1, 0, 0), Vec3(1, 0.5, 0.3), Vec3(1, 1, 0)};
  ShortenOptions opt;
  opt.spacing = 0.05;
  shorten_between_fixed_ends(distance, line, opt);
  EXPECT_NEAR(polyline_length(line), 1.0, 1e-3);
}

TEST(ShortestRope, CrossedRopesExchangeTheirPartsWhereTheyMeet) {
  // Both leave the origin; a goes up then down, b down then up: they cross at (2, 0, 0).
  Polyline a = {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0), Vec3(3, -1, 0)};
  Polyline b = {Vec3(0, 0, 0), Vec3(1, -1, 0), Vec3(2, 0.001, 0), Vec3(3, 1, 0)};
  const double total = polyline_length(a) + polyline_length(b);
  ASSERT_TRUE(exchange_up_to_meeting(nullptr, a, b, 0.5, 0.01));
  EXPECT_EQ(a.front(), Vec3(0, 0, 0));
  EXPECT_EQ(a.back(), Vec3(3, -1, 0));  // each keeps its far end
  EXPECT_EQ(b.back(), Vec3(3, 1, 0));
  EXPECT_LT(a[1].y(), 0);  // and leaves along the other's way, so the two no longer cross
  EXPECT_GT(b[1].y(), 0);
  EXPECT_NEAR(polyline_length(a) + polyline_length(b), total, 2 * 0.001 + 1e-12);
}

TEST(ShortestRope, RopesThatNeverMeetAgainAreLeftAlone) {
  Polyline a = {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 2, 0)};
  Polyline b = {Vec3(0, 0, 0), Vec3(1, -1, 0), Vec3(2, -2, 0)};
  const Polyline a0 = a, b0 = b;
  EXPECT_FALSE(exchange_up_to_meeting(nullptr, a, b, 0.5, 0.01));
  EXPECT_EQ(a, a0);
  EXPECT_EQ(b, b0);
}

// A point of a rope on the sphere `rho` from its centre, `angle` round the equator.
Vec3 on_equator(double rho, double angle) { return rho * Vec3(std::cos(angle), std::sin(angle), 0); }

TEST(ShortestRope, APointBendingInMidAirGoesOntoItsNeighboursChord) {
  const TriMesh sphere = make_shape("sphere");
  const TriMesh mesh = to_unit_frame(sphere, frame_of_box(bounding_box(sphere)));
  const SurfaceDistance distance(mesh);
  const double clearance = 0.01, contact = clearance + 1e-3, rho = 0.5 + clearance;
  // A rope along the equator at its clearance with one point pulled 0.02 out: a kink in the air.
  Polyline line;
  for (int i = -3; i <= 3; ++i) line.push_back(on_equator(rho, 0.02 * i));
  line[3] = on_equator(rho + 0.02, 0);
  const double before = polyline_length(line);
  ASSERT_GT(bend_in_air(distance, contact, line, 3), 0.02);
  EXPECT_EQ(straighten_in_air(distance, line, clearance, contact, 0.02), 1);
  for (size_t i = 1; i + 1 < line.size(); ++i) EXPECT_LE(bend_in_air(distance, contact, line, i), 0.02) << i;
  // On the chord itself: straight between its neighbours.
  EXPECT_NEAR((line[3] - line[2]).normalized().dot((line[4] - line[3]).normalized()), 1, 1e-12);
  EXPECT_LT(polyline_length(line), before);
  EXPECT_EQ(line.front(), on_equator(rho, -0.06));  // the ends (knots) stay
  EXPECT_EQ(line.back(), on_equator(rho, 0.06));
}

TEST(ShortestRope, APointWhoseChordCutsTheObjectGoesOntoTheSurface) {
  const TriMesh sphere = make_shape("sphere");
  const TriMesh mesh = to_unit_frame(sphere, frame_of_box(bounding_box(sphere)));
  const SurfaceDistance distance(mesh);
  const double clearance = 0.02, contact = clearance + 1e-3, rho = 0.5 + clearance;
  // Neighbours 0.4 rad apart: the chord between them comes within half the clearance of the
  // sphere, so the lifted point between them is put back on the offset surface instead.
  Polyline line = {on_equator(rho, -0.2), on_equator(rho + 0.05, 0), on_equator(rho, 0.2)};
  ASSERT_GT(bend_in_air(distance, contact, line, 1), 0.02);
  EXPECT_EQ(straighten_in_air(distance, line, clearance, contact, 0.02), 1);
  EXPECT_NEAR(distance.query(line[1]).signed_distance, clearance, 1e-6);
  EXPECT_EQ(bend_in_air(distance, contact, line, 1), 0);  // it bends, on the surface
  for (int s = 0; s <= 20; ++s)
    for (const auto& [a, b] : {std::pair(line[0], line[1]), std::pair(line[1], line[2])})
      EXPECT_GE(distance.query(a + (b - a) * (s / 20.0)).signed_distance, 0.75 * clearance);
  EXPECT_EQ(straighten_in_air(distance, line, clearance, contact, 0.02), 0);  // nothing left to do
}

TEST(ShortestRope, APointThatCanGoNowhereClearStaysAsItIs) {
  const TriMesh sphere = make_shape("sphere");
  const TriMesh mesh = to_unit_frame(sphere, frame_of_box(bounding_box(sphere)));
  const SurfaceDistance distance(mesh);
  const double clearance = 0.02, contact = clearance + 1e-3, rho = 0.5 + clearance;
  // Neighbours a right angle apart: neither the chord nor the two chords to the surface clear it.
  Polyline line = {on_equator(rho, -M_PI / 4), on_equator(rho + 0.3, 0), on_equator(rho, M_PI / 4)};
  const Polyline before = line;
  EXPECT_EQ(straighten_in_air(distance, line, clearance, contact, 0.02), 0);
  EXPECT_EQ(line, before);
}

}  // namespace
}  // namespace ropenet
