// The 0/1 program of paper §4.3 (eqs. 2–9) over the curve network, re-solved with cuts until
// the chosen net is connected, then post-processed into a 4-regular rope graph.
#include "ropenet/network/select_curves.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include "backends/milp/milp.h"
#include "network/detail/curve_network.h"
#include "network/detail/digons.h"
#include "network/detail/ending_caps.h"
#include "network/detail/knot_rules.h"
#include "ropenet/core/aabb_tree.h"
#include "ropenet/core/errors.h"
#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/union_find.h"

namespace ropenet {
namespace {

using namespace network_detail;

struct Relax {
  bool wrong_side_chords = false;  // curves whose port chord cuts across its loop allowed
  bool angles = true;    // eq. (8) on
  bool clusters = true;  // eq. (9) on
  int k1 = 2;            // eq. (7) lower bound
};

// Every end of a candidate at a loop node: (node, side, candidate).
struct End {
  int node, side, candidate;
};

std::vector<End> candidate_ends(const CurveNetwork& net) {
  std::vector<End> ends;
  for (int c = 0; c < static_cast<int>(net.candidates.size()); ++c) {
    ends.push_back({net.candidates[c].start_node, net.candidates[c].start_side, c});
    ends.push_back({net.candidates[c].end_node, net.candidates[c].end_side, c});
  }
  return ends;
}

// The knot rules of a curve network (knot_rules.h): never relaxed. The one-sided pairs are
// found once per network, the crowded rows as solutions break them.
struct KnotRules {
  std::vector<CandidateRow> crowded;           // no two knots within two knot sizes
  OneSidedKnots one_sided;                     // no knot whose ropes all pull one way
  const TriangleTree* tree = nullptr;          // the surface, for what lies between two knots
};

// The crowded rows `chosen` breaks that are not yet in `rules`, added; whether any was.
bool add_crowded_rows(const CurveNetwork& net, const std::vector<char>& chosen, double knot_size,
                      const TriangleTree& tree, KnotRules& rules) {
  bool added = false;
  for (CandidateRow& r : crowded_knot_rows(net, chosen, knot_size, tree)) {
    const bool known = std::any_of(rules.crowded.begin(), rules.crowded.end(), [&](const CandidateRow& k) {
      return k.terms == r.terms && k.upper == r.upper;
    });
    if (known) continue;
    rules.crowded.push_back(std::move(r));
    added = true;
  }
  return added;
}

// The program of eqs. (2)–(9) plus connectivity cuts.
struct Model {
  milp::Problem problem;
  int curve_vars = 0;
};

Model build_model(const CurveNetwork& net, const std::vector<std::vector<int>>& clusters,
                  const std::vector<std::vector<int>>& cuts, const KnotRules& rules, const Relax& relax,
                  const SelectOptions& opt) {
  Model m;
  milp::Problem& p = m.problem;
  p.maximize = true;
  p.node_limit = opt.node_limit;
  p.time_limit_s = opt.time_limit_s;
  const auto excluded = [&](const Candidate& c) {
    return std::find(opt.excluded_curves.begin(), opt.excluded_curves.end(), c.trace_index) != opt.excluded_curves.end();
  };
  for (const Candidate& c : net.candidates)
    p.add_variable({0, (c.wrong_side_chord && !relax.wrong_side_chords) || excluded(c) ? 0.0 : 1.0,
                    opt.minimize_length ? -c.length : c.length, true, "curve" + std::to_string(c.trace_index)});  // eq. (2)
  m.curve_vars = static_cast<int>(net.candidates.size());

  // Coefficients per node and side: a curve with both ends at one node counts twice.
  std::map<int, std::map<int, std::map<int, double>>> at_node;  // node → side → candidate → count
  for (const End& e : candidate_ends(net)) at_node[e.node][e.side][e.candidate] += 1;
  auto terms_of = [](const std::map<int, double>& m, double sign) {
    std::vector<std::pair<int, double>> t;
    for (const auto& [c, k] : m) t.push_back({c, sign * k});
    return t;
  };
  std::map<int, std::vector<std::pair<int, double>>> ending_sum;  // loop → terms
  for (const auto& [node, sides] : at_node) {
    const int loop = net.nodes[node].loop[0];
    const auto plus = sides.count(+1) ? sides.at(+1) : std::map<int, double>{};
    const auto minus = sides.count(-1) ? sides.at(-1) : std::map<int, double>{};
    if (net.ending_side[loop] == 0) {
      // eq. (5): as many from each side, at most one.
      std::map<int, double> diff = plus;
      for (const auto& [c, k] : minus) diff[c] -= k;
      std::vector<std::pair<int, double>> balance;
      for (const auto& [c, k] : diff)
        if (k != 0) balance.push_back({c, k});
      if (!balance.empty()) p.add_row({balance, 0, 0, "balance@" + std::to_string(node)});
      if (!plus.empty()) p.add_row({terms_of(plus, 1), -1e300, 1, "one+@" + std::to_string(node)});
      if (!minus.empty()) p.add_row({terms_of(minus, 1), -1e300, 1, "one-@" + std::to_string(node)});
    } else {
      // eq. (6): an ending-loop node takes at most one curve (degree 2 or 3 before the cap).
      const auto& open = net.ending_side[loop] > 0 ? minus : plus;
      if (!open.empty()) p.add_row({terms_of(open, 1), -1e300, 1, "end@" + std::to_string(node)});
      for (const auto& [c, k] : open) ending_sum[loop].push_back({c, k});
    }
  }
  // Spread on ending loops: of nodes closer than length / (2·k2 + 2), at most one is used, so
  // the 2k nodes a cap joins lie around the loop, not crowded on one side of it.
  std::map<int, std::vector<std::pair<double, int>>> ending_nodes;  // loop → (arc, node)
  for (const auto& [node, sides] : at_node) {
    const int loop = net.nodes[node].loop[0];
    if (net.ending_side[loop] != 0) ending_nodes[loop].push_back({net.nodes[node].arc[0], node});
  }
  for (auto& [loop, nodes] : ending_nodes) {
    const double length = net.loop_lengths[loop], window = length / (2 * opt.k2 + 2);
    const int open_side = -net.ending_side[loop];
    std::sort(nodes.begin(), nodes.end());
    for (size_t i = 0; i < nodes.size(); ++i) {
      std::map<int, double> members;
      for (size_t j = 0; j < nodes.size(); ++j) {
        double d = nodes[j].first - nodes[i].first;
        if (d < 0) d += length;
        if (d >= window) continue;
        const auto& sides = at_node.at(nodes[j].second);
        if (sides.count(open_side))
          for (const auto& [c, k] : sides.at(open_side)) members[c] += k;
      }
      if (members.size() >= 2) p.add_row({terms_of(members, 1), -1e300, 1, "spread"});
    }
  }
  // eq. (7): 2k curves reach each ending loop, k1 ≤ k ≤ k2.
  for (int l = 0; l < static_cast<int>(net.ending_side.size()); ++l) {
    if (net.ending_side[l] == 0) continue;
    const int k = p.add_variable({double(relax.k1), double(opt.k2), 0, true, "k" + std::to_string(l)});
    std::map<int, double> sum;
    for (const auto& [c, a] : ending_sum[l]) sum[c] += a;
    std::vector<std::pair<int, double>> t;
    for (const auto& [c, a] : sum) t.push_back({c, a});
    t.push_back({k, -2});
    p.add_row({t, 0, 0, "ending" + std::to_string(l)});
  }
  // eq. (8): of two curves crossing at less than θ, at most one.
  if (relax.angles) {
    std::set<std::pair<int, int>> pairs;
    for (const Crossing& x : net.crossings)
      if (x.angle < opt.min_angle) pairs.insert({x.curve[0], x.curve[1]});
    for (const auto& [a, b] : pairs) p.add_row({{{a, 1}, {b, 1}}, -1e300, 1, "angle"});
  }
  // The knot rules, beside eq. (8) and never relaxed: knots two knot sizes apart, and none
  // whose four ropes leave a gap of π − margin (knot_rules.h).
  for (const CandidateRow& r : rules.crowded) p.add_row({r.terms, -1e300, r.upper, "crowded"});
  for (const auto& [a, b] : rules.one_sided.pairs) p.add_row({{{a, 1}, {b, 1}}, -1e300, 1, "one-sided"});
  for (int c : rules.one_sided.curves) p.variables[c].upper = 0;
  // eq. (9): at most one curve of a cluster of similar curves.
  if (relax.clusters)
    for (const auto& group : clusters) {
      std::vector<std::pair<int, double>> t;
      for (int c : group) t.push_back({c, 1});
      p.add_row({t, -1e300, 1, "cluster"});
    }
  // Connectivity cuts: at least one curve joining each cut-off part to the rest.
  for (const auto& cut : cuts) {
    std::vector<std::pair<int, double>> t;
    for (int c : cut) t.push_back({c, 1});
    p.add_row({t, 1, 1e300, "connect"});
  }
  return m;
}

// Parts of the net (by loop) given a selection; loops are joined by chosen curves, by loop
// crossings, and by crossings of two chosen curves.
UnionFind components(const CurveNetwork& net, int loops, const std::vector<char>& chosen) {
  UnionFind sets(loops);  // loops left out stay single; callers look at active loops only
  for (const Node& n : net.nodes)
    if (n.kind == NodeKind::kLoopCrossing) sets.unite(n.loop[0], n.loop[1]);
  for (size_t c = 0; c < net.candidates.size(); ++c)
    if (chosen[c]) sets.unite(net.candidates[c].start_loop, net.candidates[c].end_loop);
  for (const Crossing& x : net.crossings)
    if (chosen[x.curve[0]] && chosen[x.curve[1]])
      sets.unite(net.candidates[x.curve[0]].start_loop, net.candidates[x.curve[1]].start_loop);
  return sets;
}

// Candidates that would join part `root` to the rest: first those with an end in each (a
// strong cut); if there are none, also those touching the other part through a curve they
// cross (weaker, but it never forbids a connection made at a crossing).
std::vector<int> joining_candidates(const CurveNetwork& net, UnionFind& sets, int root) {
  const int nc = static_cast<int>(net.candidates.size());
  std::vector<int> direct;
  for (int c = 0; c < nc; ++c) {
    const bool a = sets.find(net.candidates[c].start_loop) == root, b = sets.find(net.candidates[c].end_loop) == root;
    if (a != b) direct.push_back(c);
  }
  if (!direct.empty()) return direct;
  std::vector<std::set<int>> touches(nc);
  for (int c = 0; c < nc; ++c)
    touches[c] = {sets.find(net.candidates[c].start_loop), sets.find(net.candidates[c].end_loop)};
  for (const Crossing& x : net.crossings) {
    const auto a = touches[x.curve[0]], b = touches[x.curve[1]];
    touches[x.curve[0]].insert(b.begin(), b.end());
    touches[x.curve[1]].insert(a.begin(), a.end());
  }
  std::vector<int> out;
  for (int c = 0; c < nc; ++c)
    if (touches[c].count(root) && touches[c].size() > 1) out.push_back(c);
  return out;
}

// ---------------------------------------------------------------------------------------------
// The rope graph of a selection.

struct KnotOnCurve {
  double at;
  int knot;
};

// Piece of an open polyline between arc positions s0 < s1, its ends at p0 and p1 exactly.
Polyline piece(const Polyline& line, const std::vector<double>& arc, double s0, double s1,
               const Vec3& p0, const Vec3& p1) {
  Polyline out = {p0};
  for (size_t i = 0; i < line.size(); ++i)
    if (arc[i] > s0 && arc[i] < s1) out.push_back(line[i]);
  out.push_back(p1);
  return out;
}

// Piece of a closed polyline from arc s0 forward to arc s1 (wrapping).
Polyline loop_piece(const SurfaceCurve& c, const std::vector<double>& arc, double s0, double s1,
                    const Vec3& p0, const Vec3& p1) {
  const double total = arc.back();
  Polyline out = {p0};
  if (s1 <= s0) s1 += total;
  for (int lap = 0; lap < 2; ++lap)
    for (size_t i = 0; i + 1 < c.points.size(); ++i) {
      const double s = arc[i] + lap * total;
      if (s > s0 && s < s1) out.push_back(c.points[i]);
    }
  out.push_back(p1);
  return out;
}

// A knot two of whose ropes leave it in one direction (an assistant curve that runs along
// another rope from it): no rotation can be read there. Names the chosen curves (trace
// indices) whose ropes leave that knot, for the selection to choose again without them.
class AmbiguousKnotError : public NoNetError {
 public:
  AmbiguousKnotError(const std::string& message, std::vector<int> curves, std::vector<int> loops)
      : NoNetError(message), curves_(std::move(curves)), loops_(std::move(loops)) {}
  const std::vector<int>& curves() const { return curves_; }
  /// The key loops whose ropes leave that knot (two loops touching there), where no curve does.
  const std::vector<int>& loops() const { return loops_; }

