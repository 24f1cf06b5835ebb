#include "backends/ray_caster.h"

namespace ropenet {

const char* ray_backend_name(RayBackend backend) {
  return backend == RayBackend::kEmbree ? "embree" : "cgal";
}

std::unique_ptr<RayCaster> make_ray_caster(const TriMesh& mesh, RayBackend backend) {
  return backend == RayBackend::kEmbree ? embree::make_embree_ray_caster(mesh)
                                        : cgal::make_aabb_ray_caster(mesh);
}

}  // namespace ropenet
