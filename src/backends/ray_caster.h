// First-hit ray casting against a triangle mesh, behind one small interface so the SDF can run
// on CGAL's AABB tree or on Embree and the two can be measured against each other (bench/).
#pragma once

#include <limits>
#include <memory>
#include <string>

#include "ropenet/core/mesh.h"

namespace ropenet {

struct RayQuery {
  Vec3 origin = Vec3::Zero();
  Vec3 direction = Vec3::UnitZ();  ///< unit length
  int skip_face = -1;              ///< a face to ignore (the one the ray starts on)
};

struct RayHit {
  int face = -1;  ///< −1: no hit
  double t = std::numeric_limits<double>::infinity();  ///< distance along the ray
};

class RayCaster {
 public:
  virtual ~RayCaster() = default;
  /// First hit of each of `n` rays with t > 0 (the skip face excluded). Thread-safe.
  virtual void cast(const RayQuery* rays, RayHit* hits, int n) const = 0;
  virtual const char* name() const = 0;
};

enum class RayBackend { kEmbree, kCgal };

const char* ray_backend_name(RayBackend backend);
/// Builds the acceleration structure for `mesh` with the chosen backend.
std::unique_ptr<RayCaster> make_ray_caster(const TriMesh& mesh, RayBackend backend);

namespace cgal {
std::unique_ptr<RayCaster> make_aabb_ray_caster(const TriMesh& mesh);
}
namespace embree {
std::unique_ptr<RayCaster> make_embree_ray_caster(const TriMesh& mesh);
}

}  // namespace ropenet
