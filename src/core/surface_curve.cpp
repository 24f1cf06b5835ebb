#include "ropenet/core/surface_curve.h"

#include <algorithm>
#include <cmath>

namespace ropenet {
namespace {

// The other face of the edge under segment i, if the segment runs along a mesh edge.
int face_across_segment(const TriMesh& mesh, const MeshAdjacency& adj, const SurfaceCurve& c,
                        int i) {
  const int f = c.faces[i];
  for (int k = 0; k < 3; ++k) {
    const Vec3 a = mesh.corner(f, k), b = mesh.corner(f, (k + 1) % 3);
    const double len = (b - a).norm();
    const double tol = 1e-9 * std::max(len, 1e-300);
    if (std::sqrt(squared_distance_to_segment(c.points[i], a, b)) <= tol &&
        std::sqrt(squared_distance_to_segment(c.points[i + 1], a, b)) <= tol)
      return adj.face_across(f, k);
  }
  return -1;
}

}  // namespace

std::vector<double> arc_lengths(const SurfaceCurve& c) {
  std::vector<double> arc(c.points.size(), 0.0);
  for (size_t i = 1; i < c.points.size(); ++i) arc[i] = arc[i - 1] + (c.points[i] - c.points[i - 1]).norm();
  return arc;
}

std::pair<int, double> segment_at_arc(const SurfaceCurve& c, const std::vector<double>& arc, double s) {
  const int n = c.num_segments();
  const double total = arc.back();
  if (n == 0) return {0, 0.0};
  if (c.closed && total > 0) {
    s = std::fmod(s, total);
    if (s < 0) s += total;
  }
  s = std::clamp(s, 0.0, total);
  const int i = std::clamp(int(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin()) - 1, 0, n - 1);
  const double len = arc[i + 1] - arc[i];
  return {i, len > 0 ? std::clamp((s - arc[i]) / len, 0.0, 1.0) : 0.0};
}

Vec3 point_at_arc(const SurfaceCurve& c, const std::vector<double>& arc, double s) {
  const auto [i, t] = segment_at_arc(c, arc, s);
  return c.points[i] + t * (c.points[i + 1] - c.points[i]);
}

std::vector<Vec3> smoothed_tangents(const SurfaceCurve& c, double reach) {
  const std::vector<double> arc = arc_lengths(c);
  const int n = c.num_segments();
  const double r = c.closed ? std::min(reach, 0.25 * arc.back()) : reach;
  std::vector<Vec3> t(n);
  for (int i = 0; i < n; ++i) {
    const double mid = 0.5 * (arc[i] + arc[i + 1]);
    t[i] = point_at_arc(c, arc, mid + r) - point_at_arc(c, arc, mid - r);
    if (t[i].norm() == 0) t[i] = c.points[i + 1] - c.points[i];
  }
  return t;
}

CurveFaceIndex::CurveFaceIndex(const TriMesh& mesh, const MeshAdjacency& adj,
                               const std::vector<const SurfaceCurve*>& curves)
    : by_face_(mesh.num_faces()) {
  for (int c = 0; c < static_cast<int>(curves.size()); ++c) {
    const SurfaceCurve& curve = *curves[c];
    for (int s = 0; s < curve.num_segments(); ++s) {
      by_face_[curve.faces[s]].push_back({c, s});
      const int other = face_across_segment(mesh, adj, curve, s);
      if (other >= 0) by_face_[other].push_back({c, s});
    }
  }
}

SegmentApproach segment_approach(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  // Closest points of two segments (Ericson §5.1.9), clamped to both.
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 1e-300 && e <= 1e-300) {
  } else if (a <= 1e-300) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-300) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return {s, t, (p0 + s * d1 - (q0 + t * d2)).norm()};
}

std::vector<Vec3> curve_crossings(const TriMesh& mesh, const MeshAdjacency& adj,
                                  const SurfaceCurve& a, const SurfaceCurve& b, double tol) {
  return curve_crossings(mesh, adj, a, CurveFaceIndex(mesh, adj, {&b}), 0, b, tol);
}

std::vector<int> curves_sharing_faces(const TriMesh& mesh, const MeshAdjacency& adj, const SurfaceCurve& a,
                                      const CurveFaceIndex& index) {
  std::vector<int> out;
  for (int s = 0; s < a.num_segments(); ++s) {
    const int other = face_across_segment(mesh, adj, a, s);
    for (int f : {a.faces[s], other})
      if (f >= 0)
        for (const auto& e : index.in_face(f)) out.push_back(e.curve);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<Vec3> curve_crossings(const TriMesh& mesh, const MeshAdjacency& adj, const SurfaceCurve& a,
                                  const CurveFaceIndex& index, int b_id, const SurfaceCurve& b, double tol) {
  std::vector<Vec3> out;
  for (int s = 0; s < a.num_segments(); ++s) {
    std::vector<int> faces = {a.faces[s]};
    const int other = face_across_segment(mesh, adj, a, s);
    if (other >= 0) faces.push_back(other);
    for (int f : faces)
      for (const auto& e : index.in_face(f)) {
        if (e.curve != b_id) continue;
        const auto ap = segment_approach(a.points[s], a.points[s + 1], b.points[e.segment],
                                         b.points[e.segment + 1]);
        if (ap.distance > tol) continue;
        const Vec3 p = a.points[s] + ap.s * (a.points[s + 1] - a.points[s]);
        const bool seen = std::any_of(out.begin(), out.end(),
                                      [&](const Vec3& q) { return (q - p).norm() <= 1e3 * tol; });
        if (!seen) out.push_back(p);
      }
  }
  return out;
}

bool curve_crosses_any(const TriMesh& mesh, const MeshAdjacency& adj, const SurfaceCurve& c,
                       const CurveFaceIndex& index, const std::vector<const SurfaceCurve*>& indexed,
                       double tol) {
  for (int s = 0; s < c.num_segments(); ++s) {
    const int other = face_across_segment(mesh, adj, c, s);
    for (int f : {c.faces[s], other}) {
      if (f < 0) continue;
      for (const auto& e : index.in_face(f)) {
        const SurfaceCurve& d = *indexed[e.curve];
        if (segment_approach(c.points[s], c.points[s + 1], d.points[e.segment], d.points[e.segment + 1])
                .distance <= tol)
          return true;
      }
    }
  }
  return false;
}

bool curve_self_intersects(const TriMesh& mesh, const MeshAdjacency& adj, const SurfaceCurve& c,
                           double tol) {
  const CurveFaceIndex index(mesh, adj, {&c});
  const int n = c.num_segments();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto& entries = index.in_face(f);
    for (size_t i = 0; i < entries.size(); ++i)
      for (size_t j = i + 1; j < entries.size(); ++j) {
        const int s = entries[i].segment, t = entries[j].segment;
        const int gap = std::abs(s - t);
        if (gap <= 1 || (c.closed && gap == n - 1)) continue;  // neighbours share a point
        const auto ap = segment_approach(c.points[s], c.points[s + 1], c.points[t], c.points[t + 1]);
        if (ap.distance <= tol) return true;
      }
  }
  return false;
}

}  // namespace ropenet
