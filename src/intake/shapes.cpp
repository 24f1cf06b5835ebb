// Built-in objects made in code: analytic primitives, surfaces of revolution, and SDF-modelled
// objects with branches and handles, polygonised by marching tetrahedra.
#include "ropenet/intake/shapes.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "intake/detail/shape_polygonise.h"
#include "intake/detail/shape_revolve.h"
#include "intake/detail/shape_sdf.h"

// Conventions for every object: metres, +z up, resting on z = 0, with the main body centred on
// the z axis.

namespace ropenet {
namespace {

using intake_detail::kPi;
using intake_detail::Vec2;
using Face = std::array<int, 3>;

TriMesh to_mesh(const std::vector<Vec3>& points, const std::vector<Face>& faces) {
  TriMesh mesh;
  mesh.V.resize(static_cast<int>(points.size()), 3);
  for (std::size_t v = 0; v < points.size(); ++v) mesh.V.row(v) = points[v].transpose();
  mesh.F.resize(static_cast<int>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int c = 0; c < 3; ++c) mesh.F(f, c) = faces[f][c];
  return mesh;
}

// --- sphere ---------------------------------------------------------------------------------

/// Regular icosahedron with vertices (0, ±1, ±φ) and their cyclic permutations. Its faces are the
/// vertex triples at mutual distance 2 (the edge length), turned to face away from the centre.
void icosahedron(std::vector<Vec3>& points, std::vector<Face>& faces) {
  const double phi = 0.5 * (1 + std::sqrt(5.0));
  for (int axis = 0; axis < 3; ++axis)
    for (double s1 : {-1.0, 1.0})
      for (double s2 : {-1.0, 1.0}) {
        Vec3 p = Vec3::Zero();
        p[(axis + 1) % 3] = s1;
        p[(axis + 2) % 3] = s2 * phi;
        points.push_back(p);
      }
  auto is_edge = [&](int a, int b) { return std::abs((points[a] - points[b]).norm() - 2) < 1e-9; };
  const int n = static_cast<int>(points.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int c = b + 1; c < n; ++c) {
        if (!is_edge(a, b) || !is_edge(b, c) || !is_edge(a, c)) continue;
        const Vec3 normal = (points[b] - points[a]).cross(points[c] - points[a]);
        if (normal.dot(points[a] + points[b] + points[c]) > 0)
          faces.push_back({a, b, c});
        else
          faces.push_back({a, c, b});
      }
}

/// Splits every triangle into four at its edge midpoints (shared through an ordered map, so the
/// vertex order is deterministic).
void subdivide(std::vector<Vec3>& points, std::vector<Face>& faces) {
  std::map<std::pair<int, int>, int> midpoint;
  auto mid = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto [it, added] = midpoint.try_emplace(key, static_cast<int>(points.size()));
    if (added) points.push_back(0.5 * (points[a] + points[b]));
    return it->second;
  };
  std::vector<Face> out;
  out.reserve(4 * faces.size());
  for (const Face& f : faces) {
    const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
    out.push_back({f[0], ab, ca});
    out.push_back({f[1], bc, ab});
    out.push_back({f[2], ca, bc});
    out.push_back({ab, bc, ca});
  }
  faces = std::move(out);
}

TriMesh make_sphere() {
  const double radius = 0.5;
  std::vector<Vec3> points;
  std::vector<Face> faces;
  icosahedron(points, faces);
  for (int level = 0; level < 4; ++level) subdivide(points, faces);  // 20·4⁴ = 5120 faces
  for (Vec3& p : points) p = radius * p.normalized() + Vec3(0, 0, radius);
  return to_mesh(points, faces);
}

// --- cube -----------------------------------------------------------------------------------

/// Unit cube [-0.5, 0.5]² × [0, 1]; each side an n×n grid of squares, each cut along the same
/// diagonal. Vertices live on the integer lattice 0..n, so edges and corners are shared exactly.
TriMesh make_cube() {
  const int n = 20;
  const int m = n + 1;
  std::vector<int> lattice_vertex(m * m * m, -1);
  std::vector<Vec3> points;
  std::vector<Face> faces;
  auto vertex = [&](const std::array<int, 3>& q) {
    int& id = lattice_vertex[q[0] + m * (q[1] + m * q[2])];
    if (id < 0) {
      id = static_cast<int>(points.size());
      points.emplace_back(double(q[0]) / n - 0.5, double(q[1]) / n - 0.5, double(q[2]) / n);
    }
    return id;
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      // (u, v, axis) is right-handed, so u × v is +axis; swap them on the low side.
      int u = (axis + 1) % 3, v = (axis + 2) % 3;
      if (side == 0) std::swap(u, v);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          auto corner = [&](int di, int dj) {
            std::array<int, 3> q{};
            q[axis] = side * n;
            q[u] = i + di;
            q[v] = j + dj;
            return vertex(q);
          };
          const int p00 = corner(0, 0), p10 = corner(1, 0), p11 = corner(1, 1), p01 = corner(0, 1);
          faces.push_back({p00, p10, p11});
          faces.push_back({p00, p11, p01});
        }
    }
  }
  return to_mesh(points, faces);
}

