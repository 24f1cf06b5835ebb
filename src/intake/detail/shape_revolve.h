// Surfaces of revolution about the z axis from a (rho, z) profile running from pole to pole.
// Private to src/intake/shapes.cpp (header-only so that the src/intake/*.cpp glob suffices).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "ropenet/core/mesh.h"

namespace ropenet::intake_detail {

using Vec2 = Eigen::Vector2d;  ///< (rho, z)

inline constexpr double kPi = 3.14159265358979323846;

/// Collects a profile curve as a polyline of nearly even spacing, one piece after the other.
/// Each piece starts where the previous one ended; that shared point is stored once.
class ProfileBuilder {
 public:
  ProfileBuilder(const Vec2& start, double spacing) : points_{start}, spacing_(spacing) {}

  /// Straight piece to `end`.
  void line_to(const Vec2& end) {
    const Vec2 start = points_.back();
    const int n = pieces((end - start).norm());
    for (int s = 1; s <= n; ++s) points_.push_back(start + (end - start) * (double(s) / n));
  }

  /// Circular arc about `centre` from angle a0 to a1 (radians, measured from +rho towards +z);
  /// the arc's start must be the current end of the profile.
  void arc(const Vec2& centre, double radius, double a0, double a1) {
    const int n = pieces(radius * std::abs(a1 - a0));
    for (int s = 1; s <= n; ++s) {
      const double a = a0 + (a1 - a0) * (double(s) / n);
      points_.push_back(centre + radius * Vec2(std::cos(a), std::sin(a)));
    }
    points_.back() = centre + radius * Vec2(std::cos(a1), std::sin(a1));
  }

  /// The profile; snaps the two ends onto the axis (they are poles).
  std::vector<Vec2> finish() {
    points_.front().x() = 0;
    points_.back().x() = 0;
    return points_;
  }

 private:
  int pieces(double length) const {
    return std::max(1, static_cast<int>(std::ceil(length / spacing_ - 1e-9)));
  }

  std::vector<Vec2> points_;
  double spacing_;
};

/// Revolves `profile` (first and last points on the axis, every other point off it, running from
/// the bottom pole to the top pole) with `segments` vertices per ring. Poles are single vertices
/// with triangle fans; faces are counter-clockwise seen from outside.
inline TriMesh revolve_profile(const std::vector<Vec2>& profile, int segments) {
  const int rings = static_cast<int>(profile.size()) - 2;
  if (rings < 1 || profile.front().x() != 0 || profile.back().x() != 0)
    throw std::logic_error("revolve_profile: the profile must run from pole to pole");
  TriMesh mesh;
  mesh.V.resize(2 + rings * segments, 3);
  mesh.F.resize(2 * segments * rings, 3);
  const int top = 1 + rings * segments;
  mesh.V.row(0) << 0, 0, profile.front().y();
  mesh.V.row(top) << 0, 0, profile.back().y();
  auto ring_vertex = [&](int r, int s) { return 1 + r * segments + s % segments; };
  for (int r = 0; r < rings; ++r) {
    const Vec2& q = profile[r + 1];
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * kPi * s / segments;
      mesh.V.row(ring_vertex(r, s)) << q.x() * std::cos(a), q.x() * std::sin(a), q.y();
    }
  }
  int f = 0;
  for (int s = 0; s < segments; ++s) {
    // Going round (+theta) then up the profile is counter-clockwise seen from outside.
    mesh.F.row(f++) << 0, ring_vertex(0, s + 1), ring_vertex(0, s);
    for (int r = 0; r + 1 < rings; ++r) {
      const int a = ring_vertex(r, s), b = ring_vertex(r, s + 1);
      const int c = ring_vertex(r + 1, s + 1), d = ring_vertex(r + 1, s);
      mesh.F.row(f++) << a, b, c;
      mesh.F.row(f++) << a, c, d;
    }
    mesh.F.row(f++) << top, ring_vertex(rings - 1, s), ring_vertex(rings - 1, s + 1);
  }
  return mesh;
}

}  // namespace ropenet::intake_detail
