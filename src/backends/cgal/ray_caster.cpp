// Ray casting on CGAL's AABB tree (first_intersection with the start face skipped).
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>

#include "backends/cgal/cgal_types.h"
#include "backends/ray_caster.h"

namespace ropenet::cgal {
namespace {

using Triangle = Kernel::Triangle_3;
using TriangleIt = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIt>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

class AabbRayCaster : public RayCaster {
 public:
  explicit AabbRayCaster(const TriMesh& mesh) {
    triangles_.reserve(mesh.num_faces());
    for (int f = 0; f < mesh.num_faces(); ++f) {
      auto p = [&](int k) {
        const Vec3 v = mesh.corner(f, k);
        return Point3(v.x(), v.y(), v.z());
      };
      triangles_.emplace_back(p(0), p(1), p(2));
    }
    tree_.insert(triangles_.begin(), triangles_.end());
    tree_.build();
  }

  void cast(const RayQuery* rays, RayHit* hits, int n) const override {
    for (int i = 0; i < n; ++i) {
      const RayQuery& q = rays[i];
      const Kernel::Ray_3 ray(Point3(q.origin.x(), q.origin.y(), q.origin.z()),
                              Kernel::Vector_3(q.direction.x(), q.direction.y(), q.direction.z()));
      const TriangleIt skip = q.skip_face >= 0 ? triangles_.begin() + q.skip_face : triangles_.end();
      const auto hit = tree_.first_intersection(ray, [&](const TriangleIt& id) { return id == skip; });
      hits[i] = RayHit{};
      if (!hit) continue;
      const Point3* point = boost::get<Point3>(&hit->first);
      if (!point) continue;  // the ray runs inside a triangle's plane: no clean hit
      const double t = std::sqrt(CGAL::squared_distance(*point, ray.source()));
      if (t <= 0) continue;
      hits[i] = {static_cast<int>(hit->second - triangles_.begin()), t};
    }
  }
  const char* name() const override { return "cgal-aabb"; }

 private:
  std::vector<Triangle> triangles_;
  Tree tree_;
};

}  // namespace

std::unique_ptr<RayCaster> make_aabb_ray_caster(const TriMesh& mesh) {
  return std::make_unique<AabbRayCaster>(mesh);
}

}  // namespace ropenet::cgal
