// Geodesic distances by the heat method (Crane et al. 2013), CGAL's implementation on an
// intrinsic Delaunay triangulation of the mesh.
#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>

#include "backends/cgal/cgal_backend.h"
#include "backends/cgal/cgal_types.h"

namespace ropenet::cgal {

std::vector<double> geodesic_distances(const TriMesh& mesh, const std::vector<int>& sources) {
  const SurfaceMesh sm = to_surface_mesh(mesh);
  using Vertex = SurfaceMesh::Vertex_index;
  using Heat = CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<
      SurfaceMesh, CGAL::Heat_method_3::Intrinsic_Delaunay>;
  std::vector<double> out(mesh.num_vertices(), 0.0);
  if (sources.empty()) return out;
  auto dist = const_cast<SurfaceMesh&>(sm).add_property_map<Vertex, double>("v:distance", 0.0).first;
  Heat heat(sm);
  for (int v : sources) heat.add_source(Vertex(static_cast<SurfaceMesh::size_type>(v)));
  heat.estimate_geodesic_distances(dist);
  for (Vertex v : sm.vertices()) out[v.idx()] = dist[v];
  return out;
}

}  // namespace ropenet::cgal
