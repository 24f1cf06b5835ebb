// Key loops: where the segmentation finds them (necks, legs), where the fallback must add them
// (primitives, handles), and the properties every loop has.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <mutex>

#include "intake/detail/shape_polygonise.h"
#include "intake/detail/shape_sdf.h"
#include "ropenet/core/aabb_tree.h"
#include "ropenet/loops/key_loops.h"
#include "ropenet/pipeline.h"

namespace ropenet {
namespace {

// Intake and key loops of a built-in shape, computed once per test program.
struct Case {
  IntakeResult intake;
  KeyLoopsResult loops;
};
const Case& loops_of(const std::string& shape) {
  static std::map<std::string, Case> cache;
  static std::mutex lock;
  std::lock_guard<std::mutex> guard(lock);
  auto it = cache.find(shape);
  if (it == cache.end()) {
    Case c;
    c.intake = compute_intake(load_input("shape:" + shape));
    c.loops = compute_key_loops(c.intake.surface);
    it = cache.emplace(shape, std::move(c)).first;
  }
  return it->second;
}

Vec3 centroid(const SurfaceCurve& c) {
  Vec3 sum = Vec3::Zero();
  for (size_t i = 0; i + 1 < c.points.size(); ++i) sum += c.points[i];
  return sum / double(c.points.size() - 1);
}

double max_distance_from_vertical_line(const SurfaceCurve& c, double x, double y) {
  double d = 0;
  for (const Vec3& p : c.points) d = std::max(d, std::hypot(p.x() - x, p.y() - y));
  return d;
}

class EveryShape : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryShape, LoopsAreClosedSimpleOnTheSurfaceAndLongEnough) {
  const Case& c = loops_of(GetParam());
  const TriMesh& mesh = c.intake.surface;
  const MeshAdjacency adj(mesh);
  const TriangleTree tree(mesh);
  ASSERT_FALSE(c.loops.loops.empty()) << GetParam() << ": every object gets loops";
  for (const KeyLoop& loop : c.loops.loops) {
    const SurfaceCurve& curve = loop.curve;
    EXPECT_TRUE(curve.closed);
    ASSERT_GE(curve.points.size(), 4u);
    EXPECT_EQ(curve.points.front(), curve.points.back());
    EXPECT_EQ(curve.faces.size() + 1, curve.points.size());
    EXPECT_GT(loop.length, 0.005);
    EXPECT_NEAR(loop.length, curve.length(), 1e-12);
    EXPECT_FALSE(curve_self_intersects(mesh, adj, curve)) << GetParam();
    for (int s = 0; s < curve.num_segments(); ++s) {
      const int f = curve.faces[s];
      for (const Vec3& p : {curve.points[s], curve.points[s + 1]}) {
        const Vec3 q = closest_point_on_triangle(p, mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2));
        ASSERT_LT((q - p).norm(), 1e-9) << "segment point off its face";
      }
    }
    EXPECT_FALSE(loop.left_faces.empty());
    EXPECT_FALSE(loop.right_faces.empty());
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, EveryShape,
                         ::testing::Values("sphere", "cube", "torus", "capsule", "dumbbell", "mug",
                                           "table", "watering_can"));

TEST(KeyLoops, DumbbellHasALoopAtEachNeck) {
  const Case& c = loops_of("dumbbell");
  // Balls of radius 0.25 m, 1.4 m overall: unit-frame ball radius 0.18; the bar is ~0.05 wide.
  const double ball = 0.25 / 1.4;
  bool upper = false, lower = false;
  for (const KeyLoop& l : c.loops.loops) {
    if (max_distance_from_vertical_line(l.curve, 0, 0) > 0.5 * ball) continue;  // not around the bar
    const double z = centroid(l.curve).z();
    upper |= z > 0.05;
    lower |= z < -0.05;
  }
  EXPECT_TRUE(upper && lower) << "a loop hugging the bar at both joints";
}

TEST(KeyLoops, TableHasALoopAtEachLeg) {
  const Case& c = loops_of("table");
  const TriMesh& mesh = c.intake.surface;
  const MeshAdjacency adj(mesh);
  // The legs are what a horizontal plane half-way up cuts: four small loops.
  const auto legs = plane_sections(mesh, adj, Vec3::UnitZ(), 0.0);
  ASSERT_EQ(legs.size(), 4u);
  for (const SurfaceCurve& leg : legs) {
    const Vec3 axis = centroid(leg);
    bool tied = false;
    for (const KeyLoop& l : c.loops.loops)
      tied |= max_distance_from_vertical_line(l.curve, axis.x(), axis.y()) < 0.1;
    EXPECT_TRUE(tied) << "leg at " << axis.transpose() << " has no loop";
  }
}

TEST(KeyLoops, MugHasALoopAroundTheHandle) {
  const Case& c = loops_of("mug");
  const TriMesh& mesh = c.intake.surface;
  // The handle is on +x, outside the body (radius 0.35 m): in the unit frame the body ends at
  // x = (0.35 − centre)·scale.
  const double body_edge = (0.35 - c.intake.frame.center.x()) * c.intake.frame.scale;
  bool around_handle = false;
  for (const KeyLoop& l : c.loops.loops) {
    bool on_handle = true;
    for (const Vec3& p : l.curve.points) on_handle &= p.x() > body_edge + 0.01;
    // Around the handle's tube: cutting along it leaves the mug in one piece.
    if (on_handle && pieces_after_cutting(mesh, {&l.curve}) == 1) around_handle = true;
  }
  EXPECT_TRUE(around_handle);
}

TEST(KeyLoops, PrimitivesGetCrossingFallbackLoops) {
  for (const char* shape : {"sphere", "cube", "capsule", "torus"}) {
    const Case& c = loops_of(shape);
    const TriMesh& mesh = c.intake.surface;
    const MeshAdjacency adj(mesh);
    EXPECT_GE(c.loops.count(LoopSource::kFallback), 2) << shape;
    bool crossing = false;
    for (size_t i = 0; i < c.loops.loops.size(); ++i)
      for (size_t j = i + 1; j < c.loops.loops.size(); ++j)
        crossing |= c.loops.loops[i].source == LoopSource::kFallback &&
                    c.loops.loops[j].source == LoopSource::kFallback &&
                    !curve_crossings(mesh, adj, c.loops.loops[i].curve, c.loops.loops[j].curve).empty();
    EXPECT_TRUE(crossing) << shape;
    EXPECT_FALSE(c.loops.notes.empty()) << shape << ": the fallback says why";
  }
}

TEST(KeyLoops, TorusLoopsCutAwayItsHandle) {
  const Case& c = loops_of("torus");
  std::vector<const SurfaceCurve*> curves;
  for (const KeyLoop& l : c.loops.loops) curves.push_back(&l.curve);
  // Cut along every loop, each piece is a disk: at least 4 pieces on a torus net.
  EXPECT_GE(pieces_after_cutting(c.intake.surface, curves), 4);
}

TEST(KeyLoops, SameInputSameLoopsWhateverTheThreads) {
  const IntakeResult& in = loops_of("watering_can").intake;
  KeyLoopsOptions one, two;
  one.sdf.threads = 1;
  two.sdf.threads = 2;
  const KeyLoopsResult a = compute_key_loops(in.surface, one), b = compute_key_loops(in.surface, two);
  ASSERT_EQ(a.loops.size(), b.loops.size());
  for (size_t i = 0; i < a.loops.size(); ++i) {
    EXPECT_EQ(a.loops[i].curve.points, b.loops[i].curve.points);
    EXPECT_EQ(a.loops[i].source, b.loops[i].source);
  }
  EXPECT_EQ(a.sdf.raw, b.sdf.raw);
}

TEST(KeyLoops, SdfIsReusedWhenOnlyTheClusteringChanges) {
  const Case& c = loops_of("dumbbell");
  const KeyLoopsResult again = key_loops_from_sdf(c.intake.surface, c.loops.sdf);
  ASSERT_EQ(again.loops.size(), c.loops.loops.size());
  for (size_t i = 0; i < again.loops.size(); ++i)
    EXPECT_EQ(again.loops[i].curve.points, c.loops.loops[i].curve.points);
  KeyLoopsOptions coarse;
  coarse.segmentation.clusters = 2;
  const KeyLoopsResult two = key_loops_from_sdf(c.intake.surface, c.loops.sdf, coarse);
  EXPECT_LE(two.segment_count, c.loops.segment_count);
}

TEST(SdfSegmentation, EmbreeAndCgalRaysGiveTheSameValues) {
  const TriMesh& mesh = loops_of("table").intake.surface;
  SdfOptions embree, cgal;
  embree.backend = SdfRayBackend::kEmbree;
  cgal.backend = SdfRayBackend::kCgal;
  const SdfResult a = compute_sdf(mesh, embree), b = compute_sdf(mesh, cgal);
  std::vector<double> rel;
  for (size_t f = 0; f < a.raw.size(); ++f) rel.push_back(std::abs(a.raw[f] - b.raw[f]) / b.raw[f]);
  std::sort(rel.begin(), rel.end());
  EXPECT_LT(rel[rel.size() / 2], 1e-6);          // median: float vs double rounding
  EXPECT_LT(rel[rel.size() * 999 / 1000], 1e-3);  // a few rays hit exactly an edge
}

TEST(SdfSegmentation, ThinPartsHaveSmallerDiameterThanThickOnes) {
  const Case& c = loops_of("dumbbell");
  const TriMesh& mesh = c.intake.surface;
  double bar = 0, ball = 0;
  int nb = 0, nl = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double z = std::abs((mesh.corner(f, 0) + mesh.corner(f, 1) + mesh.corner(f, 2)).z() / 3);
    if (z < 0.05) bar += c.loops.sdf.raw[f], ++nb;
    if (z > 0.3) ball += c.loops.sdf.raw[f], ++nl;
  }
  ASSERT_GT(nb, 0);
  ASSERT_GT(nl, 0);
  // The bar is 0.14 m thick, the balls 0.5 m: in the unit frame 0.1 and 0.36. A cone of rays
  // through a ball measures about 0.6 of its diameter, through a bar about its diameter.
  EXPECT_NEAR(bar / nb, 0.14 / 1.4, 0.02);
  EXPECT_GT(ball / nl, 2.0 * bar / nb);
}

