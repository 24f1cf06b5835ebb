// Self-intersection test of a closed manifold mesh (PMP::does_self_intersect).
#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include "backends/cgal/cgal_backend.h"
#include "backends/cgal/cgal_types.h"

namespace ropenet::cgal {

bool does_self_intersect(const TriMesh& mesh) {
  const SurfaceMesh sm = to_surface_mesh(mesh);
  return CGAL::Polygon_mesh_processing::does_self_intersect(sm);
}

}  // namespace ropenet::cgal
