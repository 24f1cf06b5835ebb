// The cage: closed loops settled as closed geodesics, knotted where they cross (docs/decisions/051).
#include "ropenet/network/cage_net.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/shortest_rope.h"
#include "ropenet/core/surface_curve.h"

namespace ropenet {
namespace {

struct Crossing {
  int loop[2];      ///< the two loops
  double at[2];     ///< position along each: segment index + parameter
  Vec3 point;
};

struct LoopPair {
  std::vector<Crossing> crossings;
  std::vector<Vec3> touches;  ///< where they come within the clearance without crossing
};

double side(const Vec3& p, const Vec3& a, const Vec3& along, const Vec3& normal) { return (p - a).cross(along).dot(normal); }

// Where closed polylines a and b (last point = first) cross, seen along the surface normal.
LoopPair crossings_of(const SurfaceDistance& distance, const Polyline& a, const Polyline& b, int la, int lb,
                      double touch, double merge) {
  LoopPair out;
  for (size_t i = 0; i + 1 < a.size(); ++i) {
    const Vec3 da = a[i + 1] - a[i];
    for (size_t j = 0; j + 1 < b.size(); ++j) {
      const Vec3 db = b[j + 1] - b[j];
      if ((0.5 * (a[i] + a[i + 1]) - 0.5 * (b[j] + b[j + 1])).norm() > 0.5 * (da.norm() + db.norm()) + touch) continue;
      const SegmentApproach ap = segment_approach(a[i], a[i + 1], b[j], b[j + 1]);
      if (ap.distance > touch) continue;
      const Vec3 point = 0.5 * (a[i] + ap.s * da + b[j] + ap.t * db);
      const Vec3 normal = offset_normal(distance.query(point), point);
      const bool a_across = side(a[i], b[j], db, normal) * side(a[i + 1], b[j], db, normal) <= 0;
      const bool b_across = side(b[j], a[i], da, normal) * side(b[j + 1], a[i], da, normal) <= 0;
      if (!(a_across && b_across)) {
        out.touches.push_back(point);
        continue;
      }
      const bool seen = std::any_of(out.crossings.begin(), out.crossings.end(),
                                    [&](const Crossing& c) { return (c.point - point).norm() < merge; });
      if (!seen) out.crossings.push_back({{la, lb}, {i + ap.s, j + ap.t}, point});
    }
  }
  return out;
}

// Whether two stretches of the loop farther apart along it than `apart` come within `touch`.
bool crosses_itself(const Polyline& loop, double touch, double apart) {
  const size_t n = loop.size() - 1;
  std::vector<double> arc(n + 1, 0);
  for (size_t i = 0; i < n; ++i) arc[i + 1] = arc[i] + (loop[i + 1] - loop[i]).norm();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const double along = arc[j] - arc[i + 1];
      if (along < apart || arc[n] - (arc[j + 1] - arc[i]) < apart) continue;  // neighbours, either way round
      if (segment_approach(loop[i], loop[i + 1], loop[j], loop[j + 1]).distance < touch) return true;
    }
  return false;
}

// The loop's points strictly between positions `from` and `to` (segment + parameter, walking
// forward, wrapping once if to ≤ from).
void append_between(const Polyline& loop, double from, double to, Polyline& out) {
  const int n = static_cast<int>(loop.size()) - 1;
  int k = static_cast<int>(std::floor(from)) + 1;
  const double end = to > from ? to : to + n;
  for (; k < end; ++k) out.push_back(loop[k % n]);
}

// Whether the crossings of a new loop keep two knot sizes from each other and from the cage's,
// and its touches are all at them (a rope that touches another without crossing is a crossing
// without a knot).
bool fits(const LoopPair& added, const std::vector<Crossing>& cage, double knot_size) {
  for (size_t i = 0; i < added.crossings.size(); ++i) {
    for (size_t j = i + 1; j < added.crossings.size(); ++j)
      if ((added.crossings[i].point - added.crossings[j].point).norm() < 2 * knot_size) return false;
    for (const Crossing& c : cage)
      if ((added.crossings[i].point - c.point).norm() < 2 * knot_size) return false;
  }
  for (const Vec3& t : added.touches)
    if (std::none_of(added.crossings.begin(), added.crossings.end(),
                     [&](const Crossing& c) { return (c.point - t).norm() < knot_size; }))
      return false;
  return true;
}

// The loops `which` of `loops` as a net of closed ropes: each one edge from a knot at its first
// point round to it (for the caller's test of where slings can reach them).
RopeGraph loops_as_net(const std::vector<ClosedGeodesicResult>& loops, const std::vector<int>& which) {
  RopeGraph net;
  for (int l : which) {
    RopeEdge e;
    e.ends = {net.num_nodes(), net.num_nodes()};
    e.kind = EdgeKind::kKeyLoop;
    e.polyline = loops[l].loop;
    net.nodes.push_back(e.polyline.front());
    net.edges.push_back(std::move(e));
  }
  return net;
}

}  // namespace