 private:
  std::vector<int> curves_, loops_;
};

class GraphBuilder {
 public:
  GraphBuilder(const TriMesh& mesh, const std::vector<KeyLoop>& loops, const CurveNetwork& net,
               const std::vector<char>& chosen, const SelectOptions& opt)
      : mesh_(mesh), loops_(loops), net_(net), chosen_(chosen), opt_(opt), tree_(mesh), edge_(mean_edge_length(mesh)),
        node_knot_(net.nodes.size(), -1), on_loop_(loops.size()) {}

  int shared_cap_paths = 0;  ///< filled by build()
  int paired_caps = 0;

  RopeGraph build() {
    place_knots();
    add_loop_edges();
    add_curve_edges();
    add_caps();
    lay_edges_on_surface();
    add_rotation();
    return std::move(graph_);
  }

 private:
  int knot_at(int node) {
    if (node_knot_[node] < 0) {
      node_knot_[node] = graph_.num_nodes();
      graph_.nodes.push_back(net_.nodes[node].position);
    }
    return node_knot_[node];
  }

  void place_knots() {
    for (size_t n = 0; n < net_.nodes.size(); ++n) {
      const Node& node = net_.nodes[n];
      if (node.kind == NodeKind::kLoopCrossing) {
        const int k = knot_at(static_cast<int>(n));
        on_loop_[node.loop[0]].push_back({node.arc[0], k});
        on_loop_[node.loop[1]].push_back({node.arc[1], k});
      }
    }
    std::set<int> loop_nodes;
    for (size_t c = 0; c < net_.candidates.size(); ++c)
      if (chosen_[c]) {
        loop_nodes.insert(net_.candidates[c].start_node);
        loop_nodes.insert(net_.candidates[c].end_node);
      }
    for (int n : loop_nodes) on_loop_[net_.nodes[n].loop[0]].push_back({net_.nodes[n].arc[0], knot_at(n)});
  }

