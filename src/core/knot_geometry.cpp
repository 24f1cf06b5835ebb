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

double largest_angular_gap(const std::vector<Vec3>& directions, const Vec3& normal) {
  const Vec3 n = normal.normalized();
  const Vec3 x = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
  const Vec3 y = n.cross(x);
  std::vector<double> angle;
  for (const Vec3& d : directions) {
    const Vec3 t = d - d.dot(n) * n;
    if (t.norm() > 1e-12) angle.push_back(std::atan2(t.dot(y), t.dot(x)));
  }
  if (angle.size() < 2) return 2 * M_PI;
  std::sort(angle.begin(), angle.end());
  double widest = angle.front() + 2 * M_PI - angle.back();
  for (size_t i = 1; i < angle.size(); ++i) widest = std::max(widest, angle[i] - angle[i - 1]);
  return widest;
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

namespace {

// Tangent-plane frame (x, y) about the unit normal n.
std::pair<Vec3, Vec3> tangent_frame(const Vec3& n) {
  const Vec3 x = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
  return {x, n.cross(x)};
}

// True if the directions, taken in this order and projected to the plane of the unit normal
// n, turn once round counter-clockwise; directions within `tie_angle` of each other may be
// taken in either order. False if one has no tangential part.
bool projections_turn_once(const std::vector<Vec3>& directions, const Vec3& n, double tie_angle) {
  const auto [x, y] = tangent_frame(n);
  std::vector<double> angle;
  for (const Vec3& d : directions) {
    const Vec3 t = d - d.dot(n) * n;
    if (t.norm() < 1e-12) return false;
    angle.push_back(std::atan2(t.dot(y), t.dot(x)));
  }
  // Counter-clockwise steps from each to the next; in the right order they add up to one
  // turn. A step just short of a full turn is a tie taken the other way round.
  double turn = 0;
  const size_t m = angle.size();
  for (size_t i = 0; i < m; ++i) {
    double step = std::fmod(angle[(i + 1) % m] - angle[i] + 4 * M_PI, 2 * M_PI);
    if (step > 2 * M_PI - tie_angle) step -= 2 * M_PI;
    turn += step;
  }
  return std::abs(turn - 2 * M_PI) < 1e-6;
}

// A rope that leaves its knot rising at least this much more steeply (in n · u) than every
// other rope there passes over them in the air: at the knot's edge, about three rope
// diameters out (the knot size is 6 r), it is a rope's diameter above them.
constexpr double kOverRise = 1.0 / 3;

// The layout rule on directions: they turn once round in this order, or one of them rises
// over all the others (kOverRise) and the others do. A rope leaving into the air, to a spout
// or across a hollow, leaves the top of the knot's body in its place in the tie and may then
// cross over its neighbours without touching them, so where its projection falls among
// theirs says nothing about the tie (docs/decisions/019-layout-rules.md).
bool turns_once(const std::vector<Vec3>& directions, const Vec3& n, double tie_angle) {
  if (projections_turn_once(directions, n, tie_angle)) return true;
  for (size_t i = 0; i < directions.size(); ++i) {
    const double rise = directions[i].normalized().dot(n);
    bool over_all = true;
    std::vector<Vec3> others;
    for (size_t j = 0; j < directions.size(); ++j) {
      if (j == i) continue;
      over_all = over_all && rise - directions[j].normalized().dot(n) >= kOverRise;
      others.push_back(directions[j]);
    }
    if (over_all && projections_turn_once(others, n, tie_angle)) return true;
  }
  return false;
}

bool touching(const RopeGraph& graph, int edge, double touch_length) {
  if (edge < 0 || edge >= graph.num_edges()) return false;  // a malformed file's rotation
  const RopeEdge& e = graph.edges[edge];
  return e.ends[0] != e.ends[1] && polyline_length(e.polyline) <= touch_length;
}

}  // namespace

bool geometry_allows_rotation(const RopeGraph& graph, int node, const Vec3& normal, double reach,
                              const std::array<HalfEdgeRef, 4>& rotation, double tie_angle) {
  if (normal.norm() == 0) return false;
  std::vector<Vec3> directions;
  for (const HalfEdgeRef& h : rotation) directions.push_back(halfedge_direction(graph, h, reach));
  return turns_once(directions, normal.normalized(), tie_angle);
}

std::vector<int> knot_bunch(const RopeGraph& graph, int node, double touch_length) {
  std::vector<int> bunch{node};
  if (touch_length <= 0 || graph.rotation.size() != graph.nodes.size()) return bunch;
  for (size_t i = 0; i < bunch.size(); ++i)
    for (const HalfEdgeRef& h : graph.rotation[bunch[i]]) {
      if (h.end < 0 || h.end > 1 || !touching(graph, h.edge, touch_length)) continue;
      const int other = graph.edges[h.edge].ends[1 - h.end];
      if (std::find(bunch.begin(), bunch.end(), other) == bunch.end())
        bunch.push_back(other);
    }
  return bunch;
}

std::vector<HalfEdgeRef> bunch_rotation(const RopeGraph& graph, const std::vector<int>& bunch, double touch_length) {
  std::vector<HalfEdgeRef> merged(graph.rotation[bunch[0]].begin(), graph.rotation[bunch[0]].end());
  std::vector<int> in{bunch[0]};
  std::vector<int> tree_edges;
  // The same breadth-first walk as knot_bunch: each knot joins across the edge that found it.
  for (size_t i = 0; i < in.size(); ++i)
    for (const HalfEdgeRef& h : graph.rotation[in[i]]) {
      if (h.end < 0 || h.end > 1 || !touching(graph, h.edge, touch_length)) continue;
      const int other = graph.edges[h.edge].ends[1 - h.end];
      if (std::find(in.begin(), in.end(), other) != in.end()) continue;
      in.push_back(other);
      tree_edges.push_back(h.edge);
      const std::array<HalfEdgeRef, 4>& far = graph.rotation[other];
      const HalfEdgeRef back{h.edge, 1 - h.end};
      int at = 0;
      while (at < 4 && far[at] != back) ++at;
      if (at == 4) continue;  // a rotation not listing its own half-edge: nothing to merge
      std::vector<HalfEdgeRef> insert;
      for (int j = 1; j < 4; ++j) insert.push_back(far[(at + j) % 4]);
      const auto pos = std::find(merged.begin(), merged.end(), h);
      if (pos == merged.end()) continue;
      merged.insert(merged.erase(pos), insert.begin(), insert.end());
    }
  // Ropes inside the bunch (its other touching edges) leave it nowhere.
  std::vector<HalfEdgeRef> outer;
  for (const HalfEdgeRef& h : merged) {
    const bool inside = touching(graph, h.edge, touch_length) &&
                        std::find(in.begin(), in.end(), graph.edges[h.edge].ends[0]) != in.end() &&
                        std::find(in.begin(), in.end(), graph.edges[h.edge].ends[1]) != in.end();
    if (!inside) outer.push_back(h);
  }
  return outer;
}

bool layout_allowed(const RopeGraph& graph, int node, double touch_length,
                    const std::function<Vec3(const Vec3&)>& normal_at, double reach, double tie_angle) {
  if (graph.rotation.size() != graph.nodes.size()) return true;
  const std::vector<int> bunch = knot_bunch(graph, node, touch_length);
  if (bunch.size() == 1)
    return geometry_allows_rotation(graph, node, normal_at(graph.nodes[node]), reach, graph.rotation[node], tie_angle);
  Vec3 centre = Vec3::Zero();
  for (int k : bunch) centre += graph.nodes[k];
  centre /= static_cast<double>(bunch.size());
  double radius = 0;
  for (int k : bunch) radius = std::max(radius, (graph.nodes[k] - centre).norm());
  const Vec3 normal = normal_at(centre);
  if (normal.norm() == 0) return false;
  std::vector<Vec3> directions;
  for (const HalfEdgeRef& h : bunch_rotation(graph, bunch, touch_length)) {
    if (h.edge < 0 || h.edge >= graph.num_edges() || h.end < 0 || h.end > 1) return false;
    const RopeEdge& e = graph.edges[h.edge];
    const Polyline line = h.end == 0 ? e.polyline : reversed(e.polyline);
    // The first point `reach` beyond the bunch, seen from its centre (else the far end).
    const double out = radius + reach;
    Vec3 p = line.back();
    bool leaves = false;
    for (size_t i = 1; i < line.size(); ++i) {
      if ((line[i] - centre).norm() < out) continue;
      // Where the segment leaves the ball of radius `out` (its start is inside it).
      const Vec3 a = line[i - 1], d = line[i] - line[i - 1];
      const double dd = d.squaredNorm(), ad = (a - centre).dot(d), aa = (a - centre).squaredNorm() - out * out;
      const double t = dd > 0 ? (-ad + std::sqrt(std::max(0.0, ad * ad - dd * aa))) / dd : 1;
      p = a + std::clamp(t, 0.0, 1.0) * d;
      leaves = true;
      break;
    }
    // A rope between two knots of the bunch that never gets beyond it (longer than a touching
    // edge, but curled up in the bunch) leaves it nowhere either: both its ends are skipped.
    const bool inside = std::find(bunch.begin(), bunch.end(), e.ends[1 - h.end]) != bunch.end();
    if (!leaves && inside) continue;
    directions.push_back(p - centre);
  }
  return turns_once(directions, normal.normalized(), tie_angle);
}

bool same_cyclic_order(const std::array<HalfEdgeRef, 4>& a, const std::array<HalfEdgeRef, 4>& b) {
  const int shift = rotation_index(b, a[0]);
  if (shift < 0) return false;
  for (int i = 0; i < 4; ++i)
    if (a[i] != b[(shift + i) % 4]) return false;
  return true;
}

}  // namespace ropenet
