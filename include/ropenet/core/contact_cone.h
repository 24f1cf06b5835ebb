// The push a surface can give where a rope or a knot lies on it along several normals at once
// (over a sharp edge, on a corner): any non-negative mix of them.
#pragma once

#include <vector>

#include "ropenet/core/mesh.h"

namespace ropenet {

struct ConePush {
  Vec3 leftover = Vec3::Zero();  ///< pull + push: what no push of the surface takes
  double press = 0;              ///< Σλᵢ, the normal forces' total (each unit normal's share)
};

/// The push −Σλᵢnᵢ (λ ≥ 0) nearest to cancelling `pull`: pull's projection onto that cone. In
/// 3D the nearest point of a polyhedral cone lies on a ray or a face of two generators, or pull
/// is inside a three-generator part of it. The leftover is then at right angles to every normal
/// that pushes (λᵢ > 0), so friction there may act against it, up to μ·press.
ConePush push_in_cone(const Vec3& pull, const std::vector<Vec3>& normals);

}  // namespace ropenet
