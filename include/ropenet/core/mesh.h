// Triangle mesh (V, F) and its edge adjacency, the plain data every stage works on.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "ropenet/core/vec3.h"

namespace ropenet {

/// A triangle mesh. Faces are counter-clockwise seen from outside on closed surfaces.
struct TriMesh {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> V;  ///< V  #V×3 vertex positions
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> F;     ///< F  #F×3 vertex indices

  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(F.rows()); }
  Vec3 vertex(int v) const { return V.row(v).transpose(); }
  /// Corner `k` (0..2) of face `f`.
  Vec3 corner(int f, int k) const { return V.row(F(f, k)).transpose(); }
};

/// Unnormalised face normal (length = twice the area).
Vec3 face_normal_scaled(const TriMesh& mesh, int f);
/// Unit face normal; zero for a degenerate face.
Vec3 face_normal(const TriMesh& mesh, int f);
double face_area(const TriMesh& mesh, int f);
double surface_area(const TriMesh& mesh);
/// Mean edge length over all face corners.
double mean_edge_length(const TriMesh& mesh);

/// Axis-aligned box.
struct Box3 {
  Vec3 min = Vec3::Constant(1e300);
  Vec3 max = Vec3::Constant(-1e300);
  void extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Box3& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
  bool empty() const { return (min.array() > max.array()).any(); }
  Vec3 center() const { return 0.5 * (min + max); }
  Vec3 extent() const { return max - min; }
  double diagonal() const { return extent().norm(); }
  /// Squared distance from p to the box (0 inside).
  double squared_distance(const Vec3& p) const {
    return (min - p).cwiseMax(p - max).cwiseMax(0.0).squaredNorm();
  }
  bool contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

Box3 bounding_box(const TriMesh& mesh);

/// Volume and centre of gravity of the solid bounded by a closed, outward-oriented surface
/// (divergence theorem over signed tetrahedra from the origin). Negative volume = inward faces.
struct MassProperties {
  double volume = 0;
  Vec3 centroid = Vec3::Zero();
};
MassProperties mass_properties(const TriMesh& mesh);

/// Half-edge adjacency of a 2-manifold triangle mesh (closed or with boundary).
/// Half-edge h = 3·f + k runs from F(f,k) to F(f,(k+1)%3).
class MeshAdjacency {
 public:
  /// Throws std::invalid_argument if an edge has more than two faces or two faces sharing an
  /// edge run it in the same direction (the mesh must be an oriented manifold).
  explicit MeshAdjacency(const TriMesh& mesh);

  /// The twin half-edge, or -1 on the boundary.
  int opposite(int h) const { return opposite_[h]; }
  /// The face across edge k of face f, or -1 on the boundary.
  int face_across(int f, int k) const {
    const int o = opposite_[3 * f + k];
    return o < 0 ? -1 : o / 3;
  }
  /// Faces around vertex v (unordered).
  const std::vector<int>& vertex_faces(int v) const { return vertex_faces_[v]; }
  int boundary_halfedge_count() const { return boundary_count_; }
  bool closed() const { return boundary_count_ == 0; }

  static int face_of(int h) { return h / 3; }
  static int next(int h) { return 3 * (h / 3) + (h % 3 + 1) % 3; }
  static int prev(int h) { return 3 * (h / 3) + (h % 3 + 2) % 3; }

 private:
  std::vector<int> opposite_;
  std::vector<std::vector<int>> vertex_faces_;
  int boundary_count_ = 0;
};

}  // namespace ropenet