// --- torus ----------------------------------------------------------------------------------

/// Parametric grid; the tube is cut into fewer steps than the ring so the quads are about square.
TriMesh make_torus() {
  const double R = 0.35, r = 0.15;
  const int nu = 112, nv = 48;
  std::vector<Vec3> points;
  std::vector<Face> faces;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * kPi * i / nu, v = 2 * kPi * j / nv;
      const double rho = R + r * std::cos(v);
      points.emplace_back(rho * std::cos(u), rho * std::sin(u), r + r * std::sin(v));
    }
  auto id = [&](int i, int j) { return (i % nu) * nv + j % nv; };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      // d/du × d/dv points outwards.
      faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return to_mesh(points, faces);
}

// --- capsule and dumbbell (surfaces of revolution) ------------------------------------------

constexpr int kRevolveSegments = 64;

TriMesh make_capsule() {
  const double r = 0.2, straight = 0.6;
  intake_detail::ProfileBuilder profile(Vec2(0, 0), 0.015);
  profile.arc(Vec2(0, r), r, -0.5 * kPi, 0);
  profile.line_to(Vec2(r, r + straight));
  profile.arc(Vec2(0, r + straight), r, 0, 0.5 * kPi);
  return intake_detail::revolve_profile(profile.finish(), kRevolveSegments);
}

/// Profile: ball arc, concave fillet arc tangent to ball and bar, straight bar, and the mirror
/// image. The fillet circle (radius f, centre (b + f, z)) touches the bar line rho = b and the
/// ball from outside, so its centre is R + f from the ball centre. All joins are tangent.
TriMesh make_dumbbell() {
  const double R = 0.25, gap = 0.9, b = 0.07, f = 0.05;
  const double z1 = R, z2 = R + gap;  // ball centres
  const double s = std::sqrt((R + f) * (R + f) - (b + f) * (b + f));
  const double alpha = std::atan2(s, b + f);  // direction from a ball centre to its fillet
  intake_detail::ProfileBuilder profile(Vec2(0, 0), 0.015);
  profile.arc(Vec2(0, z1), R, -0.5 * kPi, alpha);
  profile.arc(Vec2(b + f, z1 + s), f, alpha + kPi, kPi);
  profile.line_to(Vec2(b, z2 - s));
  profile.arc(Vec2(b + f, z2 - s), f, kPi, kPi - alpha);
  profile.arc(Vec2(0, z2), R, -alpha, 0.5 * kPi);
  return intake_detail::revolve_profile(profile.finish(), kRevolveSegments);
}

// --- SDF-modelled objects -------------------------------------------------------------------

using intake_detail::smooth_min;

Box3 box(const Vec3& lo, const Vec3& hi) {
  Box3 b;
  b.extend(lo);
  b.extend(hi);
  return b;
}

/// Solid cylindrical body with a ring handle on the +x side; the ring's inner half is buried in
/// the body, so the handle leaves a hole about 0.24 m wide and 0.34 m tall.
TriMesh make_mug() {
  const Vec3 handle_centre(0.42, 0, 0.45);
  auto field = [&](const Vec3& p) {
    const double body = intake_detail::sd_rounded_cylinder_z(p, 0, 0, 0, 0.9, 0.35, 0.03);
    const double handle = intake_detail::sd_torus(p, handle_centre, Vec3::UnitY(), 0.21, 0.04);
    return smooth_min(body, handle, 0.04);
  };
  return intake_detail::polygonise_field(
      field, box(Vec3(-0.36, -0.36, -0.01), Vec3(0.68, 0.36, 0.91)), 0.015);
}

