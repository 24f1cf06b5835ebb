// Parts of the surface once it is cut along closed curves, and their shape: area, genus,
// number of borders, principal axes. Used by the key loops and the network's ending caps.
#pragma once

#include <Eigen/Core>
#include <unordered_set>
#include <vector>

#include "ropenet/core/mesh.h"
#include "ropenet/core/surface_curve.h"

namespace ropenet {

/// Key of the undirected mesh edge (a, b).
inline long long edge_key(int a, int b, int num_vertices) {
  return a < b ? static_cast<long long>(a) * num_vertices + b
               : static_cast<long long>(b) * num_vertices + a;
}

/// Mesh edges the curves run along or cross: faces on either side of them are separated.
std::unordered_set<long long> cut_edges(const TriMesh& mesh,
                                        const std::vector<const SurfaceCurve*>& curves);

struct FaceRegions {
  std::vector<int> label;  ///< per face, region id (numbered in order of first face)
  int count = 0;
};
/// Connected components of faces across mesh edges that are not cut.
FaceRegions face_regions(const TriMesh& mesh, const MeshAdjacency& adj,
                         const std::unordered_set<long long>& cut);

/// Boundary cycles of the face set {f : label[f] == which}, each a list of half-edges
/// (h = 3f + k) with the set on their left, traced so that a set touching itself at a vertex
/// gives separate cycles. Cut edges inside the set count as boundary on both sides.
std::vector<std::vector<int>> boundary_cycles(const TriMesh& mesh, const MeshAdjacency& adj,
                                              const std::vector<int>& label, int which,
                                              const std::unordered_set<long long>& cut = {});

struct RegionShape {
  double area = 0;
  double area_fraction = 0;   ///< of the whole surface
  int genus = 0;
  int borders = 0;            ///< boundary cycles
  Vec3 centroid = Vec3::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< principal axes (columns), largest first
};
/// Shape of region `which` of a cut surface (`cut` as given to face_regions).
RegionShape region_shape(const TriMesh& mesh, const MeshAdjacency& adj,
                         const std::vector<int>& label, int which,
                         const std::unordered_set<long long>& cut);

/// Area-weighted centroid and principal axes (columns, largest spread first) of a face set;
/// `spreads`, if given, the variances along them (the covariance's eigenvalues, largest first).
void principal_axes(const TriMesh& mesh, const std::vector<int>& faces, Vec3& centroid,
                    Eigen::Matrix3d& axes, Vec3* spreads = nullptr);

}  // namespace ropenet