TEST(PlaneSections, OrientedAndCutting) {
  const TriMesh& sphere = loops_of("sphere").intake.surface;
  const MeshAdjacency adj(sphere);
  const auto sections = plane_sections(sphere, adj, Vec3::UnitZ(), 0.1);
  ASSERT_EQ(sections.size(), 1u);
  const SurfaceCurve& c = sections[0];
  for (int s = 0; s < c.num_segments(); ++s) {
    const Vec3 left = face_normal(sphere, c.faces[s]).cross(c.points[s + 1] - c.points[s]);
    EXPECT_GT(left.z(), 0) << "the side z > 0.1 is on the left";
  }
  const double r = std::sqrt(0.25 - 0.01);
  EXPECT_NEAR(c.length(), 2 * M_PI * r, 0.01);
  EXPECT_EQ(pieces_after_cutting(sphere, {&c}), 2);
  const TriMesh& torus = loops_of("torus").intake.surface;
  const MeshAdjacency tadj(torus);
  const auto meridians = plane_sections(torus, tadj, Vec3::UnitX(), 0.0);
  ASSERT_EQ(meridians.size(), 2u);
  EXPECT_EQ(pieces_after_cutting(torus, {&meridians[0]}), 1);  // around the tube: not separating
  EXPECT_EQ(pieces_after_cutting(torus, {&meridians[0], &meridians[1]}), 2);
}

