// Soup cleaning, surface checks and repair: good surfaces are kept, inward or inconsistent
// ones reoriented, everything else wrapped into a closed envelope that contains the input.
#include <gtest/gtest.h>

#include "ropenet/core/aabb_tree.h"
#include "ropenet/intake/repair.h"
#include "ropenet/intake/shapes.h"
#include "support/test_support.h"

namespace ropenet {
namespace {

RawMesh raw_of(const TriMesh& mesh) {
  RawMesh raw;
  raw.format = "test";
  for (int v = 0; v < mesh.num_vertices(); ++v) raw.points.push_back(mesh.vertex(v));
  for (int f = 0; f < mesh.num_faces(); ++f) raw.polygons.push_back({mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)});
  return raw;
}

void expect_closed_outward(const TriMesh& mesh) {
  const MeshAdjacency adj(mesh);
  EXPECT_TRUE(adj.closed());
  EXPECT_GT(mass_properties(mesh).volume, 0);
}

// Every input point lies inside the envelope (or within `slack` of it).
void expect_contains(const TriMesh& envelope, const std::vector<Vec3>& points, double slack) {
  const TriangleTree tree(envelope);
  int outside = 0;
  for (const Vec3& p : points)
    if (!tree.inside(p) && tree.distance(p) > slack) ++outside;
  EXPECT_EQ(outside, 0) << "input points outside the envelope";
}

TEST(Repair, TriangulatesANonConvexPolygon) {
  // An L-shaped hexagon: a fan from vertex 0 would leave the polygon.
  const std::vector<Vec3> pts = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  const auto tris = triangulate_polygon(pts, {0, 1, 2, 3, 4, 5});
  ASSERT_EQ(tris.size(), 4u);
  double area = 0;
  for (const auto& t : tris) {
    const Vec3 n = (pts[t[1]] - pts[t[0]]).cross(pts[t[2]] - pts[t[0]]);
    EXPECT_GT(n.z(), 0) << "triangle flipped";
    area += 0.5 * n.norm();
  }
  EXPECT_NEAR(area, 3.0, 1e-12);
}

TEST(Repair, CleanSoupWeldsAndDropsDegenerateFaces) {
  RawMesh raw;
  raw.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {5, 5, 5}};  // 3 = 1, 4 unused
  raw.polygons = {{0, 1, 2}, {0, 3, 1}};                                 // second: 1 repeated
  const CleanSoup soup = clean_soup(raw);
  EXPECT_EQ(soup.points.size(), 3u);
  EXPECT_EQ(soup.triangles.size(), 1u);
  EXPECT_EQ(soup.welded_vertices, 1);
  EXPECT_EQ(soup.dropped_faces, 1);
  EXPECT_EQ(soup.unreferenced_vertices, 1);
}

TEST(Repair, GoodClosedSurfaceIsKept) {
  const RepairResult r = repair_surface(raw_of(make_shape("torus")));
  EXPECT_EQ(r.repair, "none");
  EXPECT_TRUE(r.check.usable());
  expect_closed_outward(r.mesh);
}

TEST(Repair, InwardFacesAreFlipped) {
  TriMesh inward = make_shape("capsule");
  for (int f = 0; f < inward.num_faces(); ++f) std::swap(inward.F(f, 1), inward.F(f, 2));
  const RepairResult r = repair_surface(raw_of(inward));
  EXPECT_EQ(r.repair, "reoriented");
  expect_closed_outward(r.mesh);
}

TEST(Repair, InconsistentOrientationIsMadeConsistent) {
  TriMesh mixed = make_shape("sphere");
  for (int f = 0; f < mixed.num_faces(); f += 3) std::swap(mixed.F(f, 1), mixed.F(f, 2));
  const RepairResult r = repair_surface(raw_of(mixed));
  EXPECT_EQ(r.repair, "reoriented");
  EXPECT_EQ(r.mesh.num_faces(), mixed.num_faces());
  expect_closed_outward(r.mesh);
}

TEST(Repair, OpenSurfaceIsWrappedAndContained) {
  TriMesh open = make_shape("cube");
  open.F.conservativeResize(open.num_faces() - 200, 3);  // a hole in one side
  const RawMesh raw = raw_of(open);
  const RepairResult r = repair_surface(raw);
  EXPECT_EQ(r.repair, "wrapped");
  EXPECT_GT(r.check.boundary_edges, 0);
  ASSERT_FALSE(r.reasons.empty());
  EXPECT_NE(r.reasons[0].find("open"), std::string::npos);
  expect_closed_outward(r.mesh);
  expect_contains(r.mesh, r.soup.points, 1e-9);  // the points the faces still use
}

TEST(Repair, SelfIntersectingUnionIsWrapped) {
  // Two overlapping spheres as one soup: closed and manifold each, but two parts that cut.
  TriMesh a = make_shape("sphere"), b = a;
  for (int v = 0; v < b.num_vertices(); ++v) b.V(v, 0) += 0.4;
  RawMesh raw = raw_of(a);
  const int offset = static_cast<int>(raw.points.size());
  for (int v = 0; v < b.num_vertices(); ++v) raw.points.push_back(b.vertex(v));
  for (int f = 0; f < b.num_faces(); ++f)
    raw.polygons.push_back({b.F(f, 0) + offset, b.F(f, 1) + offset, b.F(f, 2) + offset});
  const RepairResult r = repair_surface(raw);
  EXPECT_EQ(r.repair, "wrapped");
  EXPECT_EQ(r.check.components, 2);
  expect_closed_outward(r.mesh);
  expect_contains(r.mesh, raw.points, 1e-9);
}

TEST(Repair, SelfIntersectionInOnePieceIsDetected) {
  // A torus whose tube is fatter than its radius passes through itself near the axis.
  TriMesh torus = make_shape("torus");
  const Vec3 c = bounding_box(torus).center();
  for (int v = 0; v < torus.num_vertices(); ++v) {
    Vec3 p = torus.vertex(v) - c;
    const Vec3 radial(p.x(), p.y(), 0);
    const Vec3 ring = radial.normalized() * 0.35;
    torus.V.row(v) = (c + ring + (p - ring) * 3.0).transpose();  // tube radius 0.45 > 0.35
  }
  const RepairResult r = repair_surface(raw_of(torus));
  EXPECT_TRUE(r.check.self_intersecting);
  EXPECT_EQ(r.repair, "wrapped");
  expect_closed_outward(r.mesh);
}

TEST(Repair, EnvelopeOptionForcesTheWrap) {
  RepairOptions opt;
  opt.forced_alpha_unit = 0.05;
  const RawMesh raw = raw_of(make_shape("mug"));
  const RepairResult r = repair_surface(raw, opt);
  EXPECT_EQ(r.repair, "wrapped");
  Box3 box;
  for (const Vec3& p : raw.points) box.extend(p);
  EXPECT_NEAR(r.alpha, 0.05 * box.extent().maxCoeff(), 1e-12);  // alpha in the unit frame
  EXPECT_EQ(r.reasons.front(), "--envelope given");
  expect_closed_outward(r.mesh);
  expect_contains(r.mesh, raw.points, 1e-9);
}

}  // namespace
}  // namespace ropenet
