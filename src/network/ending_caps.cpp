#include "network/detail/ending_caps.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include "ropenet/core/aabb_tree.h"
#include "ropenet/core/errors.h"
#include "ropenet/core/face_regions.h"

namespace ropenet::network_detail {
namespace {

// Vertices strictly inside the ending side: all their faces in the region, no cut edge at them.
struct SideGraph {
  std::vector<char> allowed;
  std::vector<std::vector<int>> neighbours;
};

SideGraph side_graph(const TriMesh& mesh, const MeshAdjacency& adj, const std::vector<KeyLoop>& loops,
                     int loop, int side) {
  std::vector<const SurfaceCurve*> curves;
  for (const KeyLoop& l : loops) curves.push_back(&l.curve);
  const auto cut = cut_edges(mesh, curves);
  const auto regions = face_regions(mesh, adj, cut);
  // The region on that side: the most common label among the loop's faces on that side.
  const auto& beside = side > 0 ? loops[loop].left_faces : loops[loop].right_faces;
  std::vector<int> votes(regions.count, 0);
  for (int f : beside) ++votes[regions.label[f]];
  const int region = static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());

  const int nv = mesh.num_vertices();
  SideGraph g;
  g.allowed.assign(nv, 1);
  std::vector<char> touched(nv, 0);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(f, k), w = mesh.F(f, (k + 1) % 3);
      touched[v] = 1;
      if (regions.label[f] != region || cut.count(edge_key(v, w, nv))) g.allowed[v] = g.allowed[w] = 0;
    }
  // Paths run through allowed vertices only, but may start anywhere (at the corners of a
  // node's own face, beside the loop): every vertex lists its allowed neighbours.
  g.neighbours.assign(nv, {});
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(f, k), w = mesh.F(f, (k + 1) % 3);
      if (g.allowed[w]) g.neighbours[v].push_back(w);
      if (g.allowed[v]) g.neighbours[w].push_back(v);
    }
  for (int v = 0; v < nv; ++v) {
    if (!touched[v]) g.allowed[v] = 0;
    std::sort(g.neighbours[v].begin(), g.neighbours[v].end());
    g.neighbours[v].erase(std::unique(g.neighbours[v].begin(), g.neighbours[v].end()), g.neighbours[v].end());
  }
  return g;
}

struct Search {
  std::vector<double> dist;
  std::vector<int> parent;  // −2: a source
};

// Dijkstra from weighted sources over allowed, unblocked vertices.
Search dijkstra(const TriMesh& mesh, const SideGraph& g, const std::vector<std::pair<int, double>>& sources,
                const std::vector<char>& blocked) {
  const int nv = mesh.num_vertices();
  Search s{std::vector<double>(nv, INFINITY), std::vector<int>(nv, -1)};
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> todo;
  for (const auto& [v, d] : sources)
    if (!blocked[v] && d < s.dist[v]) {
      s.dist[v] = d;
      s.parent[v] = -2;
      todo.push({d, v});
    }
  while (!todo.empty()) {
    const auto [d, v] = todo.top();
    todo.pop();
    if (d > s.dist[v]) continue;
    for (int w : g.neighbours[v]) {
      if (blocked[w]) continue;
      const double nd = d + (mesh.vertex(w) - mesh.vertex(v)).norm();
      if (nd < s.dist[w]) {
        s.dist[w] = nd;
        s.parent[w] = v;
        todo.push({nd, w});
      }
    }
  }
  return s;
}