CageResult cage_net(const SurfaceDistance& distance, const std::vector<Polyline>& starts, const CageOptions& options,
                    const std::vector<ClosedGeodesicResult>& settled) {
  CageResult out;
  const double touch = 2 * options.geodesic.clearance;  // centre lines closer than a rope's diameter touch
  for (size_t s = 0; s < starts.size(); ++s)
    out.loops.push_back(s < settled.size() ? settled[s] : closed_geodesic_near(distance, starts[s], options.geodesic));
  const int nl = static_cast<int>(out.loops.size());
  // The strands that may enter: straight to `admit_pull` and no figure of eight, straightest
  // first (ties: the order of the starts).
  std::vector<int> admitted;
  for (int l = 0; l < nl; ++l)
    if (out.loops[l].max_pull <= options.admit_pull &&
        std::find(options.left_out.begin(), options.left_out.end(), l) == options.left_out.end() &&
        !crosses_itself(out.loops[l].loop, options.geodesic.clearance, 2 * options.knot_size))
      admitted.push_back(l);
  std::stable_sort(admitted.begin(), admitted.end(),
                   [&](int a, int b) { return out.loops[a].max_pull < out.loops[b].max_pull; });
  // Each pair's crossings, found once (the cage is grown from several seeds).
  std::map<std::pair<int, int>, LoopPair> pairs;
  const auto pair_of = [&](int a, int b) -> const LoopPair& {
    const std::pair<int, int> key(std::min(a, b), std::max(a, b));
    auto it = pairs.find(key);
    if (it == pairs.end())
      it = pairs.emplace(key, crossings_of(distance, out.loops[key.first].loop, out.loops[key.second].loop, key.first,
                                           key.second, touch, options.knot_size))
               .first;
    return it->second;
  };
  // Greedy from a seed: each admitted loop joins if it crosses a loop already in the cage,
  // cleanly (it fits), up to max_loops. A loop beside one already in (the same closed geodesic
  // from another start) touches it without crossing and stays out. Passes until none joins: a
  // loop that crosses none of the cage yet may cross a later one (a torus's tube loop crosses the
  // equators, not the other tube loops).
  const auto grow = [&](int seed) {
    std::vector<int> chosen = {seed};
    std::vector<Crossing> all;
    std::vector<char> in(nl, 0), refused(nl, 0);
    in[seed] = 1;
    for (bool joined = true; joined;) {
      joined = false;
      for (int l : admitted) {
        if (in[l] || refused[l] || static_cast<int>(chosen.size()) >= options.max_loops) continue;
        LoopPair added;
        for (int c : chosen) {
          const LoopPair& p = pair_of(c, l);
          added.crossings.insert(added.crossings.end(), p.crossings.begin(), p.crossings.end());
          added.touches.insert(added.touches.end(), p.touches.begin(), p.touches.end());
        }
        if (added.crossings.empty()) continue;  // perhaps in a later pass
        if (!fits(added, all, options.knot_size)) {
          refused[l] = 1;  // a cage that grows only gets more crossings to keep clear of
          continue;
        }
        chosen.push_back(l);
        in[l] = 1;
        joined = true;
        all.insert(all.end(), added.crossings.begin(), added.crossings.end());
      }
    }
    return chosen;
  };
  // Seeded by each loop in turn, straightest first; the cage of the most loops wins (ties: the
  // straighter seed). Seeded by the straightest alone, a loop that no other can cross cleanly
  // (a dumbbell's bar loop, whose crossings are too close together) would be the whole cage.
  // Where the caller says which cages a bridle can take, those first (decision 054): a cage
  // that holds but offers slings nothing cannot be lifted.
  std::map<std::vector<int>, bool> lifting;
  const auto offers_slings = [&](std::vector<int> loops) {
    if (!options.offers_slings || loops.size() < 2) return false;
    std::sort(loops.begin(), loops.end());
    auto it = lifting.find(loops);
    if (it == lifting.end()) it = lifting.emplace(loops, options.offers_slings(loops_as_net(out.loops, loops))).first;
    return it->second;
  };
  // A set of loops is a cage only where they cross at two places or more (a seed whose one
  // joined loop crosses it once in its window — the other crossing in the air — is not).
  const auto is_cage = [&](const std::vector<int>& loops) {
    size_t crossings = 0;
    for (size_t i = 0; i < loops.size(); ++i)
      for (size_t j = i + 1; j < loops.size(); ++j) crossings += pair_of(loops[i], loops[j]).crossings.size();
    return crossings >= 2;
  };
  std::vector<int> chosen;
  bool chosen_lifts = false, chosen_cage = false;
  const int largest = std::min(options.max_loops, static_cast<int>(admitted.size()));
  for (int seed : admitted) {
    std::vector<int> grown = grow(seed);
    const bool lifts = offers_slings(grown);
    const bool cage = is_cage(grown);
    if (std::make_tuple(cage, lifts, grown.size()) > std::make_tuple(chosen_cage, chosen_lifts, chosen.size())) {
      chosen = std::move(grown);
      chosen_lifts = lifts;
      chosen_cage = cage;
    }
    if (static_cast<int>(chosen.size()) >= largest && chosen_cage && (chosen_lifts || !options.offers_slings)) break;
  }
  if (chosen.size() < 2) chosen.clear();
  out.offers_slings = chosen_lifts;
  out.loops_in_net = static_cast<int>(chosen.size());
  // The knots in the order of the starts (pairs of loops in turn), whatever order they joined in.
  std::sort(chosen.begin(), chosen.end());
  out.chosen = chosen;
  std::vector<Crossing> all;
  for (size_t i = 0; i < chosen.size(); ++i)
    for (size_t j = i + 1; j < chosen.size(); ++j) {
      const LoopPair& p = pair_of(chosen[i], chosen[j]);
      all.insert(all.end(), p.crossings.begin(), p.crossings.end());
    }
  if (admitted.size() < 2) {
    out.why_not = "fewer than two of the " + std::to_string(nl) + " loops" +
                  (std::isfinite(options.admit_pull)
                       ? " settle straight to " + std::to_string(options.admit_pull).substr(0, 4) + " of the tension and"
                       : "") +
                  " do not cross themselves";
    return out;
  }
  if (all.size() < 2) {
    out.why_not = "no two straight loops cross cleanly at two places or more";
    return out;
  }
  std::vector<std::vector<std::pair<double, int>>> on_loop(nl);  // (position, knot)
  for (int k = 0; k < static_cast<int>(all.size()); ++k)
    for (int s = 0; s < 2; ++s) on_loop[all[k].loop[s]].emplace_back(all[k].at[s], k);
  RopeGraph& g = out.graph;
  for (const Crossing& c : all) {
    g.nodes.push_back(c.point);
    out.knot_loops.push_back({c.loop[0], c.loop[1]});
  }
  for (int l = 0; l < nl; ++l) {
    auto& knots = on_loop[l];
    std::sort(knots.begin(), knots.end());
    const Polyline& loop = out.loops[l].loop;
    for (size_t i = 0; i < knots.size(); ++i) {
      const auto& [from, k0] = knots[i];
      const auto& [to, k1] = knots[(i + 1) % knots.size()];
      RopeEdge e;
      e.ends = {k0, k1};
      e.kind = EdgeKind::kKeyLoop;
      e.polyline.push_back(g.nodes[k0]);
      append_between(loop, from, knots.size() == 1 ? from : to, e.polyline);
      e.polyline.push_back(g.nodes[k1]);
      g.edges.push_back(std::move(e));
      out.edge_loops.push_back(l);
    }
  }
  if (connected_components(g) != 1) {
    out.why_not = "the loops that cross make " + std::to_string(connected_components(g)) + " separate nets";
    out.graph = {};
    out.knot_loops.clear();
    out.edge_loops.clear();
    return out;
  }
  for (int n = 0; n < g.num_nodes(); ++n) {
    const Vec3 normal = offset_normal(distance.query(g.nodes[n]), g.nodes[n]);
    const auto rot = rotation_from_geometry(g, n, normal, 0.5 * options.knot_size);
    if (!rot) {
      out.why_not = "two ropes leave knot " + std::to_string(n) + " in the same direction";
      out.graph = {};
      out.knot_loops.clear();
      out.edge_loops.clear();
      return out;
    }
    g.rotation.push_back(*rot);
  }
  return out;
}

