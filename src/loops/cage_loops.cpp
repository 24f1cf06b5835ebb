// The cage's loops (docs/decisions/051): round the whole object in each principal plane.
#include <algorithm>

#include "ropenet/core/face_regions.h"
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

// The convex hull of closed curves in the plane through `centroid` with normal `normal`, as a
// closed polyline of their points; empty if it has fewer than three corners.
Polyline hull_in_plane(const std::vector<SurfaceCurve>& curves, const Vec3& centroid, const Vec3& normal) {
  const Vec3 u = normal.unitOrthogonal(), v = normal.cross(u);
  std::vector<Vec3> points;
  for (const SurfaceCurve& c : curves) points.insert(points.end(), c.points.begin(), c.points.end());
  std::vector<Eigen::Vector2d> flat;
  for (const Vec3& p : points) flat.emplace_back((p - centroid).dot(u), (p - centroid).dot(v));
  const std::vector<int> hull = hull_2d(flat);
  Polyline loop;
  if (hull.size() < 3) return loop;
  for (int k : hull) loop.push_back(points[k]);
  loop.push_back(loop.front());
  return loop;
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

}  // namespace

std::vector<Polyline> cage_loop_starts(const TriMesh& mesh, CageStarts which) {
  const MeshAdjacency adj(mesh);
  std::vector<int> all(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) all[f] = f;
  Vec3 centroid;
  Eigen::Matrix3d axes;
  principal_axes(mesh, all, centroid, axes);
  std::vector<Vec3> normals = cage_plane_normals(axes);
  if (which != CageStarts::kThirteenPlanes) normals.resize(3);
  std::vector<Polyline> starts;
  for (const Vec3& normal : normals) {
    const std::vector<SurfaceCurve> sections = plane_sections(mesh, adj, normal, normal.dot(centroid));
    const auto closed = [](Polyline loop) {
      if (loop.size() > 1 && loop.front() != loop.back()) loop.push_back(loop.front());
      return loop;
    };
    if (which == CageStarts::kPrincipalSections) {
      for (const SurfaceCurve& c : sections)
        if (c.points.size() >= 3) starts.push_back(closed(c.points));
      continue;
    }
    Polyline hull = hull_in_plane(sections, centroid, normal);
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

}  // namespace ropenet