// A square bar 0.2 wide and 1 long (along z), drilled through along x at four heights (holes of
// radius 0.05): a perforated part.
TriMesh drilled_bar() {
  const auto field = [](const Vec3& p) {
    double d = intake_detail::sd_rounded_box(p, Vec3::Zero(), Vec3(0.1, 0.1, 0.5), 0.005);
    for (double z : {-0.3, -0.1, 0.1, 0.3}) d = std::max(d, 0.05 - std::hypot(p.y(), p.z() - z));
    return d;
  };
  return intake_detail::polygonise_field(field, Box3{Vec3(-0.12, -0.12, -0.52), Vec3(0.12, 0.12, 0.52)}, 0.012);
}

// The fallback's loops round the whole bar (sections across it, all points at one height, as
// long as its outline).
int loops_across(const std::vector<KeyLoop>& loops) {
  int n = 0;
  for (const KeyLoop& l : loops) {
    double low = 1e9, high = -1e9;
    for (const Vec3& p : l.curve.points) {
      low = std::min(low, p.z());
      high = std::max(high, p.z());
    }
    n += high - low < 0.02 && l.length > 0.7;
  }
  return n;
}

TEST(KeyLoops, APerforatedBarHasNoWaistAtItsHolesAndNoLoopRoundAHoleWall) {
  const TriMesh mesh = drilled_bar();
  // The girth (a rope round the whole section) is the same all along the bar: no waist, one
  // section across it, through the centroid. The sections' total length would show a waist
  // between every two holes (each hole adds its wall to the sections through it).
  KeyLoopsOptions o;
  const KeyLoopsResult plain = fallback_key_loops(mesh, o);
  EXPECT_EQ(loops_across(plain.loops), 1);
  // Sections along the bar pass through the holes: each hole's wall is a loop 2π × 0.05 long,
  // round which no knot could sit. With room for two knots of size 0.1 asked (0.4 of rope),
  // none is made; the bar's outline is.
  double shortest = 1e9;
  for (const KeyLoop& l : plain.loops) shortest = std::min(shortest, l.length);
  EXPECT_LT(shortest, 0.4);
  o.knot_size = 0.1;
  const KeyLoopsResult roomy = fallback_key_loops(mesh, o);
  ASSERT_FALSE(roomy.loops.empty());
  for (const KeyLoop& l : roomy.loops) EXPECT_GE(l.length, kLoopKnotRoom * o.knot_size);
}

}  // namespace
}  // namespace ropenet