/// Top 1.2 × 0.8 × 0.06 with its upper face at 0.75 m; legs 0.06 × 0.06 inset 0.04 from the edges,
/// filleted into the top. The legs reach only 1 cm into the top: any closer to its upper face and
/// the smooth union would raise bumps there.
TriMesh make_table() {
  auto field = [](const Vec3& p) {
    const double top =
        intake_detail::sd_rounded_box(p, Vec3(0, 0, 0.72), Vec3(0.6, 0.4, 0.03), 0.01);
    double legs = 1e9;
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0})
        legs = std::min(legs, intake_detail::sd_rounded_box(p, Vec3(sx * 0.53, sy * 0.33, 0.35),
                                                            Vec3(0.03, 0.03, 0.35), 0.008));
    return smooth_min(top, legs, 0.04);
  };
  return intake_detail::polygonise_field(
      field, box(Vec3(-0.61, -0.41, -0.01), Vec3(0.61, 0.41, 0.76)), 0.015);
}

/// Rounded cylindrical body; a tapering spout leaving the lower front side at 45° and ending in a
/// flat rose above the body's top; a carrying handle arching over the top from back to front
/// (a ring whose lower half is buried in the body).
TriMesh make_watering_can() {
  const Vec3 dir = Vec3(1, 0, 1).normalized();
  const Vec3 spout_base(0.12, 0, 0.10), spout_tip = spout_base + 0.62 * dir;
  const Vec3 rose_face = spout_tip + 0.06 * dir;
  const Vec3 handle_centre(0, 0, 0.56);
  auto field = [&](const Vec3& p) {
    const double body = intake_detail::sd_rounded_cylinder_z(p, 0, 0, 0, 0.5, 0.25, 0.05);
    const double handle = intake_detail::sd_torus(p, handle_centre, Vec3::UnitY(), 0.18, 0.03);
    const double spout = intake_detail::sd_tapered_capsule(p, spout_base, spout_tip, 0.04, 0.025);
    const double rose =
        std::max(intake_detail::sd_tapered_capsule(p, spout_tip, rose_face, 0.027, 0.05),
                 (p - rose_face).dot(dir));
    double d = smooth_min(body, handle, 0.03);
    d = smooth_min(d, spout, 0.04);
    return smooth_min(d, rose, 0.015);
  };
  return intake_detail::polygonise_field(
      field, box(Vec3(-0.26, -0.26, -0.01), Vec3(0.66, 0.26, 0.78)), 0.011);
}

// --- registry -------------------------------------------------------------------------------

struct ShapeEntry {
  const char* name;
  const char* description;
  TriMesh (*build)();
};

const std::vector<ShapeEntry>& shape_table() {
  static const std::vector<ShapeEntry> table = {
      {"sphere", "icosphere, radius 0.5 m", make_sphere},
      {"cube", "cube, side 1 m, sharp edges", make_cube},
      {"torus", "torus, major radius 0.35 m, tube radius 0.15 m, axis vertical", make_torus},
      {"capsule", "capsule, radius 0.2 m, 0.6 m straight part, axis vertical", make_capsule},
      {"dumbbell", "two balls of radius 0.25 m joined by a filleted bar of radius 0.07 m",
       make_dumbbell},
      {"mug", "solid cylindrical mug (radius 0.35 m, height 0.9 m) with a ring handle", make_mug},
      {"table", "table, top 1.2 x 0.8 m at 0.75 m height, four legs", make_table},
      {"watering_can", "watering can: barrel body, long 45-degree spout, handle over the top",
       make_watering_can},
  };
  return table;
}

}  // namespace

std::vector<ShapeInfo> list_shapes() {
  std::vector<ShapeInfo> out;
  for (const ShapeEntry& e : shape_table()) out.push_back({e.name, e.description});
  return out;
}

std::string demo_shape_name() { return "dumbbell"; }  // the watering can, once its net tightens (docs/decisions/047-demo-is-the-dumbbell.md)

TriMesh make_shape(const std::string& name) {
  for (const ShapeEntry& e : shape_table())
    if (name == e.name) return e.build();
  throw std::invalid_argument("unknown shape '" + name + "'; run `ropenet shapes` for the list");
}

}  // namespace ropenet