StrandAtKnot more_bent_strand_at(const RopeGraph& net, int knot, const std::vector<int>& edge_loops, double reach) {
  if (knot < 0 || knot >= net.num_nodes() || edge_loops.size() != static_cast<size_t>(net.num_edges())) return {};
  std::map<int, std::vector<Vec3>> ropes;  // loop -> directions of its ropes leaving the knot
  const std::vector<std::vector<HalfEdgeRef>> incident = incident_halfedges(net);
  for (const HalfEdgeRef& h : incident[knot]) ropes[edge_loops[h.edge]].push_back(halfedge_direction(net, h, reach));
  if (ropes.size() != 2) return {};
  StrandAtKnot worst;
  worst.cos_between = -2;
  for (const auto& [loop, dirs] : ropes) {
    if (dirs.size() != 2) return {};
    const double c = dirs[0].dot(dirs[1]);
    if (c > worst.cos_between) worst = {loop, c};
  }
  return worst;
}

bool ropes_lie_on_each_other(const RopeEdge& a, const RopeEdge& b, double radius) {
  const bool same_knots = (a.ends[0] == b.ends[0] && a.ends[1] == b.ends[1]) ||
                          (a.ends[0] == b.ends[1] && a.ends[1] == b.ends[0]);
  if (!same_knots) return false;
  const auto within = [&](const RopeEdge& from, const RopeEdge& to) {
    for (const Vec3& p : from.polyline)
      if (squared_distance_to_polyline(p, to.polyline) > 4 * radius * radius) return false;
    return true;
  };
  return within(a, b) && within(b, a);
}

std::optional<std::pair<int, int>> ropes_meeting_away_from_knots(const RopeGraph& net, double radius, double knot_size) {
  const auto away = [&](const RopeEdge& e, const Vec3& p) {
    return (p - net.nodes[e.ends[0]]).norm() > knot_size && (p - net.nodes[e.ends[1]]).norm() > knot_size;
  };
  for (int a = 0; a < net.num_edges(); ++a)
    for (int b = a + 1; b < net.num_edges(); ++b) {
      if (ropes_lie_on_each_other(net.edges[a], net.edges[b], radius)) return std::make_pair(a, b);
      for (const Vec3& p : net.edges[a].polyline)
        if (away(net.edges[a], p) && away(net.edges[b], p) &&
            squared_distance_to_polyline(p, net.edges[b].polyline) <= radius * radius)
          return std::make_pair(a, b);
    }
  return std::nullopt;
}

}  // namespace ropenet