  void add_loop_edges() {
    for (size_t l = 0; l < loops_.size(); ++l) {
      auto& knots = on_loop_[l];
      if (knots.empty()) continue;
      std::sort(knots.begin(), knots.end(), [](const KnotOnCurve& a, const KnotOnCurve& b) { return a.at < b.at; });
      const SurfaceCurve& c = loops_[l].curve;
      const std::vector<double> arc = arc_lengths(c);
      const EdgeKind kind = loops_[l].source == LoopSource::kReinforcement ? EdgeKind::kReinforcement : EdgeKind::kKeyLoop;
      for (size_t i = 0; i < knots.size(); ++i) {
        const KnotOnCurve& a = knots[i];
        const KnotOnCurve& b = knots[(i + 1) % knots.size()];
        RopeEdge e;
        e.ends = {a.knot, b.knot};
        e.polyline = loop_piece(c, arc, a.at, b.at, graph_.nodes[a.knot], graph_.nodes[b.knot]);
        e.kind = kind;
        loop_of_edge_[graph_.num_edges()] = static_cast<int>(l);
        graph_.edges.push_back(std::move(e));
      }
    }
  }

  void add_curve_edges() {
    std::vector<std::vector<KnotOnCurve>> along(net_.candidates.size());
    for (const Crossing& x : net_.crossings)
      if (chosen_[x.curve[0]] && chosen_[x.curve[1]]) {
        const int k = knot_at(x.node);
        along[x.curve[0]].push_back({x.at[0], k});
        along[x.curve[1]].push_back({x.at[1], k});
      }
    for (size_t c = 0; c < net_.candidates.size(); ++c) {
      if (!chosen_[c]) continue;
      const Candidate& cd = net_.candidates[c];
      auto knots = along[c];
      knots.push_back({0.0, node_knot_[cd.start_node]});
      knots.push_back({cd.length, node_knot_[cd.end_node]});
      std::sort(knots.begin(), knots.end(), [](const KnotOnCurve& a, const KnotOnCurve& b) { return a.at < b.at; });
      for (size_t i = 0; i + 1 < knots.size(); ++i) {
        RopeEdge e;
        e.ends = {knots[i].knot, knots[i + 1].knot};
        e.polyline = piece(cd.polyline, cd.arc, knots[i].at, knots[i + 1].at, graph_.nodes[e.ends[0]],
                           graph_.nodes[e.ends[1]]);
        e.kind = EdgeKind::kAssistant;
        curve_of_edge_[graph_.num_edges()] = cd.trace_index;
        graph_.edges.push_back(std::move(e));
      }
    }
  }

