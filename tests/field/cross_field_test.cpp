// The cross field: aligned with the key loops, smooth (far below a random field's energy),
// singularities that obey Poincaré–Hopf, geodesic distances from the loops.
#include <gtest/gtest.h>

#include <cmath>

#include "ropenet/core/rng.h"
#include "ropenet/field/cross_field.h"
#include "ropenet/field/geodesic_distance.h"
#include "ropenet/intake/shapes.h"
#include "ropenet/loops/key_loop.h"
#include "ropenet/pipeline.h"

namespace ropenet {
namespace {

struct FieldCase {
  TriMesh mesh;
  KeyLoopsResult loops;
  CrossField field;
};

FieldCase setup(const std::string& shape) {
  FieldCase s;
  s.mesh = compute_intake(load_input("shape:" + shape)).surface;
  s.loops = compute_key_loops(s.mesh);
  s.field = compute_cross_field(s.mesh, s.loops.loops);
  return s;
}

int genus(const TriMesh& m) { return (2 - (m.num_vertices() - m.num_faces() / 2)) / 2; }

TEST(CrossField, FarSmootherThanARandomField) {
  for (const char* shape : {"sphere", "torus", "watering_can"}) {
    const FieldCase s = setup(shape);
    Rng rng(5);
    std::vector<Vec3> random(s.mesh.num_faces());
    for (int f = 0; f < s.mesh.num_faces(); ++f) {
      const Vec3 n = face_normal(s.mesh, f), r(rng.normal(), rng.normal(), rng.normal());
      random[f] = (r - r.dot(n) * n).normalized();
    }
    const double random_energy = cross_field_energy(s.mesh, random);
    EXPECT_NEAR(random_energy, 2.0, 0.1) << shape;  // E|z − ρz'|² = 2 for independent unit z
    EXPECT_LT(s.field.energy, 0.05 * random_energy) << shape;
    EXPECT_NEAR(s.field.energy, cross_field_energy(s.mesh, s.field.direction), 1e-12);
  }
}

TEST(CrossField, IndicesSumToTheEulerCharacteristic) {
  for (const char* shape : {"sphere", "torus", "mug", "table"}) {
    const FieldCase s = setup(shape);
    double sum = 0;
    for (const Singularity& sg : s.field.singularities) {
      sum += sg.index;
      EXPECT_NE(sg.index, 0.0);
      EXPECT_DOUBLE_EQ(4 * sg.index, std::round(4 * sg.index));  // multiples of 1/4
    }
    EXPECT_NEAR(sum, 2 - 2 * genus(s.mesh), 1e-9) << shape;
  }
}

TEST(CrossField, SphereWithThreeGreatCirclesHasEightSingularities) {
  // Three mutually perpendicular great circles cut the sphere into 8 triangles with right
  // angles: each needs one +1/4 singularity, nothing else.
  const FieldCase s = setup("sphere");
  ASSERT_EQ(s.loops.loops.size(), 3u);
  EXPECT_EQ(s.field.singularities.size(), 8u);
  for (const Singularity& sg : s.field.singularities) EXPECT_DOUBLE_EQ(sg.index, 0.25);
}

TEST(CrossField, LoopTangentIsAFieldDirectionOnLoopFaces) {
  const FieldCase s = setup("capsule");
  int checked = 0;
  for (const KeyLoop& l : s.loops.loops) {
    const auto tangents = smoothed_tangents(l.curve, 2.5 * mean_edge_length(s.mesh));
    for (int i = 0; i < l.curve.num_segments(); ++i) {
      const int f = l.curve.faces[i];
      if (!s.field.constrained[f]) continue;
      const Vec3 t = tangents[i].normalized();
      const Vec3 d = s.field.closest_direction(f, t);
      EXPECT_GT(std::abs(d.dot(t)), 0.99);  // within 8°: the loop's tangent is a cross arm
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

// A model in several parts: a box no key loop reaches has a flat cross-field connection (its
// corners turn a cross by quarter turns), so its part of the system is singular. The field
// is still made, unit and in-plane on every face, and the looped part keeps its alignment.
TEST(CrossField, APartNoLoopReachesStillGetsAField) {
  const TriMesh box = make_shape("cube");
  TriMesh two;
  two.V.resize(2 * box.num_vertices(), 3);
  two.F.resize(2 * box.num_faces(), 3);
  for (int part = 0; part < 2; ++part) {
    for (int v = 0; v < box.num_vertices(); ++v)
      two.V.row(part * box.num_vertices() + v) = box.V.row(v) + Eigen::RowVector3d(part * 10.0, 0, 0);
    for (int f = 0; f < box.num_faces(); ++f)
      two.F.row(part * box.num_faces() + f) = box.F.row(f).array() + part * box.num_vertices();
  }
  const MeshAdjacency adj(two);
  const Vec3 centre = 0.5 * (box.V.colwise().minCoeff() + box.V.colwise().maxCoeff()).transpose();
  std::vector<KeyLoop> loops;
  for (SurfaceCurve& c : plane_sections(two, adj, Vec3::UnitZ(), centre.z()))
    if (c.polyline().front().x() < 5) loops.push_back(make_key_loop(two, adj, std::move(c), LoopSource::kFallback));
  ASSERT_EQ(loops.size(), 1u);
  const CrossField field = compute_cross_field(two, loops);
  ASSERT_EQ(field.direction.size(), static_cast<size_t>(two.num_faces()));
  for (int f = 0; f < two.num_faces(); ++f) {
    EXPECT_NEAR(field.direction[f].norm(), 1, 1e-9) << f;
    EXPECT_NEAR(field.direction[f].dot(face_normal(two, f)), 0, 1e-9) << f;
  }
}

TEST(GeodesicDistance, FromTheEquatorOfASphere) {
  const TriMesh sphere = compute_intake(load_input("shape:sphere")).surface;
  const MeshAdjacency adj(sphere);
  const auto equator = plane_sections(sphere, adj, Vec3::UnitZ(), 0.0);
  ASSERT_EQ(equator.size(), 1u);
  const GeodesicDistance d = geodesic_distance_from_curves(sphere, {&equator[0]});
  for (int v = 0; v < sphere.num_vertices(); v += 37) {
    const Vec3 p = sphere.vertex(v);
    const double exact = 0.5 * std::asin(std::clamp(std::abs(p.z()) / p.norm(), 0.0, 1.0));
    // Sources are the corners of the faces the equator crosses (up to an edge, 0.012, off it)
    // and the heat method smooths (Crane et al. 2013): a few edges short near the equator, a
    // few percent short far from it.
    EXPECT_NEAR(d.vertex[v], exact, 0.04 + 0.06 * exact) << p.transpose();
  }
}

}  // namespace
}  // namespace ropenet
