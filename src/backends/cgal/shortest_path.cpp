// Exact geodesic distances on the mesh (CGAL Surface_mesh_shortest_path, Xin & Wang's MMP
// variant); used to check the tightened edges.
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Surface_mesh_shortest_path.h>

#include "backends/cgal/cgal_backend.h"
#include "backends/cgal/cgal_types.h"

namespace ropenet::cgal {

std::vector<double> exact_geodesic_distances(const TriMesh& mesh, const Vec3& source,
                                             const std::vector<Vec3>& targets) {
  const SurfaceMesh sm = to_surface_mesh(mesh);
  using Traits = CGAL::Surface_mesh_shortest_path_traits<Kernel, SurfaceMesh>;
  using ShortestPath = CGAL::Surface_mesh_shortest_path<Traits>;
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  ShortestPath paths(sm);
  Tree tree;
  paths.build_aabb_tree(tree);
  auto point = [](const Vec3& p) { return Point3(p.x(), p.y(), p.z()); };
  paths.add_source_point(paths.locate(point(source), tree));
  std::vector<double> out;
  for (const Vec3& t : targets) {
    const auto loc = paths.locate(point(t), tree);
    out.push_back(paths.shortest_distance_to_source_points(loc.first, loc.second).first);
  }
  return out;
}

}  // namespace ropenet::cgal
