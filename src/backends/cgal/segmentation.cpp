// CGAL's soft clustering (EM on k Gaussians) and alpha-expansion graph cut over SDF values,
// and CGAL's own SDF (for reference in tests and benchmarks).
#include <CGAL/mesh_segmentation.h>

#include "backends/cgal/cgal_backend.h"
#include "backends/cgal/cgal_types.h"

namespace ropenet::cgal {

std::vector<int> segment_sdf(const TriMesh& mesh, const std::vector<double>& sdf01, int clusters,
                             double smoothing, int& segment_count) {
  SurfaceMesh sm = to_surface_mesh(mesh);
  using Face = SurfaceMesh::Face_index;
  auto sdf = sm.add_property_map<Face, double>("f:sdf", 0.0).first;
  auto ids = sm.add_property_map<Face, std::size_t>("f:segment", 0).first;
  for (Face f : sm.faces()) sdf[f] = sdf01[f.idx()];
  segment_count = static_cast<int>(
      CGAL::segmentation_from_sdf_values(sm, sdf, ids, std::size_t(clusters), smoothing));
  std::vector<int> out(mesh.num_faces());
  for (Face f : sm.faces()) out[f.idx()] = static_cast<int>(ids[f]);
  return out;
}

std::vector<double> reference_sdf(const TriMesh& mesh) {
  SurfaceMesh sm = to_surface_mesh(mesh);
  using Face = SurfaceMesh::Face_index;
  auto sdf = sm.add_property_map<Face, double>("f:sdf", 0.0).first;
  CGAL::sdf_values(sm, sdf);
  std::vector<double> out(mesh.num_faces());
  for (Face f : sm.faces()) out[f.idx()] = sdf[f];
  return out;
}

}  // namespace ropenet::cgal