  // Ending loops: their knots that took a curve get the cap (Fig. 14).
  void add_caps() {
    const MeshAdjacency adj(mesh_);
    for (size_t l = 0; l < loops_.size(); ++l) {
      const int side = net_.ending_side[l];
      if (side == 0) continue;
      std::vector<KnotOnCurve> open;
      for (const KnotOnCurve& k : on_loop_[l])
        if (degree_of(k.knot) == 3) open.push_back(k);
      if (open.empty()) continue;
      std::sort(open.begin(), open.end(), [](const KnotOnCurve& a, const KnotOnCurve& b) { return a.at < b.at; });
      std::vector<Vec3> points;
      for (const KnotOnCurve& k : open) points.push_back(graph_.nodes[k.knot]);
      const Cap cap = build_cap(mesh_, adj, tree_, loops_, static_cast<int>(l), side, points);
      shared_cap_paths += cap.shared_paths;
      paired_caps += cap.paired;
      const int first_cap_knot = graph_.num_nodes();
      for (const Vec3& p : cap.knots) graph_.nodes.push_back(p);
      for (const CapPath& path : cap.paths) {
        RopeEdge e;
        const int from = path.from_node >= 0 ? open[path.from_node].knot : first_cap_knot + path.from_knot;
        const int to = path.to_knot >= 0 ? first_cap_knot + path.to_knot : open[path.to_node].knot;
        e.ends = {from, to};
        e.polyline = path.polyline;
        e.polyline.front() = graph_.nodes[from];
        e.polyline.back() = graph_.nodes[to];
        // Paths run along mesh edges but join the loop by a chord: lay it on the surface.
        e.polyline = lay_on_surface(tree_, e.polyline, 0.25 * edge_);
        e.kind = EdgeKind::kEnding;
        graph_.edges.push_back(std::move(e));
      }
    }
  }

