// Barycentric coordinates of a point on a face (ropenet/core/surface_point.h).
#include "ropenet/core/surface_point.h"

namespace ropenet {

Vec3 barycentric(const TriMesh& mesh, int f, const Vec3& p) {
  const Vec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
  const Vec3 v0 = b - a, v1 = c - a, v2 = p - a;
  const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1);
  const double d20 = v2.dot(v0), d21 = v2.dot(v1);
  const double den = d00 * d11 - d01 * d01;
  if (den <= 0) return Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3);
  const double v = (d11 * d20 - d01 * d21) / den;
  const double w = (d00 * d21 - d01 * d20) / den;
  return Vec3(1 - v - w, v, w);
}

}  // namespace ropenet
