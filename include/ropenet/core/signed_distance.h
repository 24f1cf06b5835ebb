// Signed distance to a closed surface with the angle-weighted pseudo-normal (Bærentzen &
// Aanæs 2005): the sign is exact at faces, edges and vertices alike, without a winding-number
// evaluation, which keeps the rope's many projections cheap.
#pragma once

#include <vector>

#include "ropenet/core/aabb_tree.h"

namespace ropenet {

class SurfaceDistance {
 public:
  /// `mesh` must be a closed, outward-oriented 2-manifold.
  explicit SurfaceDistance(const TriMesh& mesh);

  struct Query {
    Vec3 closest = Vec3::Zero();  ///< nearest surface point
    Vec3 normal = Vec3::UnitZ();  ///< outward pseudo-normal there
    double signed_distance = 0;   ///< positive outside
    int face = -1;
  };
  Query query(const Vec3& p) const;

  /// p moved out along the pseudo-normal until it is at least `clearance` outside.
  Vec3 push_out(const Vec3& p, double clearance) const;

  const TriangleTree& tree() const { return tree_; }

 private:
  TriangleTree tree_;
  std::vector<Vec3> face_normal_, vertex_normal_;
  std::vector<std::array<Vec3, 3>> edge_normal_;  ///< per face, per edge k (F(f,k) → F(f,k+1))
};

}  // namespace ropenet
