// A curve drawn on a triangle mesh: straight inside each face, its segments each tagged with
// the face they lie in. Key loops, assistant curves and reinforcement loops are such curves.
#pragma once

#include <vector>

#include "ropenet/core/mesh.h"
#include "ropenet/core/polyline.h"

namespace ropenet {

struct SurfaceCurve {
  std::vector<Vec3> points;  ///< on the surface; a closed curve repeats its first point last
  std::vector<int> faces;    ///< faces[i] holds segment points[i] → points[i+1]; a segment that
                             ///< runs along a mesh edge names the face on its left
  bool closed = false;

  int num_segments() const { return static_cast<int>(faces.size()); }
  double length() const { return polyline_length(points); }
  const Polyline& polyline() const { return points; }
};

/// Cumulative arc length at each point (arc[0] = 0, arc.back() = length).
std::vector<double> arc_lengths(const SurfaceCurve& c);
/// Point at arc length s; on a closed curve s wraps around.
Vec3 point_at_arc(const SurfaceCurve& c, const std::vector<double>& arc, double s);
/// Segment index and parameter in [0, 1] at arc length s (wrapping on a closed curve).
std::pair<int, double> segment_at_arc(const SurfaceCurve& c, const std::vector<double>& arc, double s);
/// Tangent at each segment of a closed curve, as the chord between the points `reach` before
/// and after the segment's middle (not unit length). Curves along mesh edges zig-zag by ±60°;
/// this is the direction a rope along them would take.
std::vector<Vec3> smoothed_tangents(const SurfaceCurve& c, double reach);

/// Faces → the (curve, segment) pairs lying in them. A segment along a mesh edge is listed
/// under both faces of that edge, so crossings on edges are found from either side.
class CurveFaceIndex {
 public:
  struct Entry {
    int curve;
    int segment;
  };
  CurveFaceIndex(const TriMesh& mesh, const MeshAdjacency& adj,
                 const std::vector<const SurfaceCurve*>& curves);
  const std::vector<Entry>& in_face(int f) const { return by_face_[f]; }

 private:
  std::vector<std::vector<Entry>> by_face_;
};

/// Points where curves a and b cross or touch (segments in a common face closer than `tol`),
/// with near-duplicates (the same crossing seen from two faces) merged.
std::vector<Vec3> curve_crossings(const TriMesh& mesh, const MeshAdjacency& adj,
                                  const SurfaceCurve& a, const SurfaceCurve& b, double tol = 1e-9);
/// The same, with b found as curve `b_id` of an index built once over many curves (the answer
/// is the same, points in the same order).
std::vector<Vec3> curve_crossings(const TriMesh& mesh, const MeshAdjacency& adj, const SurfaceCurve& a,
                                  const CurveFaceIndex& index, int b_id, const SurfaceCurve& b, double tol = 1e-9);
/// The indexed curves with a segment in a face of a's (or across one of a's segments on an
/// edge), in increasing order: the only ones that can cross it.
std::vector<int> curves_sharing_faces(const TriMesh& mesh, const MeshAdjacency& adj, const SurfaceCurve& a,
                                      const CurveFaceIndex& index);
/// True if curve c crosses or touches any of the `indexed` curves (those `index` was built on).
bool curve_crosses_any(const TriMesh& mesh, const MeshAdjacency& adj, const SurfaceCurve& c,
                       const CurveFaceIndex& index, const std::vector<const SurfaceCurve*>& indexed,
                       double tol = 1e-9);
/// True if the curve crosses or touches itself away from consecutive segments.
bool curve_self_intersects(const TriMesh& mesh, const MeshAdjacency& adj, const SurfaceCurve& c,
                           double tol = 1e-9);

/// Closest points of segments [p0,p1] and [q0,q1]: parameters s, t in [0,1] and distance.
struct SegmentApproach {
  double s = 0, t = 0, distance = 0;
};
SegmentApproach segment_approach(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);

}  // namespace ropenet
