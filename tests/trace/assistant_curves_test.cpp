// Assistant curves: they follow the field from loop to loop, stay exactly on the surface,
// pass through vertices and along edges, and do not depend on the thread count.
#include <gtest/gtest.h>

#include <cmath>

#include "ropenet/core/aabb_tree.h"
#include "ropenet/intake/shapes.h"
#include "ropenet/pipeline.h"
#include "ropenet/trace/assistant_curves.h"

namespace ropenet {
namespace {

KeyLoop section_loop(const TriMesh& mesh, const Vec3& normal, double offset, int which = 0) {
  const MeshAdjacency adj(mesh);
  auto sections = plane_sections(mesh, adj, normal, offset);
  EXPECT_GT(static_cast<int>(sections.size()), which);
  KeyLoop loop;
  loop.source = LoopSource::kFallback;
  loop.length = sections[which].length();
  loop.curve = sections[which];
  return loop;
}

double azimuth(const Vec3& p) { return std::atan2(p.y(), p.x()); }

void expect_on_surface(const TriMesh& mesh, const SurfaceCurve& c) {
  ASSERT_EQ(c.faces.size() + 1, c.points.size());
  for (int s = 0; s < c.num_segments(); ++s)
    for (const Vec3& p : {c.points[s], c.points[s + 1]}) {
      const int f = c.faces[s];
      const Vec3 q = closest_point_on_triangle(p, mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2));
      ASSERT_LT((q - p).norm(), 1e-9) << "curve point off its face";
    }
}

TEST(AssistantCurves, OnACapsuleTheyRunAlongMeridiansFromLoopToLoop) {
  const TriMesh mesh = compute_intake(load_input("shape:capsule")).surface;
  // Two circles around the cylinder part: 0.2 above and below the middle (unit frame).
  const std::vector<KeyLoop> loops = {section_loop(mesh, Vec3::UnitZ(), 0.2),
                                      section_loop(mesh, Vec3::UnitZ(), -0.2)};
  const CrossField field = compute_cross_field(mesh, loops);
  const TraceResult tr = trace_assistant_curves(mesh, loops, field);
  int between = 0;
  for (const AssistantCurve& c : tr.curves) {
    expect_on_surface(mesh, c.curve);
    if (c.from.loop == c.to.loop) continue;  // over a cap and back
    ++between;
    EXPECT_NEAR(c.length, 0.4, 0.01);  // straight down the cylinder
    const double a0 = azimuth(c.curve.points.front());
    for (const Vec3& p : c.curve.points)
      EXPECT_LT(std::abs(std::remainder(azimuth(p) - a0, 2 * M_PI)), 0.03) << "off the meridian";
    // It leaves the upper loop downwards (the side facing the other loop) and arrives on the
    // lower loop from the side facing the upper one.
    EXPECT_NE(c.from.side, 0);
    EXPECT_NE(c.to.side, 0);
  }
  const int seeds0 = static_cast<int>(tr.seed_arcs[0].size()), seeds1 = static_cast<int>(tr.seed_arcs[1].size());
  EXPECT_GE(between, (seeds0 + seeds1) * 9 / 10) << "nearly every seed reaches the other loop";
}

TEST(AssistantCurves, EveryKeptCurveEndsOnAKeyLoop) {
  for (const char* shape : {"torus", "dumbbell", "watering_can"}) {
    const TriMesh mesh = compute_intake(load_input(std::string("shape:") + shape)).surface;
    const KeyLoopsResult kl = compute_key_loops(mesh);
    const CrossField field = compute_cross_field(mesh, kl.loops);
    const TraceResult tr = trace_assistant_curves(mesh, kl.loops, field);
    ASSERT_GT(tr.curves.size(), 10u) << shape;
    EXPECT_EQ(tr.stats.kept, static_cast<int>(tr.curves.size()));
    EXPECT_EQ(tr.stats.traced, 2 * tr.stats.seeds);
    for (const AssistantCurve& c : tr.curves) {
      expect_on_surface(mesh, c.curve);
      const Polyline& start_loop = kl.loops[c.from.loop].curve.points;
      const Polyline& end_loop = kl.loops[c.to.loop].curve.points;
      EXPECT_LT(std::sqrt(squared_distance_to_polyline(c.curve.points.front(), start_loop)), 1e-9);
      EXPECT_LT(std::sqrt(squared_distance_to_polyline(c.curve.points.back(), end_loop)), 1e-9);
      EXPECT_LE(c.length, TraceOptions{}.max_length);
      EXPECT_NEAR(c.length, c.curve.length(), 1e-12);
    }
  }
}

TEST(AssistantCurves, TorusWithAMeridianAndTheOuterEquator) {
  const TriMesh mesh = compute_intake(load_input("shape:torus")).surface;
  const std::vector<KeyLoop> loops = {section_loop(mesh, Vec3::UnitX(), 0.0, 0),
                                      section_loop(mesh, Vec3::UnitZ(), 0.0, 0)};
  const MeshAdjacency adj(mesh);
  ASSERT_FALSE(curve_crossings(mesh, adj, loops[0].curve, loops[1].curve).empty());
  const CrossField field = compute_cross_field(mesh, loops);
  const TraceResult tr = trace_assistant_curves(mesh, loops, field);
  EXPECT_GE(tr.stats.kept, tr.stats.traced * 3 / 4);
  for (const AssistantCurve& c : tr.curves) expect_on_surface(mesh, c.curve);
}

TEST(AssistantCurves, SameCurvesWhateverTheThreadCount) {
  const TriMesh mesh = compute_intake(load_input("shape:table")).surface;
  const KeyLoopsResult kl = compute_key_loops(mesh);
  const CrossField field = compute_cross_field(mesh, kl.loops);
  TraceOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const TraceResult a = trace_assistant_curves(mesh, kl.loops, field, one);
  const TraceResult b = trace_assistant_curves(mesh, kl.loops, field, two);
  ASSERT_EQ(a.curves.size(), b.curves.size());
  for (size_t i = 0; i < a.curves.size(); ++i) EXPECT_EQ(a.curves[i].curve.points, b.curves[i].curve.points);
}

// A hand-made field on the built-in cube's exact grid, for walks through vertices and edges.
CrossField constant_field(const TriMesh& mesh, const Vec3& along) {
  CrossField f;
  for (int i = 0; i < mesh.num_faces(); ++i) {
    const Vec3 n = face_normal(mesh, i);
    Vec3 d = along - along.dot(n) * n;
    if (d.norm() < 1e-9) d = n.unitOrthogonal();
    f.direction.push_back(d.normalized());
    f.normal.push_back(n);
  }
  f.constrained.assign(mesh.num_faces(), 0);
  f.distance.assign(mesh.num_faces(), 0);
  return f;
}

// The face on the top of the cube that has `corner` as a vertex and that the direction enters.
int top_face_at(const TriMesh& mesh, const Vec3& corner, const Vec3& dir) {
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (face_normal(mesh, f).z() < 0.99) continue;
    for (int k = 0; k < 3; ++k)
      if ((mesh.corner(f, k) - corner).norm() < 1e-12) {
        const Vec3 c = (mesh.corner(f, 0) + mesh.corner(f, 1) + mesh.corner(f, 2)) / 3.0;
        const Vec3 to = (c - corner).normalized();
        const Vec3 u = mesh.corner(f, (k + 1) % 3) - corner, w = mesh.corner(f, (k + 2) % 3) - corner;
        // dir lies within the corner's wedge.
        if (u.cross(dir).z() >= -1e-12 && dir.cross(w).z() >= -1e-12 && to.dot(dir) > 0) return f;
      }
  }
  return -1;
}

