// Empty digons: two rope edges between the same two knots bounding a face of the net with
// nothing inside. Tightened, the two ropes fall onto one another (homotopic with the same ends)
// and both knots are left with two ropes pulling one way. Contracting such a face merges its two
// knots into one knot of degree four; the Euler characteristic, and so the surface the net
// wraps, is unchanged (V − 1, E − 2, F − 1). docs/decisions/012-empty-digons-and-fallen-loops.md.
#include "network/detail/digons.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "ropenet/core/shortest_rope.h"

namespace ropenet {
namespace {

int rot_index(const RopeGraph& g, int knot, HalfEdgeRef h) {
  for (int i = 0; i < 4; ++i)
    if (g.rotation[knot][i] == h) return i;
  return -1;
}

HalfEdgeRef opposite_end(HalfEdgeRef h) { return {h.edge, 1 - h.end}; }
int knot_of(const RopeGraph& g, HalfEdgeRef h) { return g.edges[h.edge].ends[h.end]; }

// The polyline of a half-edge, walked away from its knot.
Polyline leaving(const RopeGraph& g, HalfEdgeRef h) {
  const Polyline& p = g.edges[h.edge].polyline;
  return h.end == 0 ? p : reversed(p);
}

// Point at arc length s along `line`, and the points before it (first part) / after it.
void split_at(const Polyline& line, double s, Polyline& before, Polyline& after, Vec3& at) {
  double acc = 0;
  before = {line.front()};
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const double seg = (line[i + 1] - line[i]).norm();
    if (acc + seg >= s) {
      const double t = seg > 0 ? (s - acc) / seg : 0;
      at = line[i] + t * (line[i + 1] - line[i]);
      before.push_back(at);
      after = {at};
      for (size_t j = i + 1; j < line.size(); ++j) after.push_back(line[j]);
      return;
    }
    acc += seg;
    before.push_back(line[i + 1]);
  }
  at = line.back();
  after = {at, line.back()};
}

// A face of two half-edges: h from knot a along an edge to b, then the next half-edge at b.
struct Digon {
  int a = -1, b = -1;
  HalfEdgeRef from_a;  // the digon's first edge, leaving a
  HalfEdgeRef from_b;  // its second edge, leaving b
};

std::vector<Digon> find_digons(const RopeGraph& g) {
  std::vector<Digon> out;
  for (int k = 0; k < g.num_nodes(); ++k)
    for (int i = 0; i < 4; ++i) {
      const HalfEdgeRef h = g.rotation[k][i];
      const HalfEdgeRef arrive = opposite_end(h);
      const int b = knot_of(g, arrive);
      if (b == k) continue;
      const int j = rot_index(g, b, arrive);
      const HalfEdgeRef next = g.rotation[b][(j + 1) % 4];
      if (next.edge == h.edge || knot_of(g, opposite_end(next)) != k) continue;
      const int back = rot_index(g, k, opposite_end(next));
      if (g.rotation[k][(back + 1) % 4] != h) continue;
      if (k < b) out.push_back({k, b, h, next});
    }
  return out;
}

int edges_between(const RopeGraph& g, int a, int b) {
  int n = 0;
  for (const RopeEdge& e : g.edges) n += (e.ends[0] == a && e.ends[1] == b) || (e.ends[0] == b && e.ends[1] == a);
  return n;
}

// Removes the given edges and knots (no remaining edge or rotation may refer to them),
// renumbering the rest in order.
void remove(RopeGraph& g, std::vector<int> edges, std::vector<int> knots) {
  std::vector<int> edge_map(g.edges.size(), -1), knot_map(g.nodes.size(), -1);
  std::vector<RopeEdge> kept_edges;
  for (size_t e = 0; e < g.edges.size(); ++e)
    if (std::find(edges.begin(), edges.end(), static_cast<int>(e)) == edges.end()) {
      edge_map[e] = static_cast<int>(kept_edges.size());
      kept_edges.push_back(std::move(g.edges[e]));
    }
  std::vector<Vec3> kept_nodes;
  std::vector<std::array<HalfEdgeRef, 4>> kept_rotation;
  for (size_t k = 0; k < g.nodes.size(); ++k)
    if (std::find(knots.begin(), knots.end(), static_cast<int>(k)) == knots.end()) {
      knot_map[k] = static_cast<int>(kept_nodes.size());
      kept_nodes.push_back(g.nodes[k]);
      kept_rotation.push_back(g.rotation[k]);
    }
  g.edges = std::move(kept_edges);
  g.nodes = std::move(kept_nodes);
  g.rotation = std::move(kept_rotation);
  for (auto& r : g.rotation)
    for (HalfEdgeRef& h : r) h.edge = edge_map[h.edge];
  for (RopeEdge& e : g.edges)
    for (int& k : e.ends) k = knot_map[k];
}

void contract(RopeGraph& g, const Digon& d) {
  // Merge at the middle of the shorter of the two edges.
  const HalfEdgeRef route = polyline_length(g.edges[d.from_a.edge].polyline) <=
                                    polyline_length(g.edges[d.from_b.edge].polyline)
                                ? d.from_a
                                : opposite_end(d.from_b);  // also leaving a
  const Polyline path = leaving(g, route);
  Polyline to_mid, from_mid;
  Vec3 mid;
  split_at(path, 0.5 * polyline_length(path), to_mid, from_mid, mid);
  // Rotation at a: (digon edge in, digon edge out, a1, a2), with next(from_b's far end) = from_a.
  const int ia = rot_index(g, d.a, d.from_a);
  const int ib = rot_index(g, d.b, d.from_b);
  const HalfEdgeRef a1 = g.rotation[d.a][(ia + 1) % 4], a2 = g.rotation[d.a][(ia + 2) % 4];
  const HalfEdgeRef b1 = g.rotation[d.b][(ib + 1) % 4], b2 = g.rotation[d.b][(ib + 2) % 4];
  // The other ropes now run on to the merged knot along the route.
  auto extend = [&](HalfEdgeRef h, const Polyline& tail_from_knot) {
    Polyline& p = g.edges[h.edge].polyline;
    const Polyline& ext = tail_from_knot;  // from the old knot to mid
    if (h.end == 0) {
      Polyline out = reversed(ext);
      out.insert(out.end(), p.begin() + 1, p.end());
      p = std::move(out);
    } else {
      p.insert(p.end(), ext.begin() + 1, ext.end());
    }
  };
  for (HalfEdgeRef h : {a1, a2}) extend(h, to_mid);
  for (HalfEdgeRef h : {b1, b2}) extend(h, reversed(from_mid));
  // Contracting keeps the cyclic order round the pair: b's ropes then a's.
  const int m = d.a;
  g.nodes[m] = mid;
  const std::array<HalfEdgeRef, 4> rot = {b1, b2, a1, a2};
  for (HalfEdgeRef h : {b1, b2}) g.edges[h.edge].ends[h.end] = m;
  g.rotation[m] = rot;
  remove(g, {d.from_a.edge, d.from_b.edge}, {d.b});
}

// Two ropes leaving the same knot for the same other knot, shortened between their (fixed)
// knots: the farthest either gets from the other. Small when they fall together.
double shortened_apart(const RopeGraph& g, HalfEdgeRef first, HalfEdgeRef second, const SurfaceDistance& distance,
                       const ShortenOptions& opt) {
  Polyline p = leaving(g, first), q = leaving(g, second);
  for (Vec3& x : p) x = distance.push_out(x, opt.clearance);
  for (Vec3& x : q) x = distance.push_out(x, opt.clearance);
  shorten_between_fixed_ends(distance, p, opt);
  shorten_between_fixed_ends(distance, q, opt);
  double apart = 0;
  for (const Vec3& x : p) apart = std::max(apart, std::sqrt(squared_distance_to_polyline(x, q)));
  for (const Vec3& x : q) apart = std::max(apart, std::sqrt(squared_distance_to_polyline(x, p)));
  return apart;
}

double shortened_apart(const RopeGraph& g, const Digon& d, const SurfaceDistance& distance,
                       const ShortenOptions& opt) {
  return shortened_apart(g, d.from_a, opposite_end(d.from_b), distance, opt);
}

// No third rope joins its knots (merging would leave a loop at the knot) and its ropes,
// shortened, come within `together`.
bool falls_together(const RopeGraph& g, const Digon& d, const SurfaceDistance& distance, const ShortenOptions& opt,
                    double together) {
  return edges_between(g, d.a, d.b) == 2 && shortened_apart(g, d, distance, opt) <= together;
}

// A digon whose two ropes fall together, or nullopt.
std::optional<Digon> next_to_merge(const RopeGraph& g, const SurfaceDistance& distance, const ShortenOptions& opt,
                                   double together) {
  if (g.num_nodes() <= 2) return std::nullopt;
  for (const Digon& d : find_digons(g))
    if (falls_together(g, d, distance, opt, together)) return d;
  return std::nullopt;
}

// A closed curve of the net cut by just two knots: two ropes between knots a and b, each knot
// crossed straight through (the two ropes opposite in its rotation). `from_a` leave a.
struct TwoRopeLoop {
  int a = -1, b = -1;
  std::array<HalfEdgeRef, 2> from_a;
};

std::vector<TwoRopeLoop> find_two_rope_loops(const RopeGraph& g) {
  std::vector<TwoRopeLoop> out;
  for (int k = 0; k < g.num_nodes(); ++k)
    for (int i = 0; i < 2; ++i) {
      const HalfEdgeRef h = g.rotation[k][i], across = g.rotation[k][i + 2];
      if (h.edge == across.edge) continue;
      const int b = knot_of(g, opposite_end(h));
      if (b <= k || knot_of(g, opposite_end(across)) != b) continue;
      const int j = rot_index(g, b, opposite_end(h));
      if (g.rotation[b][(j + 2) % 4] != opposite_end(across)) continue;
      out.push_back({k, b, {h, across}});
    }
  return out;
}

// Joins the two ropes left at a knot crossed by a dropped loop into one rope through it: the
// rope of `keep` runs on along that of `join`. `keep` and `join` leave the knot.
void join_through(RopeGraph& g, HalfEdgeRef keep, HalfEdgeRef join) {
  const HalfEdgeRef keep_far = opposite_end(keep), join_far = opposite_end(join);
  const int from = knot_of(g, keep_far), to = knot_of(g, join_far);
  Polyline line = reversed(leaving(g, keep));  // from `from` to the knot
  const Polyline on = leaving(g, join);
  line.insert(line.end(), on.begin() + 1, on.end());
  RopeEdge& e = g.edges[keep.edge];
  e.ends = {from, to};
  e.polyline = std::move(line);
  // The far ends now see this edge: `from` its start, `to` its end (both, for a loop).
  for (HalfEdgeRef& r : g.rotation[from])
    if (r == keep_far) r = {keep.edge, 0};
  for (HalfEdgeRef& r : g.rotation[to])
    if (r == join_far) r = {keep.edge, 1};
}

// Drops the loop: both its ropes go, and each of its knots becomes a plain stretch of the curve
// that crossed there. Nothing if a knot's other two ropes are one rope (a loop at the knot: it
// would be left a closed rope without a knot) or the net would come apart.
bool drop_loop(RopeGraph& g, const TwoRopeLoop& loop) {
  RopeGraph out = g;
  std::vector<int> joined;
  for (int end = 0; end < 2; ++end) {
    const int k = end == 0 ? loop.a : loop.b;
    const HalfEdgeRef on_loop = end == 0 ? loop.from_a[0] : opposite_end(loop.from_a[0]);
    const int i = rot_index(out, k, on_loop);
    const HalfEdgeRef keep = out.rotation[k][(i + 1) % 4], join = out.rotation[k][(i + 3) % 4];
    if (keep.edge == join.edge) return false;
    join_through(out, keep, join);
    joined.push_back(join.edge);
  }
  remove(out, {loop.from_a[0].edge, loop.from_a[1].edge, joined[0], joined[1]}, {loop.a, loop.b});
  if (out.num_nodes() == 0 || connected_components(out) != 1) return false;
  g = std::move(out);
  return true;
}

}  // namespace