  // Every polyline point is on the surface, but a chord between two of them can cut a thin
  // rim or a crease (ports' chords, cap paths): refine such chords onto the surface, then
  // make sure no rope point is left inside the object.
  void lay_edges_on_surface() {
    for (RopeEdge& e : graph_.edges) e.polyline = lay_on_surface(tree_, e.polyline, 0.5 * edge_);
    for (size_t i = 0; i < graph_.edges.size(); ++i) {
      double deepest = 0;
      for (const Vec3& p : densify(graph_.edges[i].polyline, 2e-3)) {
        const double d = tree_.distance(p);
        if (d > 1e-3 && d > deepest && tree_.inside(p)) deepest = d;
      }
      if (deepest > 0)
        throw NoNetError("internal: rope edge " + std::to_string(i) + " (" + edge_kind_name(graph_.edges[i].kind) +
                         ") passes " + std::to_string(deepest) + " into the object");
    }
  }

  int degree_of(int knot) const {
    int d = 0;
    for (const RopeEdge& e : graph_.edges) d += (e.ends[0] == knot) + (e.ends[1] == knot);
    return d;
  }

  void add_rotation() {
    const TriangleTree& tree = tree_;
    const auto incident = incident_halfedges(graph_);
    for (int n = 0; n < graph_.num_nodes(); ++n) {
      if (incident[n].size() != 4)
        throw NoNetError("internal: knot " + std::to_string(n) + " has " + std::to_string(incident[n].size()) +
                         " rope edges after selection");
      const Vec3 normal = outward_normal(tree, graph_.nodes[n], 2e-3);
      const auto rot = rotation_from_geometry(graph_, n, normal, 0.01);
      if (!rot) {
        std::string kinds;
        for (const HalfEdgeRef& h : incident[n]) {
          const Vec3 d = halfedge_direction(graph_, h, 0.01);
          kinds += std::string(" ") + edge_kind_name(graph_.edges[h.edge].kind) + "(" +
                   std::to_string(d.x()).substr(0, 5) + "," + std::to_string(d.y()).substr(0, 5) + "," +
                   std::to_string(d.z()).substr(0, 5) + ")";
        }
        std::vector<int> curves, loops;
        for (const HalfEdgeRef& h : incident[n]) {
          if (curve_of_edge_.count(h.edge)) curves.push_back(curve_of_edge_.at(h.edge));
          if (loop_of_edge_.count(h.edge)) loops.push_back(loop_of_edge_.at(h.edge));
        }
        std::sort(loops.begin(), loops.end());
        loops.erase(std::unique(loops.begin(), loops.end()), loops.end());
        throw AmbiguousKnotError("two rope edges leave knot " + std::to_string(n) + " in the same direction:" + kinds,
                                 curves, loops);
      }
      check_not_one_sided(n, normal, incident[n]);
      graph_.rotation.push_back(*rot);
    }
  }

  // The knot rule the program could not see (knot_rules.h): at an ending loop's knot the cap's
  // rope is laid only now. A knot whose ropes leave a gap over π − margin names the curves
  // through it, for the selection to choose again without them. A cap's own knots, all four
  // ropes its paths, are placed where their ropes balance (ending_caps.cpp) and not judged.
  void check_not_one_sided(int n, const Vec3& normal, const std::vector<HalfEdgeRef>& around) {
    std::vector<Vec3> directions;
    std::vector<int> curves, loops;
    for (const HalfEdgeRef& h : around) {
      directions.push_back(halfedge_direction(graph_, h, opt_.knot_size));
      if (curve_of_edge_.count(h.edge)) curves.push_back(curve_of_edge_.at(h.edge));
      if (loop_of_edge_.count(h.edge)) loops.push_back(loop_of_edge_.at(h.edge));
    }
    if (curves.empty() && loops.empty()) return;
    const double gap = largest_angular_gap(directions, normal);
    if (gap <= M_PI - opt_.knot_gap_margin) return;
    std::sort(loops.begin(), loops.end());
    loops.erase(std::unique(loops.begin(), loops.end()), loops.end());
    throw AmbiguousKnotError("the ropes at knot " + std::to_string(n) + " leave a gap of " +
                                 std::to_string(static_cast<int>(std::lround(gap * 180 / M_PI))) +
                                 " degrees (they all pull one way)",
                             curves, loops);
  }

