// TriangleTree against brute force: closest points, winding numbers, segment hits.
#include <gtest/gtest.h>

#include <cmath>

#include "ropenet/core/aabb_tree.h"
#include "ropenet/core/rng.h"
#include "ropenet/intake/shapes.h"

namespace ropenet {
namespace {

double brute_winding(const TriMesh& m, const Vec3& p) {
  double sum = 0;
  for (int f = 0; f < m.num_faces(); ++f) sum += solid_angle(m.corner(f, 0), m.corner(f, 1), m.corner(f, 2), p);
  return sum / (4 * M_PI);
}

double brute_distance(const TriMesh& m, const Vec3& p) {
  double best = INFINITY;
  for (int f = 0; f < m.num_faces(); ++f)
    best = std::min(best, (closest_point_on_triangle(p, m.corner(f, 0), m.corner(f, 1), m.corner(f, 2)) - p).norm());
  return best;
}

TEST(TriangleTree, ClosestPointAndWindingMatchBruteForce) {
  for (const char* name : {"torus", "sphere", "cube"}) {
    const TriMesh mesh = make_shape(name);
    const TriangleTree tree(mesh);
    Rng rng(7);
    const Box3 box = bounding_box(mesh);
    for (int i = 0; i < 200; ++i) {
      Vec3 p;
      for (int k = 0; k < 3; ++k) p[k] = rng.uniform(box.min[k] - 0.3, box.max[k] + 0.3);
      EXPECT_NEAR(tree.distance(p), brute_distance(mesh, p), 1e-12) << name;
      EXPECT_NEAR(tree.winding_number(p), brute_winding(mesh, p), 1e-9) << name;
    }
  }
}

TEST(TriangleTree, WindingNumberIsOneInsideZeroOutside) {
  const TriMesh torus = make_shape("torus");  // centred on the z axis, R = 0.35, r = 0.15
  const TriangleTree tree(torus);
  const Vec3 c = bounding_box(torus).center();
  EXPECT_NEAR(tree.winding_number(c + Vec3(0.35, 0, 0)), 1.0, 1e-9);  // inside the tube
  EXPECT_NEAR(tree.winding_number(c), 0.0, 1e-9);                     // in the hole
  EXPECT_NEAR(tree.winding_number(c + Vec3(3, 2, 1)), 0.0, 1e-9);     // far away
}

TEST(TriangleTree, WindingNumberOfAnOpenPatchIsFractional) {
  TriMesh square;  // unit square at z = 0 seen from far above: a small solid angle
  square.V.resize(4, 3);
  square.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  square.F.resize(2, 3);
  square.F << 0, 1, 2, 0, 2, 3;
  const TriangleTree tree(square);
  const Vec3 p(0.5, 0.5, 1e-6);  // just above the centre: half of the sphere is covered
  EXPECT_NEAR(std::abs(tree.winding_number(p)), 0.5, 1e-4);
}

TEST(TriangleTree, SegmentIntersection) {
  const TriMesh sphere = make_shape("sphere");
  const TriangleTree tree(sphere);
  const Vec3 c = bounding_box(sphere).center();
  const auto hit = tree.first_intersection(c + Vec3(-2, 0, 0), c + Vec3(2, 0, 0));
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, (2 - 0.5) / 4, 2e-3);  // enters at x = −0.5
  EXPECT_FALSE(tree.first_intersection(c + Vec3(-2, 0.6, 0), c + Vec3(2, 0.6, 0)).has_value());
  EXPECT_FALSE(tree.first_intersection(c, c + Vec3(0.3, 0, 0)).has_value());  // stays inside
}

// Any-hit and first-hit agree on every segment, short and long, near the surface and across it.
TEST(TriangleTree, SegmentMeetsSurfaceExactlyWhereThereIsAFirstIntersection) {
  for (const char* name : {"torus", "cube", "mug"}) {
    const TriMesh mesh = make_shape(name);
    const TriangleTree tree(mesh);
    Rng rng(11);
    const Box3 box = bounding_box(mesh);
    int hits = 0;
    for (int i = 0; i < 2000; ++i) {
      Vec3 a, d;
      for (int k = 0; k < 3; ++k) a[k] = rng.uniform(box.min[k] - 0.1, box.max[k] + 0.1);
      for (int k = 0; k < 3; ++k) d[k] = rng.uniform(-1, 1);
      const Vec3 b = a + d * (i % 2 ? 0.05 : 1.0);
      const bool first = tree.first_intersection(a, b).has_value();
      EXPECT_EQ(tree.segment_meets_surface(a, b), first) << name << " " << i;
      hits += first;
    }
    EXPECT_GT(hits, 100) << name;  // both answers were asked for
  }
}

// The nearest point does not depend on what was asked before (the last face found only bounds
// the search): the same points asked in two orders, and after points far away, give the same
// face and point.
TEST(TriangleTree, ClosestPointDoesNotDependOnTheQueriesBefore) {
  const TriMesh mesh = make_shape("dumbbell");
  const TriangleTree tree(mesh);
  Rng rng(3);
  const Box3 box = bounding_box(mesh);
  std::vector<Vec3> points(500);
  for (Vec3& p : points)
    for (int k = 0; k < 3; ++k) p[k] = rng.uniform(box.min[k] - 0.2, box.max[k] + 0.2);
  std::vector<TriangleTree::Closest> forward;
  for (const Vec3& p : points) forward.push_back(tree.closest_point(p));
  for (int i = static_cast<int>(points.size()) - 1; i >= 0; --i) {
    tree.closest_point(box.max + Vec3(3, 3, 3));  // a face far from the next point
    const TriangleTree::Closest c = tree.closest_point(points[i]);
    EXPECT_EQ(c.face, forward[i].face);
    EXPECT_EQ(c.point, forward[i].point);
    EXPECT_EQ(c.squared_distance, forward[i].squared_distance);
  }
}

}  // namespace
}  // namespace ropenet
