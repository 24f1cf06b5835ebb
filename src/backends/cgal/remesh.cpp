// Isotropic remeshing with sharp creases kept (PMP::isotropic_remeshing, detect_sharp_edges).
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>

#include "backends/cgal/cgal_backend.h"
#include "backends/cgal/cgal_types.h"

namespace PMP = CGAL::Polygon_mesh_processing;

namespace ropenet::cgal {

TriMesh isotropic_remesh(const TriMesh& mesh, const RemeshOptions& options) {
  SurfaceMesh sm = to_surface_mesh(mesh);
  auto sharp = sm.add_property_map<SurfaceMesh::Edge_index, bool>("e:sharp", false).first;
  PMP::detect_sharp_edges(sm, options.sharp_angle_deg, sharp);
  PMP::isotropic_remeshing(faces(sm), options.target_edge_length, sm,
                           CGAL::parameters::number_of_iterations(options.iterations)
                               .edge_is_constrained_map(sharp)
                               .protect_constraints(false)
                               .relax_constraints(false));
  sm.collect_garbage();
  return from_surface_mesh(sm);
}

}  // namespace ropenet::cgal