  const TriMesh& mesh_;
  const std::vector<KeyLoop>& loops_;
  const CurveNetwork& net_;
  const std::vector<char>& chosen_;
  const SelectOptions& opt_;
  TriangleTree tree_;
  double edge_;
  std::vector<int> node_knot_;
  std::vector<std::vector<KnotOnCurve>> on_loop_;
  std::map<int, int> curve_of_edge_;  // assistant edges: the trace index of their curve
  std::map<int, int> loop_of_edge_;   // key-loop edges: their loop
  RopeGraph graph_;
};


constexpr int kMaxAmbiguousKnots = 3;

// Candidate ends per active loop: how much a loop can take part in the net.
std::vector<int> ends_per_loop(const CurveNetwork& net, int loops) {
  std::vector<int> ends(loops, 0);
  for (const Candidate& c : net.candidates) {
    ++ends[c.start_loop];
    ++ends[c.end_loop];
  }
  return ends;
}

// Why a selection failed, and which loops leaving out might help.
struct SelectionFailure {
  std::string reason;
  std::vector<int> drop;  // loops to leave out (empty: nothing to try)
};

// The relaxations, in the order they are tried (docs/method/network.md).
const std::vector<std::pair<std::string, void (*)(Relax&)>>& relaxation_ladder() {
  static const std::vector<std::pair<std::string, void (*)(Relax&)>> ladder = {
      {"allowed curves whose port chord cuts across its loop", [](Relax& r) { r.wrong_side_chords = true; }},
      {"dropped the angle constraints (8)", [](Relax& r) { r.angles = false; }},
      {"dropped the clustering constraints (9)", [](Relax& r) { r.clusters = false; }},
      {"allowed ending loops with 2 curves (k1 = 1)", [](Relax& r) { r.k1 = 1; }},
  };
  return ladder;
}

// Solves the program with the relaxation ladder, connectivity cuts and crowded-knot rows; the
// chosen curves. Cuts and rows are added as solutions break them, each kind with its budget.
std::vector<char> solve_connected(const CurveNetwork& net, const std::vector<std::vector<int>>& clusters,
                                  KnotRules& rules, const SelectOptions& opt, Relax& relax, size_t& next_relaxation,
                                  SelectStats& st, SelectionFailure& failure) {
  const auto& ladder = relaxation_ladder();
  const int nl = static_cast<int>(net.active.size());
  std::vector<std::vector<int>> cuts;
  std::vector<char> chosen(net.candidates.size(), 0);
  int cut_rounds = 0, crowd_rounds = 0;
  const int rounds = opt.max_cut_rounds + opt.max_crowd_rounds + static_cast<int>(ladder.size());
  const auto out_of_work = [&] {
    failure = {"curve selection: its work budget ended after " + std::to_string(st.rounds) + " solves (" +
                   std::to_string(st.iterations) + " simplex iterations of a program of " +
                   std::to_string(st.variables + st.rows) + " variables and rows)",
               {}};
    return std::vector<char>{};
  };
  for (int round = 0; round <= rounds; ++round) {
    Model model = build_model(net, clusters, cuts, rules, relax, opt);
    const double size = static_cast<double>(model.problem.variables.size() + model.problem.rows.size());
    if (opt.max_simplex_work > 0) {
      if (st.simplex_work >= opt.max_simplex_work) return out_of_work();
      model.problem.iteration_limit = std::max(1L, static_cast<long>((opt.max_simplex_work - st.simplex_work) / size));
    }
    st.variables = static_cast<int>(model.problem.variables.size());
    st.rows = static_cast<int>(model.problem.rows.size());
    milp::Solution sol;
    if (net.candidates.empty() && model.problem.variables.empty())
      sol.status = milp::Status::kOptimal;  // nothing to choose
    else
      sol = milp::solve(model.problem);
    ++st.rounds;
    st.solve_seconds += sol.seconds;
    st.status = sol.limit.empty() ? milp::status_name(sol.status) : "feasible (" + sol.limit + ")";
    st.gap = sol.gap;
    st.nodes += sol.nodes;
    st.iterations += sol.iterations;
    st.simplex_work += static_cast<double>(sol.iterations) * size;
    if (sol.status == milp::Status::kError) {
      failure = {"curve selection: " + sol.message, {}};
      return {};
    }
    if (sol.status == milp::Status::kNoSolution && opt.max_simplex_work > 0 && st.simplex_work >= opt.max_simplex_work)
      return out_of_work();  // stopped for work, not shown infeasible: nothing to relax
    if (sol.status == milp::Status::kInfeasible || sol.status == milp::Status::kNoSolution) {
      if (next_relaxation < ladder.size()) {
        ladder[next_relaxation].second(relax);
        st.relaxations.push_back(ladder[next_relaxation].first);
        ++next_relaxation;
        continue;
      }
      // Leave out the loop that can take the least part.
      const std::vector<int> ends = ends_per_loop(net, nl);
      int weakest = -1;
      for (int l = 0; l < nl; ++l)
        if (net.active[l] && (weakest < 0 || ends[l] < ends[weakest])) weakest = l;
      failure = {"curve selection is infeasible (" + sol.message + ")", {weakest}};
      return {};
    }
    for (int c = 0; c < static_cast<int>(net.candidates.size()); ++c) chosen[c] = sol.x[c] > 0.5;
    const bool crowded = opt.max_crowd_rounds > 0 && add_crowded_rows(net, chosen, opt.knot_size, *rules.tree, rules);
    if (crowded && ++crowd_rounds > opt.max_crowd_rounds) {
      failure = {"no net with its knots two knot sizes apart after " + std::to_string(st.rounds) + " solves", {}};
      return {};
    }
    st.crowded_knot_rows = static_cast<int>(rules.crowded.size());
    UnionFind sets = components(net, nl, chosen);
    std::map<int, std::vector<int>> parts;  // root → active loops
    for (int l = 0; l < nl; ++l)
      if (net.active[l]) parts[sets.find(l)].push_back(l);
    if (parts.size() <= 1 && !crowded) return chosen;
    if (parts.size() > 1 && ++cut_rounds > opt.max_cut_rounds) break;
    for (const auto& [root, members] : parts) {
      if (parts.size() <= 1) break;
      std::vector<int> cut = joining_candidates(net, sets, root);
      if (cut.empty()) {
        failure = {"key loops " + std::to_string(members.front()) + "… cannot be joined to the rest", members};
        return {};
      }
      cuts.push_back(std::move(cut));
    }
  }
  failure = {"no connected net after " + std::to_string(st.rounds) + " solves", {}};
  return {};
}

}  // namespace

SelectResult select_rope_net(const TriMesh& mesh, const std::vector<KeyLoop>& loops,
                             const TraceResult& trace, const SelectOptions& options) {
  SelectOptions opt = options;  // its excluded curves grow where a knot is ambiguous (below)
  int ambiguous_knots = 0;
  if (loops.empty()) throw NoNetError("no key loop to build a net on");
  const int nl = static_cast<int>(loops.size());
  std::vector<char> active(nl, 1);
  SelectResult result;
  SelectStats& st = result.stats;
  st.shortest = opt.minimize_length;
  for (int l : opt.excluded_loops)
    if (l >= 0 && l < nl && active[l]) {
      active[l] = 0;
      st.relaxations.push_back("left out key loop " + std::to_string(l) +
                               " (it crosses another at a knot of an earlier net that did not settle)");
    }
  if (std::count(active.begin(), active.end(), 1) == 0) throw NoNetError("every key loop is left out");
  const TriangleTree tree(mesh);
  Relax relax;
  relax.k1 = opt.k1;
  size_t next_relaxation = 0;
  // A net chosen again with fewer curves cannot need less than the net before it: its
  // relaxations and the loops it had to leave out stand, and are not tried again.
  for (; next_relaxation < std::min<size_t>(opt.relaxations_done, relaxation_ladder().size()); ++next_relaxation) {
    relaxation_ladder()[next_relaxation].second(relax);
    st.relaxations.push_back(relaxation_ladder()[next_relaxation].first + " (as the net chosen before)");
  }
  for (int l : opt.dropped_loops)
    if (l >= 0 && l < nl && active[l] && std::count(active.begin(), active.end(), 1) > 1) {
      active[l] = 0;
      st.relaxations.push_back("left out key loop " + std::to_string(l) + " (as the net chosen before)");
    }
  // Relaxations in order (docs/method/network.md); as a last resort a loop that cannot take
  // part is left out of the net, and the program is built again without it.
  for (;;) {
    const CurveNetwork net = build_curve_network(mesh, loops, trace, opt.port_stride, active);
    st.candidates = static_cast<int>(net.candidates.size());
    st.ending_loops = st.loop_nodes = st.crossing_nodes = st.loop_crossings = 0;
    for (int s : net.ending_side) st.ending_loops += s != 0;
    for (const Node& n : net.nodes) {
      st.loop_nodes += n.kind == NodeKind::kLoopNode;
      st.crossing_nodes += n.kind == NodeKind::kCurveCrossing;
      st.loop_crossings += n.kind == NodeKind::kLoopCrossing;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<std::vector<int>> clusters =
        opt.cluster ? similar_curve_groups(net, opt.max_clusters, opt.seed) : std::vector<std::vector<int>>{};
    st.cluster_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    st.clusters = static_cast<int>(clusters.size());
    KnotRules rules{{}, one_sided_knots(tree, loops, net, opt.knot_size, opt.knot_gap_margin), &tree};
    st.one_sided_pairs = static_cast<int>(rules.one_sided.pairs.size());
    st.one_sided_curves = static_cast<int>(rules.one_sided.curves.size());
    SelectionFailure failure;
    const std::vector<char> chosen = solve_connected(net, clusters, rules, opt, relax, next_relaxation, st, failure);
    if (chosen.empty() && !failure.reason.empty()) {
      const int remaining = static_cast<int>(std::count(active.begin(), active.end(), 1));
      if (failure.drop.empty() || remaining - static_cast<int>(failure.drop.size()) < 1)
        throw NoNetError(failure.reason);
      for (int l : failure.drop) {
        active[l] = 0;
        st.relaxations.push_back("left out key loop " + std::to_string(l) + " (" + failure.reason + ")");
      }
      continue;
    }
    result.selected.clear();
    st.selected = 0;
    for (size_t c = 0; c < net.candidates.size(); ++c)
      if (chosen[c]) {
        result.selected.push_back(net.candidates[c].trace_index);
        ++st.selected;
      }
    GraphBuilder builder(mesh, loops, net, chosen, opt);
    try {
      result.graph = builder.build();
    } catch (const AmbiguousKnotError& e) {
      // Two key loops touching at a knot (no curve there to leave out): leave the later loop
      // out and choose again, as for a loop that cannot take part.
      if (e.curves().empty() && !e.loops().empty() && std::count(active.begin(), active.end(), 1) > 1) {
        active[e.loops().back()] = 0;
        const std::string what = e.what();
        st.relaxations.push_back("left out key loop " + std::to_string(e.loops().back()) + " (" +
                                 what.substr(0, what.find(':')) + ")");
        continue;
      }
      // A curve that runs along another rope from a knot: choose again without the curves
      // there (a few times at most), rather than give up the net.
      if (e.curves().empty() || ++ambiguous_knots > kMaxAmbiguousKnots) throw;
      opt.excluded_curves.insert(opt.excluded_curves.end(), e.curves().begin(), e.curves().end());
      const std::string what = e.what();
      st.relaxations.push_back("left out " + std::to_string(e.curves().size()) + " curve(s) where " +
                               what.substr(0, what.find(':')));
      continue;
    } catch (const CapError& e) {
      // An ending side with no room even for paired paths: leave that loop out and choose again.
      if (std::count(active.begin(), active.end(), 1) <= 1) throw;
      active[e.loop()] = 0;
      st.relaxations.push_back("left out key loop " + std::to_string(e.loop()) + " (" + e.what() + ")");
      continue;
    }
    st.shared_cap_paths = builder.shared_cap_paths;
    st.paired_caps = builder.paired_caps;
    {
      const SurfaceDistance distance(mesh);
      ShortenOptions so;
      so.clearance = opt.rope_radius;
      so.spacing = mean_edge_length(mesh);
      st.dropped_loops = drop_loops_falling_together(result.graph, distance, so, opt.knot_size);
      st.contracted_digons = contract_empty_digons(result.graph, distance, so, opt.knot_size);
    }
    break;
  }
  for (int l = 0; l < nl; ++l) st.loops_left_out += !active[l];
  result.active_loops = active;
  result.relaxations_done = static_cast<int>(next_relaxation);
  if (result.graph.num_nodes() == 0) throw NoNetError("the selected net has no knot");
  if (connected_components(result.graph) != 1) throw NoNetError("internal: the rope graph is not connected");
  st.length_unit = result.graph.total_length();
  // The surface is closed (intake), so its Euler characteristic is V − F/2.
  const int surface_chi = mesh.num_vertices() - mesh.num_faces() / 2;
  const RopeGraph& g = result.graph;
  st.unknotted_crossings = std::max(0, (surface_chi - (g.num_nodes() - g.num_edges() + rotation_faces(g))) / 2);
  return result;
}

}  // namespace ropenet
