// Empty digons (src/network/digons.cpp): two ropes between the same two knots that fall onto one
// another when shortened are merged into one knot, keeping the net 4-regular, connected and on
// the same surface.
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
  for (int k = 0; k < g.num_nodes(); ++k) EXPECT_EQ(degree(g, k), 4);
  EXPECT_EQ(g.num_nodes() - g.num_edges() + rotation_faces(g), 2);  // still the sphere
  for (const RopeEdge& e : g.edges) {
    EXPECT_LT((e.polyline.front() - g.nodes[e.ends[0]]).norm(), 1e-12);
    EXPECT_LT((e.polyline.back() - g.nodes[e.ends[1]]).norm(), 1e-12);
  }
  // Every half-edge appears once in the rotation.
  int seen = 0;
  for (const auto& r : g.rotation)
    for (const HalfEdgeRef& h : r) seen += g.edges[h.edge].ends[h.end] >= 0;
  EXPECT_EQ(seen, 8);
}

}  // namespace
}  // namespace ropenet
