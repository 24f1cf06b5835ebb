// Empty digons (src/network/digons.cpp): two ropes between the same two knots that fall onto one
// another when shortened are merged into one knot, keeping the net 4-regular, connected and on
// the same surface; a loop cut by two knots whose ropes fall onto one another is dropped.
#include <gtest/gtest.h>

#include <cmath>

#include "network/detail/digons.h"
#include "ropenet/core/frame.h"
#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/intake/shapes.h"

namespace ropenet {
namespace {

constexpr double kDeg = M_PI / 180;

// An arc on the sphere of radius 0.5 from longitude lon0 to lon1 (degrees) on the equator,
// bulging to latitude `peak` (degrees) half-way.
Polyline arc(double lon0, double lon1, double peak) {
  Polyline line;
  for (int i = 0; i <= 60; ++i) {
    const double t = i / 60.0, lat = peak * kDeg * std::sin(M_PI * t), lon = (lon0 + t * (lon1 - lon0)) * kDeg;
    line.push_back(0.5 * Vec3(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)));
  }
  return line;
}

// The equator and a rope weaving across it four times, at longitudes 0, 20, 180 and 200:
// small bumps north between 0–20 and 180–200, wide swings south between.
RopeGraph weave() {
  RopeGraph g;
  const double lon[4] = {0, 20, 180, 200};
  for (double l : lon) g.nodes.push_back(0.5 * Vec3(std::cos(l * kDeg), std::sin(l * kDeg), 0));
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    const double to = j == 0 ? 360 : lon[j];
    g.edges.push_back({{i, j}, arc(lon[i], to, 0), EdgeKind::kKeyLoop});
    g.edges.push_back({{i, j}, arc(lon[i], to, i % 2 == 0 ? 10 : -40), EdgeKind::kAssistant});
  }
  for (int n = 0; n < 4; ++n) g.rotation.push_back(*rotation_from_geometry(g, n, g.nodes[n].normalized(), 0.01));
  return g;
}

int degree(const RopeGraph& g, int knot) {
  int d = 0;
  for (const RopeEdge& e : g.edges) d += (e.ends[0] == knot) + (e.ends[1] == knot);
  return d;
}

// Every rope starts and ends at its knots, every knot has four, and each half-edge is in the
// rotation once.
void expect_a_sound_net(const RopeGraph& g) {
  for (int k = 0; k < g.num_nodes(); ++k) EXPECT_EQ(degree(g, k), 4);
  for (const RopeEdge& e : g.edges) {
    EXPECT_LT((e.polyline.front() - g.nodes[e.ends[0]]).norm(), 1e-12);
    EXPECT_LT((e.polyline.back() - g.nodes[e.ends[1]]).norm(), 1e-12);
  }
  int seen = 0;
  for (const auto& rot : g.rotation)
    for (const HalfEdgeRef& h : rot) seen += g.edges[h.edge].ends[h.end] >= 0;
  EXPECT_EQ(seen, 2 * g.num_edges());
}

TEST(Digons, RopesFallingTogetherOnABareSphereMergeTheirKnots) {
  const TriMesh sphere = make_shape("sphere");
  const TriMesh mesh = to_unit_frame(sphere, frame_of_box(bounding_box(sphere)));
  const SurfaceDistance distance(mesh);
  RopeGraph g = weave();
  ASSERT_EQ(g.num_nodes() - g.num_edges() + rotation_faces(g), 2);
  ShortenOptions opt;
  opt.clearance = 0.005;
  opt.spacing = 0.02;
  // Nothing holds the ropes apart on a bare sphere: every face is a digon whose two ropes
  // shorten to the same arc, until two knots joined by four ropes are left (two great circles).
  const int merged = contract_empty_digons(g, distance, opt, 0.03);
  EXPECT_EQ(merged, 2);
  ASSERT_EQ(g.num_nodes(), 2);
  EXPECT_EQ(g.num_edges(), 4);
  EXPECT_EQ(g.num_nodes() - g.num_edges() + rotation_faces(g), 2);  // still the sphere
  expect_a_sound_net(g);
}


// A point of the torus with tube centre radius R and tube radius r: θ round the axis, φ round
// the tube from its outer equator (φ = 0; π is the inner equator, by the hole).
Vec3 on_torus(double R, double r, double theta, double phi) {
  return {(R + r * std::cos(phi)) * std::cos(theta), (R + r * std::cos(phi)) * std::sin(theta), r * std::sin(phi)};
}

