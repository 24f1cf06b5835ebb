#include "ropenet/core/knot_geometry.h"

#include <algorithm>
#include <cmath>

namespace ropenet {

Vec3 point_at_arc_length(const Polyline& line, double s) {
  if (line.empty()) return Vec3::Zero();
  for (size_t i = 1; i < line.size(); ++i) {
    const double len = (line[i] - line[i - 1]).norm();
    if (s <= len && len > 0) return line[i - 1] + (line[i] - line[i - 1]) * (s / len);
    s -= len;
  }
  return line.back();
}

Vec3 halfedge_direction(const RopeGraph& graph, HalfEdgeRef h, double reach) {
  const RopeEdge& edge = graph.edges[h.edge];
  const Polyline line = h.end == 0 ? edge.polyline : reversed(edge.polyline);
  const Vec3 start = graph.nodes[edge.ends[h.end]];
  const Vec3 d = point_at_arc_length(line, reach) - start;
  const double len = d.norm();
  return len > 0 ? Vec3(d / len) : Vec3::Zero();
}

Vec3 outward_normal(const TriangleTree& tree, const Vec3& p, double on_surface) {
  const TriangleTree::Closest c = tree.closest_point(p);
  const double dist = std::sqrt(c.squared_distance);
  if (dist > on_surface) {
    const Vec3 away = (p - c.point) / dist;
    return tree.inside(p) ? Vec3(-away) : away;
  }
  // On a vertex or an edge several faces are nearest at once; which one wins would depend on
  // rounding, so their area-weighted mean normal is used.
  const double slack = 1e-7 * tree.box().diagonal();
  Vec3 n = Vec3::Zero();
  for (int f : tree.faces_within(p, dist + slack)) n += face_normal_scaled(tree.mesh(), f);
  return n.norm() > 0 ? Vec3(n.normalized()) : face_normal(tree.mesh(), c.face);
}

std::optional<std::array<HalfEdgeRef, 4>> rotation_from_geometry(const RopeGraph& graph, int node,
                                                                 const Vec3& normal, double reach,
                                                                 double min_angle) {
  std::vector<HalfEdgeRef> around;
  for (int e = 0; e < graph.num_edges(); ++e)
    for (int end = 0; end < 2; ++end)
      if (graph.edges[e].ends[end] == node) around.push_back({e, end});
  if (around.size() != 4 || normal.norm() == 0) return std::nullopt;
  const Vec3 n = normal.normalized();
  const Vec3 x = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
  const Vec3 y = n.cross(x);
  std::array<std::pair<double, int>, 4> angles;
  for (int i = 0; i < 4; ++i) {
    const Vec3 d = halfedge_direction(graph, around[i], reach);
    const Vec3 t = d - d.dot(n) * n;
    if (t.norm() < 1e-12) return std::nullopt;
    angles[i] = {std::atan2(t.dot(y), t.dot(x)), i};
  }
  std::sort(angles.begin(), angles.end());
  for (int i = 0; i < 4; ++i) {
    double gap = angles[(i + 1) % 4].first - angles[i].first;
    if (i == 3) gap += 2 * M_PI;
    if (gap < min_angle) return std::nullopt;
  }
  // Start at the first incident half-edge so the result is canonical.
  int start = 0;
  while (angles[start].second != 0) ++start;
  std::array<HalfEdgeRef, 4> rot;
  for (int i = 0; i < 4; ++i) rot[i] = around[angles[(start + i) % 4].second];
  return rot;
}

int rotation_index(const std::array<HalfEdgeRef, 4>& rot, HalfEdgeRef h) {
  for (int i = 0; i < 4; ++i)
    if (rot[i] == h) return i;
  return -1;
}

bool geometry_allows_rotation(const RopeGraph& graph, int node, const Vec3& normal, double reach,
                              const std::array<HalfEdgeRef, 4>& rotation, double tie_angle) {
  if (normal.norm() == 0) return false;
  const Vec3 n = normal.normalized();
  const Vec3 x = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
  const Vec3 y = n.cross(x);
  std::array<double, 4> angle;
  for (int i = 0; i < 4; ++i) {
    const Vec3 d = halfedge_direction(graph, rotation[i], reach);
    const Vec3 t = d - d.dot(n) * n;
    if (t.norm() < 1e-12) return false;
    angle[i] = std::atan2(t.dot(y), t.dot(x));
  }
  // Counter-clockwise steps from each to the next; in the right order they add up to one
  // turn. A step just short of a full turn is a tie taken the other way round.
  double turn = 0;
  for (int i = 0; i < 4; ++i) {
    double step = std::fmod(angle[(i + 1) % 4] - angle[i] + 4 * M_PI, 2 * M_PI);
    if (step > 2 * M_PI - tie_angle) step -= 2 * M_PI;
    turn += step;
  }
  return std::abs(turn - 2 * M_PI) < 1e-6;
}

bool same_cyclic_order(const std::array<HalfEdgeRef, 4>& a, const std::array<HalfEdgeRef, 4>& b) {
  const int shift = rotation_index(b, a[0]);
  if (shift < 0) return false;
  for (int i = 0; i < 4; ++i)
    if (a[i] != b[(shift + i) % 4]) return false;
  return true;
}

}  // namespace ropenet
