// TriMesh <-> CGAL::Surface_mesh: the one place where the two representations meet.
#include <stdexcept>
#include <vector>

#include "backends/cgal/cgal_types.h"

namespace ropenet::cgal {

SurfaceMesh to_surface_mesh(const TriMesh& mesh) {
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> vid(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v)
    vid[v] = sm.add_vertex(Point3(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2)));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto face = sm.add_face(vid[mesh.F(f, 0)], vid[mesh.F(f, 1)], vid[mesh.F(f, 2)]);
    if (face == SurfaceMesh::null_face())
      throw std::invalid_argument("face " + std::to_string(f) + " breaks the 2-manifold");
  }
  return sm;
}

TriMesh from_surface_mesh(const SurfaceMesh& sm) {
  TriMesh mesh;
  std::vector<int> index(sm.num_vertices(), -1);  // num_vertices() counts removed slots too
  mesh.V.resize(sm.number_of_vertices(), 3);
  int next = 0;
  for (auto v : sm.vertices()) {
    const Point3& p = sm.point(v);
    mesh.V.row(next) << p.x(), p.y(), p.z();
    index[v.idx()] = next++;
  }
  std::vector<std::array<int, 3>> tris;
  tris.reserve(sm.number_of_faces());
  for (auto f : sm.faces()) {
    std::vector<int> poly;
    for (auto v : sm.vertices_around_face(sm.halfedge(f))) poly.push_back(index[v.idx()]);
    for (size_t i = 1; i + 1 < poly.size(); ++i) tris.push_back({poly[0], poly[i], poly[i + 1]});
  }
  mesh.F.resize(static_cast<int>(tris.size()), 3);
  for (size_t f = 0; f < tris.size(); ++f) mesh.F.row(f) << tris[f][0], tris[f][1], tris[f][2];
  return mesh;
}

}  // namespace ropenet::cgal
