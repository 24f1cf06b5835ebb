// CGAL types and TriMesh <-> Surface_mesh conversion, for the backend's .cpp files only.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include "ropenet/core/mesh.h"

namespace ropenet::cgal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;

/// Throws std::invalid_argument if the faces do not form a valid Surface_mesh (non-manifold).
SurfaceMesh to_surface_mesh(const TriMesh& mesh);
/// Vertices renumbered compactly in the order of the Surface_mesh; faces triangulated.
TriMesh from_surface_mesh(const SurfaceMesh& sm);

}  // namespace ropenet::cgal
