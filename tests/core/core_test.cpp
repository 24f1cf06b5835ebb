// Core types: RNG determinism, mass properties, adjacency, polylines, rope graphs.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "report/great_circles.h"
#include "ropenet/core/frame.h"
#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/mesh.h"
#include "ropenet/core/polyline.h"
#include "ropenet/core/rng.h"
#include "ropenet/core/rope_graph.h"
#include "ropenet/intake/shapes.h"

namespace ropenet {
namespace {

TEST(Rng, SameSeedSameStreamAndKnownFirstValue) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
  }
  EXPECT_NE(Rng(42).next_u64(), c.next_u64());
  // Pinned so that a change of generator (and so of every seeded result) is noticed.
  Rng one(1);
  EXPECT_EQ(one.next_u64(), 12966619160104079557ull);
  EXPECT_DOUBLE_EQ(one.uniform(), 0.52043661993885693);
}

TEST(Rng, UniformAndBelowStayInRange) {
  Rng rng(3);
  double sum = 0;
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 20000; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    const auto k = rng.below(7);
    ASSERT_LT(k, 7u);
    seen.insert(k);
  }
  EXPECT_NEAR(sum / 20000, 0.5, 0.01);
  EXPECT_EQ(seen.size(), 7u);
}

TEST(Mesh, MassPropertiesOfAUnitCube) {
  const TriMesh cube = make_shape("cube");
  const MassProperties mp = mass_properties(cube);
  EXPECT_NEAR(mp.volume, 1.0, 1e-9);
  EXPECT_TRUE(mp.centroid.isApprox(bounding_box(cube).center(), 1e-9));
  TriMesh flipped = cube;
  for (int f = 0; f < flipped.num_faces(); ++f) std::swap(flipped.F(f, 1), flipped.F(f, 2));
  EXPECT_NEAR(mass_properties(flipped).volume, -1.0, 1e-9);
}

TEST(Mesh, AdjacencyOfAClosedSurface) {
  const TriMesh torus = make_shape("torus");
  const MeshAdjacency adj(torus);
  EXPECT_TRUE(adj.closed());
  for (int h = 0; h < 3 * torus.num_faces(); ++h) {
    const int o = adj.opposite(h);
    ASSERT_GE(o, 0);
    EXPECT_EQ(adj.opposite(o), h);
  }
  TriMesh open = torus;
  open.F.conservativeResize(open.num_faces() - 1, 3);
  EXPECT_EQ(MeshAdjacency(open).boundary_halfedge_count(), 3);
  TriMesh twisted = torus;
  std::swap(twisted.F(0, 1), twisted.F(0, 2));
  EXPECT_THROW(MeshAdjacency{twisted}, std::invalid_argument);
}

TEST(Frame, RoundTripAndUnitBox) {
  Box3 box;
  box.extend(Vec3(-3, 10, 2));
  box.extend(Vec3(5, 12, 3));
  const Frame f = frame_of_box(box);
  EXPECT_DOUBLE_EQ(f.scale, 1.0 / 8);
  const Vec3 p(1.25, -7.5, 1e3);
  EXPECT_TRUE(f.to_model(f.to_unit(p)).isApprox(p, 1e-15));
  EXPECT_TRUE(f.to_unit(Vec3(5, 12, 3)).isApprox(Vec3(0.5, 0.125, 0.0625)));
}

TEST(Polyline, LengthDensifyDistance) {
  const Polyline line = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 2, 0)};
  EXPECT_DOUBLE_EQ(polyline_length(line), 3.0);
  const Polyline dense = densify(line, 0.1);
  EXPECT_NEAR(polyline_length(dense), 3.0, 1e-12);
  for (size_t i = 1; i < dense.size(); ++i) EXPECT_LE((dense[i] - dense[i - 1]).norm(), 0.1 + 1e-12);
  EXPECT_NEAR(squared_distance_to_polyline(Vec3(0.5, 1, 0), line), 0.25, 1e-12);
  EXPECT_TRUE(point_at_arc_length(line, 2.0).isApprox(Vec3(1, 1, 0)));
}

TEST(RopeGraph, ComponentsAndIncidence) {
  RopeGraph g;
  g.nodes = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(5, 0, 0)};
  g.edges.push_back({{0, 1}, {Vec3(0, 0, 0), Vec3(1, 0, 0)}, EdgeKind::kAssistant});
  g.edges.push_back({{2, 2}, {Vec3(5, 0, 0), Vec3(5, 1, 0), Vec3(5, 0, 0)}, EdgeKind::kKeyLoop});
  EXPECT_EQ(connected_components(g), 2);
  const auto inc = incident_halfedges(g);
  EXPECT_EQ(inc[0].size(), 1u);
  EXPECT_EQ(inc[2].size(), 2u);  // a loop counts twice
  EXPECT_EQ(std::string(edge_kind_name(EdgeKind::kKeyLoop)), "key_loop");
  EXPECT_EQ(parse_edge_kind("ending"), EdgeKind::kEnding);
  EXPECT_FALSE(parse_edge_kind("rope").has_value());
}

// Two great circles crossing at the poles: V − E + F = 2 − 4 + 4, the sphere's. Drawn with the
// two ropes at one pole swapped (a crossing there without a knot), the rotation describes a
// torus instead: two faces fewer.
TEST(RopeGraph, RotationFacesGiveTheEulerCharacteristic) {
  RopeGraph g = testing::great_circle_result().net.value();
  EXPECT_EQ(rotation_faces(g), 4);
  std::swap(g.rotation[0][1], g.rotation[0][3]);
  EXPECT_EQ(g.num_nodes() - g.num_edges() + rotation_faces(g), 0);
}

}  // namespace
}  // namespace ropenet
