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

}  // namespace

std::vector<Polyline> principal_section_hulls(const TriMesh& mesh) {
  const MeshAdjacency adj(mesh);
  std::vector<int> all(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) all[f] = f;
  Vec3 centroid;
  Eigen::Matrix3d axes;
  principal_axes(mesh, all, centroid, axes);
  std::vector<Polyline> hulls;
  for (int i = 0; i < 3; ++i) {
    const Vec3 normal = axes.col(i), u = axes.col((i + 1) % 3), v = normal.cross(u);
    std::vector<Vec3> points;
    for (const SurfaceCurve& c : plane_sections(mesh, adj, normal, normal.dot(centroid)))
      points.insert(points.end(), c.points.begin(), c.points.end());
    std::vector<Eigen::Vector2d> flat;
    for (const Vec3& p : points) flat.emplace_back((p - centroid).dot(u), (p - centroid).dot(v));
    const std::vector<int> hull = hull_2d(flat);
    if (hull.size() < 3) continue;
    Polyline loop;
    for (int k : hull) loop.push_back(points[k]);
    loop.push_back(loop.front());
    hulls.push_back(std::move(loop));
  }
  return hulls;
}

}  // namespace ropenet