// Where a path leaves a node on the loop: allowed vertices (strictly on the ending side)
// within `radius`, nearest first, whose chord from the node stays out of the object (a chord
// over a thin rim would cut through it), with the chord's length.
std::vector<std::pair<int, double>> attachments(const TriMesh& mesh, const SideGraph& g,
                                                const TriangleTree& tree, const Vec3& p, double radius) {
  std::vector<std::pair<int, double>> near;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (g.allowed[v]) {
      const double d = (mesh.vertex(v) - p).norm();
      if (d <= radius) near.push_back({v, d});
    }
  std::sort(near.begin(), near.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  std::vector<std::pair<int, double>> out;
  for (const auto& [v, d] : near) {
    bool clear = true;
    for (const Vec3& q : densify({p, mesh.vertex(v)}, 0.5e-3))
      if (tree.distance(q) > 0.5e-3 && tree.inside(q)) clear = false;
    if (clear) out.push_back({v, d});
    if (out.size() == 4) break;
  }
  return out;
}

// The vertices from a source to `target` along the search tree.
std::vector<int> trace_back(const Search& s, int target) {
  std::vector<int> path;
  for (int v = target; v >= 0; v = s.parent[v]) {
    path.push_back(v);
    if (s.parent[v] == -2) break;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

// Allowed vertices with a neighbour outside the ending side: where its depth is zero.
std::vector<std::pair<int, double>> rim_of(const TriMesh& mesh, const MeshAdjacency& adj, const SideGraph& g) {
  std::vector<std::pair<int, double>> rim;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (!g.allowed[v]) continue;
    bool on_rim = false;
    for (int f : adj.vertex_faces(v))
      for (int k = 0; k < 3; ++k) on_rim |= !g.allowed[mesh.F(f, k)];
    if (on_rim) rim.push_back({v, 0.0});
  }
  return rim;
}

// Neighbours of knot vertex `v` for connections leading towards `towards` (in any order): as
// many distinct free neighbours, in the same cyclic order around v as the directions to the
// targets, spaced out. Empty if v has too few free neighbours.
std::vector<int> assign_slots(const TriMesh& mesh, const MeshAdjacency& adj, const SideGraph& g, int v,
                              const std::vector<std::pair<int, Vec3>>& towards) {
  const int m = static_cast<int>(towards.size());
  Vec3 normal = Vec3::Zero();
  for (int f : adj.vertex_faces(v)) normal += face_normal_scaled(mesh, f);
  normal.normalize();
  const Vec3 x = (std::abs(normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(normal).normalized();
  const Vec3 y = normal.cross(x);
  auto angle_of = [&](const Vec3& p) {
    const Vec3 d = p - mesh.vertex(v);
    return std::atan2(d.dot(y), d.dot(x));
  };
  std::vector<std::pair<double, int>> ring;  // (angle, vertex)
  for (int w : g.neighbours[v]) ring.push_back({angle_of(mesh.vertex(w)), w});
  const int r = static_cast<int>(ring.size());
  if (r < m) return {};
  std::sort(ring.begin(), ring.end());
  std::vector<std::pair<double, int>> order;  // targets by angle
  for (int t = 0; t < m; ++t) order.push_back({angle_of(towards[t].second), t});
  std::sort(order.begin(), order.end());
  // Target i (by angle) takes ring index offset + ⌊i·r/m⌋; the offset that fits best wins.
  int best_offset = 0;
  double best_cost = INFINITY;
  for (int offset = 0; offset < r; ++offset) {
    double cost = 0;
    for (int i = 0; i < m; ++i) {
      const double a = ring[(offset + i * r / m) % r].first - order[i].first;
      cost += std::abs(std::remainder(a, 2 * M_PI));
    }
    if (cost < best_cost) best_cost = cost, best_offset = offset;
  }
  std::vector<int> slot(m);
  for (int i = 0; i < m; ++i) slot[order[i].second] = ring[(best_offset + i * r / m) % r].second;
  return slot;
}

}  // namespace

namespace {

// How far a knot at vertex v is from balance before its ropes are laid: the unit directions of
// the shortest paths to the nodes (read `reach` along each) summed, along the surface, plus what
// lifts it off (ropes leaving a dent). Eq. (11) at the cap's knot, with one tension.
double cap_knot_pull(const TriMesh& mesh, const MeshAdjacency& adj, const std::vector<Search>& from_node, int v,
                     double reach) {
  Vec3 normal = Vec3::Zero();
  for (int f : adj.vertex_faces(v)) normal += face_normal_scaled(mesh, f);
  normal.normalize();
  Vec3 sum = Vec3::Zero();
  for (const Search& s : from_node) {
    // Walk back towards the node until `reach` from v (or the path ends).
    int w = v;
    while (s.parent[w] >= 0 && (mesh.vertex(w) - mesh.vertex(v)).norm() < reach) w = s.parent[w];
    const Vec3 d = mesh.vertex(w) - mesh.vertex(v);
    if (d.norm() > 0) sum += d.normalized();
  }
  return (sum - sum.dot(normal) * normal).norm() + std::max(0.0, sum.dot(normal));
}

// Among the vertices at least half as deep as the deepest, the one of least pull; ties go to
// the deeper vertex.
template <class Usable>
int balanced_vertex(const TriMesh& mesh, const MeshAdjacency& adj, const SideGraph& g, const Search& depth,
                    double max_depth, const std::vector<Search>& from_node, double reach, Usable usable) {
  int best = -1;
  double best_residual = INFINITY;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (!g.allowed[v] || !usable(v) || !(depth.dist[v] >= 0.5 * max_depth)) continue;
    const double residual = cap_knot_pull(mesh, adj, from_node, v, reach) - 1e-3 * depth.dist[v] / max_depth;
    if (residual < best_residual) best_residual = residual, best = v;
  }
  return best;
}

// The cap of Fig. 14: k − 1 knots, every node joined to one (see the header).
Cap knotted_cap(const TriMesh& mesh, const MeshAdjacency& adj, const TriangleTree& tree,
                const std::vector<KeyLoop>& loops, int loop, int side, const std::vector<Vec3>& points) {
  const int n = static_cast<int>(points.size());
  const std::string which = "ending loop " + std::to_string(loop) + ": ";
  if (n < 2 || n % 2) throw NoNetError(which + "an odd number of nodes cannot be closed");
  const SideGraph g = side_graph(mesh, adj, loops, loop, side);
  const double edge = mean_edge_length(mesh);
  const int room = static_cast<int>(std::count(g.allowed.begin(), g.allowed.end(), 1));
  const std::string detail = " (" + std::to_string(n) + " nodes, loop length " +
                             std::to_string(loops[loop].length).substr(0, 5) + ", " + std::to_string(room) +
                             " vertices on the ending side)";
  std::vector<std::vector<std::pair<int, double>>> attach(n);
  for (int i = 0; i < n; ++i) {
    attach[i] = attachments(mesh, g, tree, points[i], 3 * edge);
    if (attach[i].empty()) throw NoNetError(which + "no room on its ending side for the cap");
  }
  const std::vector<char> none(mesh.num_vertices(), 0);
  std::vector<char> blocked(mesh.num_vertices(), 0);
  auto polyline_of = [&](const Vec3* start, const std::vector<int>& vertices, const Vec3* end) {
    Polyline line;
    if (start) line.push_back(*start);
    for (int v : vertices) line.push_back(mesh.vertex(v));
    if (end) line.push_back(*end);
    return line;
  };
  // Shortest path avoiding every vertex used so far, so the paths of one cap do not touch.
  // When that leaves no way (a crowded cap), the path may run along earlier ones away from
  // the knots, where ropes lying side by side do no harm; near the knots (`keep_clear`) it
  // never may, so every knot keeps four distinct directions.
  Cap cap;
  std::vector<char> keep_clear(mesh.num_vertices(), 0);
  auto route = [&](const std::vector<std::pair<int, double>>& sources, int target) {
    std::vector<char> closed = blocked;
    closed[target] = 0;
    Search s = dijkstra(mesh, g, sources, closed);
    if (!std::isfinite(s.dist[target])) {
      for (int v = 0; v < mesh.num_vertices(); ++v) closed[v] = blocked[v] && keep_clear[v] && v != target;
      s = dijkstra(mesh, g, sources, closed);
      ++cap.shared_paths;
    }
    if (!std::isfinite(s.dist[target])) throw NoNetError(which + "the cap's paths cannot be laid out" + detail);
    const std::vector<int> path = trace_back(s, target);
    for (int v : path) blocked[v] = 1;
    return path;
  };

  if (n == 2) {  // k = 1: one path from node 0 over the ending side to node 1
    const Search s = dijkstra(mesh, g, attach[0], none);
    int best = -1;
    double bd = INFINITY;
    for (const auto& [v, d] : attach[1])
      if (s.dist[v] + d < bd) bd = s.dist[v] + d, best = v;
    if (best < 0) throw NoNetError(which + "its two nodes cannot be joined over the ending side");
    cap.paths.push_back({0, -1, -1, 1, polyline_of(&points[0], trace_back(s, best), &points[1])});
    return cap;
  }

  // Depth: distance from the rim of the ending side. Knots go deep, away from the loop.
  const Search depth = dijkstra(mesh, g, rim_of(mesh, adj, g), none);
  double max_depth = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (g.allowed[v] && std::isfinite(depth.dist[v])) max_depth = std::max(max_depth, depth.dist[v]);

  // k − 1 knots in a chain: the first and last take three nodes, the others two (k = 2: one
  // knot with four).
  const int k = n / 2;
  std::vector<std::vector<int>> groups(k - 1);
  for (int i = 0, next = 0; i < k - 1; ++i) {
    const int take = k == 2 ? 4 : ((i == 0 || i == k - 2) ? 3 : 2);
    for (int t = 0; t < take; ++t) groups[i].push_back(next++);
  }
  std::vector<Search> from_node;
  for (int i = 0; i < n; ++i) from_node.push_back(dijkstra(mesh, g, attach[i], none));
  // A knot must be reachable from every node (the side may fall into pieces once the strip
  // along the loops is taken away).
  auto reachable = [&](int v) {
    for (const Search& s : from_node)
      if (!std::isfinite(s.dist[v])) return false;
    return true;
  };
  // A single knot (k = 2) sits at the apex unless its ropes pull it off (then `balanced_vertex`:
  // the middle of the end of a thin part, not a corner or the inside of a hollow end);
  // several share the deep part of the side, each near its group of nodes.
  std::vector<int> knots;
  // A knot needs a free neighbour for each of its four paths.
  auto roomy = [&](int v) { return g.neighbours[v].size() >= 4; };
  if (k == 2) {
    const auto usable = [&](int v) { return roomy(v) && reachable(v); };
    int apex = -1;
    for (int v = 0; v < mesh.num_vertices(); ++v)
      if (g.allowed[v] && usable(v) && std::isfinite(depth.dist[v]) && (apex < 0 || depth.dist[v] > depth.dist[apex]))
        apex = v;
    // The deepest vertex (the tip of a branch, the pole of a ball) unless its ropes would pull
    // the knot by more than one rope's worth (a corner of a flat end, the inside of a dent).
    if (apex < 0 || cap_knot_pull(mesh, adj, from_node, apex, 3 * edge) > 1.0)
      apex = balanced_vertex(mesh, adj, g, depth, max_depth, from_node, 3 * edge, usable);
    if (apex < 0) throw NoNetError(which + "no place for a cap knot on its ending side");
    knots.push_back(apex);
    cap.knots.push_back(mesh.vertex(apex));
  }
  for (size_t gi = knots.size(); gi < groups.size(); ++gi) {
    const auto& group = groups[gi];
    int best = -1;
    double bd = INFINITY;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      if (!g.allowed[v] || !roomy(v) || !reachable(v) || !(depth.dist[v] >= 0.6 * max_depth)) continue;
      bool clear = true;
      for (int kv : knots) clear &= (mesh.vertex(kv) - mesh.vertex(v)).norm() > 3 * edge;
      if (!clear) continue;
      double sum = 0;
      for (int i : group) sum += from_node[i].dist[v];
      if (sum < bd) bd = sum, best = v;
    }
    if (best < 0) throw NoNetError(which + "no place for a cap knot on its ending side");
    knots.push_back(best);
    cap.knots.push_back(mesh.vertex(best));
  }
  // Every knot hands each of its four connections its own neighbour vertex, in the same
  // cyclic order as the directions towards them: paths then arrive from four directions in
  // the right order and can always be laid side by side.
  std::vector<std::vector<int>> slots(knots.size());  // per knot, the neighbour per connection
  struct Connection {
    int knot;     // the knot it ends at
    int node;     // the loop node it starts from, or −1 for a link
    int other;    // for a link: the other knot
    int slot = -1, other_slot = -1;
  };
  std::vector<Connection> connections;
  for (size_t i = 0; i + 1 < knots.size(); ++i) connections.push_back({int(i), -1, int(i + 1)});
  for (size_t gi = 0; gi < groups.size(); ++gi)
    for (int i : groups[gi]) connections.push_back({int(gi), i, -1});
  for (size_t kn = 0; kn < knots.size(); ++kn) {
    std::vector<std::pair<int, Vec3>> towards;  // (connection, where it leads)
    for (size_t c = 0; c < connections.size(); ++c) {
      const Connection& cn = connections[c];
      if (cn.knot == int(kn)) towards.push_back({int(c), cn.node >= 0 ? points[cn.node] : mesh.vertex(knots[cn.other])});
      else if (cn.node < 0 && cn.other == int(kn)) towards.push_back({int(c), mesh.vertex(knots[cn.knot])});
    }
    const std::vector<int> ring = assign_slots(mesh, adj, g, knots[kn], towards);
    if (ring.empty()) throw NoNetError(which + "a cap knot has too few free neighbours" + detail);
    for (size_t t = 0; t < towards.size(); ++t) {
      Connection& cn = connections[towards[t].first];
      (cn.knot == int(kn) ? cn.slot : cn.other_slot) = ring[t];
    }
  }
  for (int kv : knots) blocked[kv] = 1;
  for (const Connection& cn : connections) {
    blocked[cn.slot] = 1;
    if (cn.other_slot >= 0) blocked[cn.other_slot] = 1;
  }
  for (int v = 0; v < mesh.num_vertices(); ++v)
    for (int kv : knots) keep_clear[v] |= (mesh.vertex(v) - mesh.vertex(kv)).norm() < 2.5 * edge;
  for (const Connection& cn : connections) {
    keep_clear[cn.slot] = 1;
    if (cn.other_slot >= 0) keep_clear[cn.other_slot] = 1;
  }
  // Links first, then every node to its knot.
  for (const Connection& cn : connections) {
    if (cn.node >= 0) continue;
    blocked[cn.other_slot] = 0;
    std::vector<int> path = route({{cn.other_slot, 0.0}}, cn.slot);
    path.insert(path.begin(), knots[cn.other]);
    path.push_back(knots[cn.knot]);
    cap.paths.push_back({-1, cn.other, cn.knot, -1, polyline_of(nullptr, path, nullptr)});
  }
  for (const Connection& cn : connections) {
    if (cn.node < 0) continue;
    std::vector<int> path = route(attach[cn.node], cn.slot);
    path.push_back(knots[cn.knot]);
    cap.paths.push_back({cn.node, -1, cn.knot, -1, polyline_of(&points[cn.node], path, nullptr)});
  }
  return cap;
}

// A narrow end (a finger, an ear) has no room for a four-way knot: its nodes are joined in
// neighbouring pairs by paths over the end instead, which gives every node its fourth edge
// without an extra knot.
Cap paired_cap(const TriMesh& mesh, const MeshAdjacency& adj, const TriangleTree& tree,
               const std::vector<KeyLoop>& loops, int loop, int side, const std::vector<Vec3>& points) {
  const int n = static_cast<int>(points.size());
  const SideGraph g = side_graph(mesh, adj, loops, loop, side);
  std::vector<char> blocked(mesh.num_vertices(), 0);
  Cap cap;
  for (int i = 0; i + 1 < n; i += 2) {
    const double edge = mean_edge_length(mesh);
    const auto from = attachments(mesh, g, tree, points[i], 3 * edge);
    const auto to = attachments(mesh, g, tree, points[i + 1], 3 * edge);
    const Search s = dijkstra(mesh, g, from, blocked);
    int best = -1;
    double bd = INFINITY;
    for (const auto& [v, d] : to)
      if (!blocked[v] && s.dist[v] + d < bd) bd = s.dist[v] + d, best = v;
    if (best < 0) throw NoNetError("ending loop " + std::to_string(loop) + ": its nodes cannot be joined over the ending side");
    const std::vector<int> path = trace_back(s, best);
    Polyline line = {points[i]};
    for (int v : path) {
      line.push_back(mesh.vertex(v));
      blocked[v] = 1;
    }
    line.push_back(points[i + 1]);
    cap.paths.push_back({i, -1, -1, i + 1, line});
  }
  cap.paired = true;
  return cap;
}

}  // namespace

Cap build_cap(const TriMesh& mesh, const MeshAdjacency& adj, const TriangleTree& tree,
              const std::vector<KeyLoop>& loops, int loop, int side, const std::vector<Vec3>& points) {
  try {
    try {
      return knotted_cap(mesh, adj, tree, loops, loop, side, points);
    } catch (const NoNetError&) {
      if (points.size() < 4) throw;
      return paired_cap(mesh, adj, tree, loops, loop, side, points);
    }
  } catch (const NoNetError& e) {
    throw CapError(loop, e.what());
  }
}

}  // namespace ropenet::network_detail
