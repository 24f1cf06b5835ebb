// Signed distance primitives (negative inside) and smooth unions for the built-in shapes.
// Private to src/intake/shapes.cpp (header-only so that the src/intake/*.cpp glob suffices).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "ropenet/core/mesh.h"

namespace ropenet::intake_detail {

/// Polynomial smooth minimum: min(a, b) wherever |a - b| >= k, otherwise a blend that rounds the
/// crease into a fillet whose size is of the order of k.
inline double smooth_min(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - 0.25 * k * h * h;
}

/// Box with centre `c` and half extents `half`, edges rounded with radius `round`.
inline double sd_rounded_box(const Vec3& p, const Vec3& c, const Vec3& half, double round) {
  const Vec3 q = (p - c).cwiseAbs() - (half - Vec3::Constant(round));
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - round;
}

/// Cylinder with vertical axis through (cx, cy), spanning z0..z1, radius r, rim rounded by `round`.
inline double sd_rounded_cylinder_z(const Vec3& p, double cx, double cy, double z0, double z1,
                                    double r, double round) {
  const double rho = std::hypot(p.x() - cx, p.y() - cy);
  const double dx = rho - (r - round);
  const double dz = std::abs(p.z() - 0.5 * (z0 + z1)) - (0.5 * (z1 - z0) - round);
  return std::min(std::max(dx, dz), 0.0) + std::hypot(std::max(dx, 0.0), std::max(dz, 0.0)) - round;
}

/// Torus with centre `c`, unit axis `axis` (normal of the ring's plane), major radius R, tube r.
inline double sd_torus(const Vec3& p, const Vec3& c, const Vec3& axis, double R, double r) {
  const Vec3 q = p - c;
  const double h = q.dot(axis);
  const double rho = (q - h * axis).norm();
  return std::hypot(rho - R, h) - r;
}

/// Tube from a (radius ra) to b (radius rb) with spherical ends. The radius varies linearly with
/// the projection onto the axis, which is exact for a cylinder and close for a gentle taper.
inline double sd_tapered_capsule(const Vec3& p, const Vec3& a, const Vec3& b, double ra,
                                 double rb) {
  const Vec3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm() - (ra + t * (rb - ra));
}

}  // namespace ropenet::intake_detail
