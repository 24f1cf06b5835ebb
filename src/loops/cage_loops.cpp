// The cage's loops (docs/decisions/051): round the whole object in each principal plane, and
// the lifting loops in vertical planes through the plumb line (decision 054).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "ropenet/core/face_regions.h"
#include "loops/detail/loop_builders.h"
#include "ropenet/loops/key_loops.h"

namespace ropenet {
namespace {

double turn(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Indices of the convex hull of `pts`, counter-clockwise (Andrew's monotone chain).
std::vector<int> hull_2d(const std::vector<Eigen::Vector2d>& pts) {
  std::vector<int> order(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return pts[a].x() < pts[b].x() || (pts[a].x() == pts[b].x() && pts[a].y() < pts[b].y());
  });
  std::vector<int> hull;
  for (int pass = 0; pass < 2; ++pass) {
    const size_t base = hull.size();
    for (int i : order) {
      while (hull.size() >= base + 2 && turn(pts[hull[hull.size() - 2]], pts[hull.back()], pts[i]) <= 0) hull.pop_back();
      hull.push_back(i);
    }
    hull.pop_back();  // the last point starts the other half
    std::reverse(order.begin(), order.end());
  }
  return hull;
}

// The 13 plane normals of a cube's symmetry in the principal frame: the 3 axes, then the 6
// diagonals of the axis planes, then the 4 diagonals of the cube. Where the inertia is round
// (a cube, a cylinder) the principal axes are arbitrary; the other 10 give the loops the axes
// miss.
std::vector<Vec3> cage_plane_normals(const Eigen::Matrix3d& axes) {
  std::vector<Vec3> out;
  for (int i = 0; i < 3; ++i) out.push_back(axes.col(i));
  for (int i = 0; i < 3; ++i)
    for (double s : {1.0, -1.0}) out.push_back((axes.col(i) + s * axes.col((i + 1) % 3)).normalized());
  for (double s1 : {1.0, -1.0})
    for (double s2 : {1.0, -1.0}) out.push_back((axes.col(0) + s1 * axes.col(1) + s2 * axes.col(2)).normalized());
  return out;
}

// Two spreads of the surface closer than this share of the larger are one: its covariance does
// not tell those axes apart (a cube's three, a cylinder's two across its axis), and the mesh's own
// triangulation would pick them.
constexpr double kRoundSpread = 0.05;

// How much of the surface faces along ±d: Σ area (n·d)⁴, largest along the normals of its
// flat faces; its gradient direction, for the ascent.
struct Facing {
  std::vector<Vec3> normals;  ///< area-scaled face normals
  double at(const Vec3& d) const {
    double f = 0;
    for (const Vec3& n : normals) {
      const double a = n.norm();
      if (a > 0) f += a * std::pow(n.dot(d) / a, 4);
    }
    return f;
  }
  Vec3 ascent(const Vec3& d) const {
    Vec3 g = Vec3::Zero();
    for (const Vec3& n : normals) {
      const double a = n.norm();
      if (a > 0) g += std::pow(n.dot(d) / a, 3) * n;
    }
    return g;
  }
};

// The unit direction most faced, among those at right angles to `off` (none: any direction),
// from a fixed set of trial directions, then by the fixed point d ← ∇f/|∇f| (which never lowers
// a convex form like this one), projected off `off`.
Vec3 most_faced(const Facing& facing, const Vec3* off) {
  std::vector<Vec3> trials;
  if (off) {
    const Vec3 u = off->unitOrthogonal(), v = off->cross(u);
    for (int i = 0; i < 180; ++i) trials.push_back(std::cos(M_PI * i / 180) * u + std::sin(M_PI * i / 180) * v);
  } else {
    const int n = 400;  // a Fibonacci hemisphere
    for (int i = 0; i < n; ++i) {
      const double z = (i + 0.5) / n, r = std::sqrt(1 - z * z), phi = i * M_PI * (3 - std::sqrt(5.0));
      trials.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
    }
  }
  Vec3 best = trials[0];
  for (const Vec3& t : trials)
    if (facing.at(t) > facing.at(best)) best = t;
  for (int step = 0; step < 30; ++step) {
    Vec3 g = facing.ascent(best);
    if (off) g -= g.dot(*off) * *off;
    if (g.norm() == 0) break;
    best = g.normalized();
  }
  return best;
}

// The principal axes, where the surface's spreads along two or three of them are one (round
// within kRoundSpread), turned within those to the directions its faces most face: a box's
// sections then run across its faces, not aslant through its corners, whatever its
// triangulation. Signs as principal_axes gives them.
Eigen::Matrix3d axes_across_round_spreads(const TriMesh& mesh, Eigen::Matrix3d axes, const Vec3& spreads) {
  const bool round01 = spreads[0] - spreads[1] < kRoundSpread * spreads[0];
  const bool round12 = spreads[1] - spreads[2] < kRoundSpread * spreads[1];  // of the larger: a rod's two across
  if (!round01 && !round12) return axes;
  Facing facing;
  for (int f = 0; f < mesh.num_faces(); ++f) facing.normals.push_back(face_normal_scaled(mesh, f));
  if (round01 && round12) {
    const Vec3 a = most_faced(facing, nullptr);
    const Vec3 b = most_faced(facing, &a);
    axes.col(0) = a;
    axes.col(1) = b;
    axes.col(2) = a.cross(b);
  } else if (round01) {
    const Vec3 fixed = axes.col(2);
    const Vec3 a = most_faced(facing, &fixed);
    axes.col(0) = a;
    axes.col(1) = fixed.cross(a);
  } else {
    const Vec3 fixed = axes.col(0);
    const Vec3 b = most_faced(facing, &fixed);
    axes.col(1) = b;
    axes.col(2) = fixed.cross(b);
  }
  for (int i = 0; i < 3; ++i) {
    int big = 0;
    axes.col(i).cwiseAbs().maxCoeff(&big);
    if (axes(big, i) < 0) axes.col(i) = -axes.col(i);
  }
  return axes;
}

// The starts that the planes through `origin` with these normals give (CageStarts says which).
std::vector<Polyline> starts_in_planes(const TriMesh& mesh, const std::vector<Vec3>& normals, const Vec3& origin,
                                       CageStarts which) {
  const MeshAdjacency adj(mesh);
  const auto closed = [](Polyline loop) {
    if (loop.size() > 1 && loop.front() != loop.back()) loop.push_back(loop.front());
    return loop;
  };
  std::vector<Polyline> starts;
  for (const Vec3& normal : normals) {
    const std::vector<SurfaceCurve> sections = plane_sections(mesh, adj, normal, normal.dot(origin));
    if (which == CageStarts::kPrincipalSections) {
      for (const SurfaceCurve& c : sections)
        if (c.points.size() >= 3) starts.push_back(closed(c.points));
      continue;
    }
    Polyline hull = loops_detail::hull_in_plane(sections, origin, normal);
    if (hull.empty()) continue;
    // Of all 13 planes: where the section is one closed curve, it too (and its hull only where
    // that is not the same loop, to 1 %, as it is where the section is convex).
    if (which == CageStarts::kThirteenPlanes && sections.size() == 1) {
      Polyline loop = closed(sections[0].points);
      const bool convex = polyline_length(hull) >= 0.99 * polyline_length(loop);
      starts.push_back(std::move(loop));
      if (convex) continue;
    }
    starts.push_back(std::move(hull));
  }
  return starts;
}

std::vector<int> all_faces(const TriMesh& mesh) {
  std::vector<int> all(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) all[f] = f;
  return all;
}

}  // namespace

Polyline loops_detail::hull_in_plane(const std::vector<SurfaceCurve>& curves, const Vec3& origin, const Vec3& normal) {
  const Vec3 u = normal.unitOrthogonal(), v = normal.cross(u);
  std::vector<Vec3> points;
  for (const SurfaceCurve& c : curves) points.insert(points.end(), c.points.begin(), c.points.end());
  std::vector<Eigen::Vector2d> flat;
  for (const Vec3& p : points) flat.emplace_back((p - origin).dot(u), (p - origin).dot(v));
  const std::vector<int> hull = hull_2d(flat);
  Polyline loop;
  if (hull.size() < 3) return loop;
  for (int k : hull) loop.push_back(points[k]);
  loop.push_back(loop.front());
  return loop;
}

std::vector<Polyline> cage_loop_starts(const TriMesh& mesh, CageStarts which) {
  Vec3 centroid;
  Eigen::Matrix3d axes;
  Vec3 spreads;
  principal_axes(mesh, all_faces(mesh), centroid, axes, &spreads);
  std::vector<Vec3> normals = cage_plane_normals(axes_across_round_spreads(mesh, axes, spreads));
  if (which != CageStarts::kThirteenPlanes) normals.resize(3);
  return starts_in_planes(mesh, normals, centroid, which);
}

std::vector<Polyline> lifting_loop_starts(const TriMesh& mesh, const Vec3& center_of_gravity, const Vec3& up_in,
                                          CageStarts which) {
  const Vec3 up = up_in.normalized();
  Vec3 centroid;
  Eigen::Matrix3d axes;
  Vec3 spreads;
  principal_axes(mesh, all_faces(mesh), centroid, axes, &spreads);
  // The surface's spread in the horizontal plane: its covariance, projected.
  const Eigen::Matrix3d flat = Eigen::Matrix3d::Identity() - up * up.transpose();
  const Eigen::Matrix3d covariance = flat * axes * spreads.asDiagonal() * axes.transpose() * flat;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);  // ascending: up's is ~0
  Vec3 a = eig.eigenvectors().col(2), b;
  const double big = eig.eigenvalues()(2), small = eig.eigenvalues()(1);
  if (big - small < kRoundSpread * big) {  // round across up: the directions its faces most face
    Facing facing;
    for (int f = 0; f < mesh.num_faces(); ++f) facing.normals.push_back(face_normal_scaled(mesh, f));
    a = most_faced(facing, &up);
  }
  a = (a - a.dot(up) * up).normalized();
  b = up.cross(a);
  // Vertical planes through the plumb line, normal to the horizontal axes and their diagonals:
  // each holds the plumb line, so a loop in it crosses the vertical plane of a two-leg bridle
  // on both sides.
  const std::vector<Vec3> normals = {a, b, (a + b).normalized(), (a - b).normalized()};
  return starts_in_planes(mesh, normals, center_of_gravity, which);
}

}  // namespace ropenet
