// The CGAL backend seen from the rest of ropenet: functions on TriMesh, no CGAL types. Only the
// .cpp files of this folder include CGAL (slow to compile: keep them few and small).
#pragma once

#include <vector>

#include "ropenet/core/mesh.h"

namespace ropenet::cgal {

/// True if two non-adjacent faces of the closed manifold mesh intersect (or a face is
/// degenerate). Uses PMP::does_self_intersect.
bool does_self_intersect(const TriMesh& mesh);

/// Watertight, orientable 2-manifold envelope of a triangle soup by CGAL::alpha_wrap_3.
/// `alpha`: radius of the carving ball (holes narrower than about 2·alpha are closed);
/// `offset`: distance of the envelope outside the input. Both in the soup's units.
TriMesh alpha_wrap(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
                   double alpha, double offset);

struct RemeshOptions {
  double target_edge_length = 0;   ///< in the mesh's units
  int iterations = 5;              ///< CGAL default is 1; more gives even triangles
  double sharp_angle_deg = 60;     ///< dihedral angle over which an edge is kept as a feature
};
/// Isotropic remeshing (PMP::isotropic_remeshing) of a closed manifold mesh; sharp edges are
/// constrained (split but not flipped or smoothed) so creases survive.
TriMesh isotropic_remesh(const TriMesh& mesh, const RemeshOptions& options);

/// Segments of a mesh from per-face SDF values normalised to [0, 1]:
/// CGAL::segmentation_from_sdf_values with `clusters` levels and graph-cut `smoothing`.
std::vector<int> segment_sdf(const TriMesh& mesh, const std::vector<double>& sdf01, int clusters,
                             double smoothing, int& segment_count);

/// Geodesic distance of every vertex to the nearest source vertex (heat method, intrinsic
/// Delaunay). Requires a closed manifold mesh.
std::vector<double> geodesic_distances(const TriMesh& mesh, const std::vector<int>& sources);

/// Exact geodesic distance on the mesh from `source` to each target (points on the surface).
std::vector<double> exact_geodesic_distances(const TriMesh& mesh, const Vec3& source,
                                             const std::vector<Vec3>& targets);

/// CGAL's own CGAL::sdf_values (post-processed, in [0, 1]), for comparison with ours.
std::vector<double> reference_sdf(const TriMesh& mesh);

}  // namespace ropenet::cgal