TEST(AssistantCurves, WalksAlongAnEdgeAndThroughVertices) {
  const TriMesh cube = make_shape("cube");  // exact 20×20 grid on each side
  const Box3 box = bounding_box(cube);
  const double spacing = box.extent().x() / 20;
  // Stop at the section half-way between grid lines 10 and 11 (all around the cube); start at
  // a grid vertex so that every path stays on the flat top until it stops.
  const double stop_x = box.min.x() + 10.5 * spacing;
  const std::vector<KeyLoop> stop = {section_loop(cube, Vec3::UnitX(), stop_x)};
  const Vec3 start(box.min.x() + 3 * spacing, box.min.y() + 10 * spacing, box.max.z());
  for (const Vec3 dir : {Vec3(1, 0, 0), Vec3(1, 1, 0).normalized(), Vec3(1, -1, 0).normalized()}) {
    const CrossField field = constant_field(cube, dir);
    const int face = top_face_at(cube, start, dir);
    ASSERT_GE(face, 0);
    const Streamline s = trace_streamline(cube, stop, field, face, start, dir);
    ASSERT_EQ(s.outcome, "loop") << dir.transpose();
    expect_on_surface(cube, s.curve);
    // Straight along dir on the flat top: no point strays from the line.
    int at_vertices = 0;
    for (const Vec3& p : s.curve.points) {
      const Vec3 off = (p - start) - (p - start).dot(dir) * dir;
      EXPECT_LT(off.norm(), 1e-12);
      const double gx = (p.x() - box.min.x()) / spacing, gy = (p.y() - box.min.y()) / spacing;
      at_vertices += std::abs(gx - std::round(gx)) < 1e-9 && std::abs(gy - std::round(gy)) < 1e-9;
    }
    EXPECT_NEAR(s.curve.points.back().x(), stop_x, 1e-12);
    // Along x it runs on grid edges (vertex after vertex); the two diagonals meet a vertex at
    // every cell corner they pass (one of them along the cells' diagonal edges).
    EXPECT_GE(at_vertices, 7) << dir.transpose();
  }
}

}  // namespace
}  // namespace ropenet