int digons_falling_together(const RopeGraph& g, const SurfaceDistance& distance, const ShortenOptions& opt,
                            double together) {
  int n = 0;
  for (const Digon& d : find_digons(g)) n += falls_together(g, d, distance, opt, together);
  return n;
}

int contract_empty_digons(RopeGraph& g, const SurfaceDistance& distance, const ShortenOptions& opt, double together) {
  int merged = 0;
  // Merging renumbers the knots and may make new digons (three ropes between two knots become
  // two): search again after each.
  while (const auto d = next_to_merge(g, distance, opt, together)) {
    contract(g, *d);
    ++merged;
  }
  return merged;
}

}  // namespace ropenet

namespace ropenet {

int drop_loops_falling_together(RopeGraph& g, const SurfaceDistance& distance, const ShortenOptions& opt,
                                double together) {
  int dropped = 0;
  // Dropping renumbers the knots and edges: search again after each.
  for (bool again = true; again;) {
    again = false;
    for (const TwoRopeLoop& loop : find_two_rope_loops(g))
      if (edges_between(g, loop.a, loop.b) == 2 &&
          shortened_apart(g, loop.from_a[0], loop.from_a[1], distance, opt) <= together && drop_loop(g, loop)) {
        ++dropped;
        again = true;
        break;
      }
  }
  return dropped;
}

}  // namespace ropenet