Polyline torus_path(double R, double r, double theta0, double theta1, double phi0, double phi1) {
  Polyline line;
  for (int i = 0; i <= 80; ++i) {
    const double t = i / 80.0;
    line.push_back(on_torus(R, r, theta0 + t * (theta1 - theta0), phi0 + t * (phi1 - phi0)));
  }
  return line;
}

TEST(Digons, ALoopRoundTheInsideOfATorusHoleIsDropped) {
  const TriMesh torus = make_shape("torus");
  const TriMesh mesh = to_unit_frame(torus, frame_of_box(bounding_box(torus)));
  double inner = INFINITY, outer = 0, top = 0;
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    const Vec3 v = mesh.vertex(i);
    const double rho = std::hypot(v.x(), v.y());
    inner = std::min(inner, rho), outer = std::max(outer, rho), top = std::max(top, v.z());
  }
  ASSERT_NEAR(top, 0.5 * (outer - inner), 0.01);  // the axis is z
  const double R = 0.5 * (inner + outer), r = 0.5 * (outer - inner);
  const SurfaceDistance distance(mesh);
  // Knots where two meridians (θ = 0, π) cross the inner (0, 1) and outer (2, 3) equators; each
  // equator and each meridian is a loop cut by two knots into two ropes.
  RopeGraph g;
  for (double phi : {M_PI, 0.0})
    for (double theta : {0.0, M_PI}) g.nodes.push_back(on_torus(R, r, theta, phi));
  g.edges.push_back({{0, 1}, torus_path(R, r, 0, M_PI, M_PI, M_PI), EdgeKind::kKeyLoop});
  g.edges.push_back({{0, 1}, torus_path(R, r, 0, -M_PI, M_PI, M_PI), EdgeKind::kKeyLoop});
  g.edges.push_back({{2, 3}, torus_path(R, r, 0, M_PI, 0, 0), EdgeKind::kKeyLoop});
  g.edges.push_back({{2, 3}, torus_path(R, r, 0, -M_PI, 0, 0), EdgeKind::kKeyLoop});
  for (int side = 0; side < 2; ++side) {
    const double theta = side * M_PI;
    g.edges.push_back({{side, 2 + side}, torus_path(R, r, theta, theta, M_PI, 0), EdgeKind::kAssistant});
    g.edges.push_back({{side, 2 + side}, torus_path(R, r, theta, theta, M_PI, 2 * M_PI), EdgeKind::kAssistant});
  }
  for (int n = 0; n < 4; ++n) {
    const Vec3 p = g.nodes[n], centre = R * Vec3(p.x(), p.y(), 0).normalized();
    g.rotation.push_back(*rotation_from_geometry(g, n, (p - centre).normalized(), 0.01));
  }
  ASSERT_EQ(g.num_nodes() - g.num_edges() + rotation_faces(g), 0);
  ShortenOptions opt;
  opt.clearance = 0.005;
  opt.spacing = 0.02;
  // Shortened, both ropes of the inner equator become the chord across the hole: nothing holds
  // that loop. The outer equator's and the meridians' ropes stay apart, round the tube.
  const int dropped = drop_loops_falling_together(g, distance, opt, 0.03);
  EXPECT_EQ(dropped, 1);
  ASSERT_EQ(g.num_nodes(), 2);
  ASSERT_EQ(g.num_edges(), 4);
  for (const Vec3& knot : g.nodes) EXPECT_GT(knot.norm(), R);  // the outer equator's knots are left
  EXPECT_EQ(connected_components(g), 1);
  EXPECT_EQ(g.num_nodes() - g.num_edges() + rotation_faces(g), 0);  // still the torus
  expect_a_sound_net(g);
  int meridians = 0;
  for (const RopeEdge& e : g.edges)
    if (e.ends[0] == e.ends[1]) {  // a meridian, whole again, through where its inner knot was
      ++meridians;
      EXPECT_NEAR(polyline_length(e.polyline), 2 * M_PI * r, 0.01);
    }
  EXPECT_EQ(meridians, 2);
}

}  // namespace
}  // namespace ropenet
