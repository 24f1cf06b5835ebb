// Bounding-volume hierarchy over the triangles of a mesh: closest point, exact generalized
// winding number (Jacobson et al. 2013, evaluated hierarchically), and segment queries.
// Plain C++ and Eigen, so validation and later stages need no CGAL for these queries.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "ropenet/core/mesh.h"
#include "ropenet/core/polyline.h"

namespace ropenet {

class TriangleTree {
 public:
  /// Builds the tree; the mesh is copied (positions and faces only).
  explicit TriangleTree(const TriMesh& mesh);

  struct Closest {
    int face = -1;
    Vec3 point = Vec3::Zero();
    double squared_distance = 0;
  };
  /// Nearest point of the surface to p.
  Closest closest_point(const Vec3& p) const;
  double distance(const Vec3& p) const;

  /// Faces within `radius` of p (their nearest points), in increasing face order.
  std::vector<int> faces_within(const Vec3& p, double radius) const;

  /// Generalized winding number at p: 1 inside a closed outward-oriented surface, 0 outside,
  /// fractional near holes. Exact up to rounding: a subtree whose box does not contain p is
  /// replaced by the fan that closes its boundary, which has the same winding number there.
  double winding_number(const Vec3& p) const;
  bool inside(const Vec3& p) const { return winding_number(p) > 0.5; }

  struct Hit {
    int face = -1;
    double t = 0;  ///< parameter along the segment, in [0, 1]
  };
  /// First intersection of segment [a, b] with the surface, if any.
  std::optional<Hit> first_intersection(const Vec3& a, const Vec3& b) const;
  /// Whether segment [a, b] meets the surface anywhere (first_intersection's test, stopped at
  /// the first triangle met).
  bool segment_meets_surface(const Vec3& a, const Vec3& b) const;

  const TriMesh& mesh() const { return mesh_; }
  const Box3& box() const { return nodes_.front().box; }

 private:
  struct Node {
    Box3 box;
    int first = 0, count = 0;   ///< leaf: triangles order_[first, first + count)
    int left = -1, right = -1;  ///< inner node children
    int cap_first = 0, cap_count = 0;  ///< boundary half-edges of the subtree, in caps_
    Vec3 cap_center = Vec3::Zero();    ///< apex of the closing fan, inside box
  };
  int build(int first, int count, const std::vector<Vec3>& centroids);
  void build_caps(int node);
  double winding_rec(int node, const Vec3& p) const;
  void closest_rec(int node, const Vec3& p, Closest& best, int& slot) const;
  void within_rec(int node, const Vec3& p, double r2, std::vector<int>& out) const;

  TriMesh mesh_;
  std::vector<int> order_;
  std::vector<std::array<Vec3, 3>> corners_;  ///< of face order_[i], at i: a leaf's, side by side
  std::vector<Node> nodes_;
  std::vector<std::array<int, 2>> caps_;  ///< boundary half-edges (a, b) per node range
};

/// The polyline densified to `step` with every added point moved onto the nearest surface
/// point, so chords that cut corners wrap them instead; its own points are kept.
Polyline lay_on_surface(const TriangleTree& tree, const Polyline& line, double step);

/// Closest point on triangle (a, b, c) to p.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);
/// Signed solid angle of triangle (a, b, c) seen from p (van Oosterom & Strackee 1983).
double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p);

}  // namespace ropenet
