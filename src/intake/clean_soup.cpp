// Soup cleaning and polygon triangulation, before any topology check.
#include <algorithm>
#include <cmath>
#include <map>

#include "ropenet/intake/repair.h"

namespace ropenet {
namespace {

// Best-fit plane normal of a polygon (Newell's method).
Vec3 newell_normal(const std::vector<Vec3>& pts, const std::vector<int>& poly) {
  Vec3 n = Vec3::Zero();
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec3& a = pts[poly[i]];
    const Vec3& b = pts[poly[(i + 1) % poly.size()]];
    n += Vec3((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
              (a.x() - b.x()) * (a.y() + b.y()));
  }
  return n;
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

bool in_triangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                 const Eigen::Vector2d& c) {
  return cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0;
}

std::vector<std::array<int, 3>> fan(const std::vector<int>& poly) {
  std::vector<std::array<int, 3>> out;
  for (size_t i = 1; i + 1 < poly.size(); ++i) out.push_back({poly[0], poly[i], poly[i + 1]});
  return out;
}

}  // namespace

std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<Vec3>& points,
                                                    const std::vector<int>& polygon) {
  const size_t n = polygon.size();
  if (n < 3) return {};
  if (n == 3) return {{polygon[0], polygon[1], polygon[2]}};
  const Vec3 normal = newell_normal(points, polygon);
  if (normal.norm() == 0) return fan(polygon);
  // A 2D frame in the polygon's plane, counter-clockwise about its normal.
  const Vec3 nz = normal.normalized();
  const Vec3 nx = (std::abs(nz.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(nz).normalized();
  const Vec3 ny = nz.cross(nx);
  std::vector<Eigen::Vector2d> p2(n);
  for (size_t i = 0; i < n; ++i) p2[i] = {points[polygon[i]].dot(nx), points[polygon[i]].dot(ny)};

  std::vector<int> ring(n);
  for (size_t i = 0; i < n; ++i) ring[i] = static_cast<int>(i);
  std::vector<std::array<int, 3>> out;
  // Ear clipping: cut a convex corner whose triangle holds no other ring vertex.
  size_t guard = 0;
  while (ring.size() > 3 && guard++ < 2 * n * n) {
    bool clipped = false;
    for (size_t i = 0; i < ring.size(); ++i) {
      const int a = ring[(i + ring.size() - 1) % ring.size()], b = ring[i],
                c = ring[(i + 1) % ring.size()];
      if (cross2(p2[a], p2[b], p2[c]) <= 0) continue;
      bool empty = true;
      for (int q : ring)
        if (q != a && q != b && q != c && in_triangle(p2[q], p2[a], p2[b], p2[c])) {
          empty = false;
          break;
        }
      if (!empty) continue;
      out.push_back({polygon[a], polygon[b], polygon[c]});
      ring.erase(ring.begin() + i);
      clipped = true;
      break;
    }
    if (!clipped) return fan(polygon);  // not a simple polygon
  }
  out.push_back({polygon[ring[0]], polygon[ring[1]], polygon[ring[2]]});
  return out;
}

CleanSoup clean_soup(const RawMesh& raw) {
  CleanSoup soup;
  // Weld bit-identical positions (first occurrence wins, so the order is deterministic).
  std::map<std::array<double, 3>, int> first_at;
  std::vector<int> weld(raw.points.size());
  std::vector<Vec3> welded;
  for (size_t i = 0; i < raw.points.size(); ++i) {
    const Vec3& p = raw.points[i];
    const auto [it, fresh] = first_at.emplace(std::array<double, 3>{p.x(), p.y(), p.z()},
                                              static_cast<int>(welded.size()));
    if (fresh) welded.push_back(p); else ++soup.welded_vertices;
    weld[i] = it->second;
  }
  std::vector<std::array<int, 3>> tris;
  for (const auto& poly : raw.polygons) {
    std::vector<int> w;
    for (int v : poly) w.push_back(weld[v]);
    if (w.size() > 3) ++soup.polygons_triangulated;
    for (const auto& t : triangulate_polygon(welded, w)) {
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
        ++soup.dropped_faces;
        continue;
      }
      tris.push_back(t);
    }
  }
  // Keep only referenced vertices, renumbered in first-use order.
  std::vector<int> remap(welded.size(), -1);
  for (auto& t : tris)
    for (int& v : t) {
      if (remap[v] < 0) {
        remap[v] = static_cast<int>(soup.points.size());
        soup.points.push_back(welded[v]);
      }
      v = remap[v];
    }
  soup.unreferenced_vertices = static_cast<int>(welded.size() - soup.points.size());
  soup.triangles = std::move(tris);
  return soup;
}

}  // namespace ropenet
