// Watertight envelope of anything (open scans, soups, several parts): CGAL::alpha_wrap_3.
#include <CGAL/alpha_wrap_3.h>

#include "backends/cgal/cgal_backend.h"
#include "backends/cgal/cgal_types.h"

namespace ropenet::cgal {

TriMesh alpha_wrap(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
                   double alpha, double offset) {
  std::vector<Point3> pts;
  pts.reserve(points.size());
  for (const Vec3& p : points) pts.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(triangles.size());
  for (const auto& t : triangles)
    faces.push_back({std::size_t(t[0]), std::size_t(t[1]), std::size_t(t[2])});
  SurfaceMesh wrap;
  CGAL::alpha_wrap_3(pts, faces, alpha, offset, wrap);
  return from_surface_mesh(wrap);
}

}  // namespace ropenet::cgal
