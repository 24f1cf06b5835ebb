// A point on a triangle mesh given exactly by its face and barycentric coordinates.
#pragma once

#include "ropenet/core/mesh.h"

namespace ropenet {

/// A point on face `face` at barycentric coordinates `bary` (sum 1, each ≥ 0 when inside).
struct SurfacePoint {
  int face = -1;
  Vec3 bary = Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3);

  Vec3 position(const TriMesh& mesh) const {
    return bary[0] * mesh.corner(face, 0) + bary[1] * mesh.corner(face, 1) +
           bary[2] * mesh.corner(face, 2);
  }
};

/// Barycentric coordinates of p projected onto the plane of face f.
Vec3 barycentric(const TriMesh& mesh, int f, const Vec3& p);

}  // namespace ropenet
