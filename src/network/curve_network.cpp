// The curve network (paper §4.3, Fig. 8): candidates, loop nodes, crossings, ending loops.
#include "network/detail/curve_network.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "ropenet/core/aabb_tree.h"
#include "ropenet/core/knot_geometry.h"
#include "ropenet/network/clustering.h"

namespace ropenet::network_detail {
namespace {

double circular_distance(double a, double b, double length) {
  const double d = std::fmod(std::abs(a - b), length);
  return std::min(d, length - d);
}

// Arc position of point p on a closed curve (its nearest segment).
double arc_of_point(const SurfaceCurve& c, const std::vector<double>& arc, const Vec3& p) {
  double best = INFINITY, at = 0;
  for (int s = 0; s < c.num_segments(); ++s) {
    const Vec3 a = c.points[s], b = c.points[s + 1];
    const double len2 = (b - a).squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
    const double d = (a + t * (b - a) - p).squaredNorm();
    if (d < best) best = d, at = arc[s] + t * (arc[s + 1] - arc[s]);
  }
  return at;
}

// Per loop: the side whose curves all come back to the loop (Fig. 11), or 0.
std::vector<int> ending_sides(const std::vector<KeyLoop>& loops, const TraceResult& trace,
                              const std::vector<char>& active) {
  const int n = static_cast<int>(loops.size());
  // [loop][side index 0: +1, 1: −1]: curves touching it, and how many of them return.
  std::vector<std::array<int, 2>> touching(n, {0, 0}), returning(n, {0, 0});
  std::vector<std::array<double, 2>> length(n, {0, 0});
  auto side_index = [](int side) { return side > 0 ? 0 : 1; };
  for (const AssistantCurve& c : trace.curves) {
    if (!active[c.from.loop] || !active[c.to.loop]) continue;
    const bool back = c.from.loop == c.to.loop;
    for (const LoopContact* end : {&c.from, &c.to}) {
      const int s = side_index(end->side);
      ++touching[end->loop][s];
      returning[end->loop][s] += back;
      length[end->loop][s] += c.length;
    }
  }
  // A side without any curve (all dropped, say at the singularities of a spout's tip) has
  // nothing to pass a chain through either: it is closed by a cap like an ending side.
  std::vector<int> ending(n, 0);
  for (int l = 0; l < n; ++l) {
    const bool plus = returning[l][0] == touching[l][0];
    const bool minus = returning[l][1] == touching[l][1];
    if (plus && minus) {
      // Both sides only come back (or are empty): the emptier side, else the side with the
      // shorter curves, is the cap.
      if (touching[l][0] == 0 || touching[l][1] == 0) ending[l] = touching[l][0] <= touching[l][1] ? +1 : -1;
      else ending[l] = length[l][0] / touching[l][0] <= length[l][1] / touching[l][1] ? +1 : -1;
    } else if (plus) {
      ending[l] = +1;
    } else if (minus) {
      ending[l] = -1;
    }
  }
  return ending;
}


// Arc position of the point of an open polyline nearest to p; `gap` is its distance.
double arc_on_polyline(const Polyline& line, const std::vector<double>& arc, const Vec3& p, double& gap) {
  double best = INFINITY, at = 0;
  for (size_t s = 0; s + 1 < line.size(); ++s) {
    const Vec3 a = line[s], b = line[s + 1];
    const double len2 = (b - a).squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
    const double d = (a + t * (b - a) - p).squaredNorm();
    if (d < best) best = d, at = arc[s] + t * (arc[s + 1] - arc[s]);
  }
  gap = std::sqrt(best);
  return at;
}

// The curve's polyline with its ends moved onto the ports: points within `reach` of a port
// are dropped and the port joined to the rest by a chord laid back onto the surface. Empty if
// a chord still passes through the object (a thin part): that candidate is given up.
struct PortChords {
  int head = 0, tail = 0;  ///< points of the polyline on the chord at its start, at its end
};
Polyline attach_to_ports(const Polyline& line, const Vec3& start, const Vec3& end, double reach,
                         const TriangleTree& tree, double step, PortChords& chords) {
  size_t first = 0, last = line.size() - 1;
  while (first + 1 < last && (line[first] - start).norm() < reach) ++first;
  while (last > first + 1 && (line[last] - end).norm() < reach) --last;
  const Polyline head = lay_on_surface(tree, {start, line[first]}, step);
  const Polyline tail = lay_on_surface(tree, {line[last], end}, step);
  for (const Polyline* chord : {&head, &tail})
    for (const Vec3& p : densify(*chord, 0.5e-3))
      if (tree.distance(p) > 0.5e-3 && tree.inside(p)) return {};
  Polyline out = head;
  out.insert(out.end(), line.begin() + first + 1, line.begin() + last);
  out.insert(out.end(), tail.begin(), tail.end());
  chords = {static_cast<int>(head.size()), static_cast<int>(tail.size())};
  return out;
}

// Whether segments [p0, p1] and [q0, q1], seen along `normal`, cross properly (not merely touch).
bool cross_seen_along(const Vec3& normal, const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  const auto orient = [&](const Vec3& a, const Vec3& b, const Vec3& c) { return (b - a).cross(c - a).dot(normal); };
  const double d1 = orient(q0, q1, p0), d2 = orient(q0, q1, p1), d3 = orient(p0, p1, q0), d4 = orient(p0, p1, q1);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

// How often the chord `points[0 .. count)` (starting at the port at arc `port_arc` of `loop`)
// properly crosses that loop within `window` of the port, the port itself not counted.
int own_loop_crossings(const Polyline& points, int count, const SurfaceCurve& loop, const std::vector<double>& arc,
                       double port_arc, double window, const TriangleTree& tree, double near, double margin) {
  const double length = arc.back();
  int crossings = 0;
  for (int s = 0; s + 1 < static_cast<int>(loop.points.size()); ++s) {
    const double mid = 0.5 * (arc[s] + arc[s + 1]);
    if (circular_distance(mid, port_arc, length) > window + 0.5 * (arc[s + 1] - arc[s])) continue;
    for (int k = 0; k + 1 < count; ++k) {
      const SegmentApproach ap = segment_approach(points[k], points[k + 1], loop.points[s], loop.points[s + 1]);
      if (ap.distance > near) continue;
      const Vec3 at = points[k] + ap.s * (points[k + 1] - points[k]);
      if ((at - points[0]).norm() < margin) continue;
      crossings += cross_seen_along(outward_normal(tree, at, near), points[k], points[k + 1], loop.points[s],
                                    loop.points[s + 1]);
    }
  }
  return crossings;
}

// Crossings the face-by-face search cannot see: those of the chords joining curves to their
// ports (laid on the surface point by point, so their segments lie in no face) with any other
// curve. A pair of segments, at least one of them on a chord, crosses when it comes within
// `near` and, seen along the surface normal there, the two cross. `lines` without chords
// (loops) are only crossed.
struct ChordCrossing {
  int a, sa, b, sb;
  double s, t;  ///< parameters on the two segments
};
std::vector<ChordCrossing> chord_crossings(const std::vector<const Polyline*>& lines,
                                           const std::vector<PortChords>& chords, const TriangleTree& tree,
                                           double near) {
  const auto on_chord = [&](int c, int seg) {
    const int n = static_cast<int>(lines[c]->size());
    return seg < chords[c].head - 1 || seg >= n - chords[c].tail;
  };
  // Every segment in the grid cells its box overlaps: cells of about a mesh edge (near is
  // 0.05 edge), so a segment falls into a few.
  const double cell = std::max(20 * near, 1e-12);
  const auto key = [&](const Eigen::Vector3i& i) {
    return (int64_t(i.x()) * 73856093) ^ (int64_t(i.y()) * 19349663) ^ (int64_t(i.z()) * 83492791);
  };
  const auto cells_of = [&](const Vec3& p, const Vec3& q, auto visit) {
    const Eigen::Vector3i lo = ((p.cwiseMin(q).array() - near) / cell).floor().cast<int>();
    const Eigen::Vector3i hi = ((p.cwiseMax(q).array() + near) / cell).floor().cast<int>();
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z) visit(key({x, y, z}));
  };
  std::unordered_map<int64_t, std::vector<std::pair<int, int>>> grid;
  for (int c = 0; c < static_cast<int>(lines.size()); ++c) {
    const Polyline& line = *lines[c];
    for (int s = 0; s + 1 < static_cast<int>(line.size()); ++s)
      cells_of(line[s], line[s + 1], [&](int64_t k) { grid[k].push_back({c, s}); });
  }
  std::vector<ChordCrossing> found;
  std::set<std::array<int, 4>> reported;  // a pair spanning several cells is met in each
  const auto boxes_apart = [near](const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
    return ((p0.cwiseMin(p1).array() - near) > q0.cwiseMax(q1).array()).any() ||
           ((q0.cwiseMin(q1).array() - near) > p0.cwiseMax(p1).array()).any();
  };
  for (int a = 0; a < static_cast<int>(lines.size()); ++a) {
    const Polyline& la = *lines[a];
    for (int sa = 0; sa + 1 < static_cast<int>(la.size()); ++sa) {
      if (!on_chord(a, sa)) continue;
      cells_of(la[sa], la[sa + 1], [&](int64_t k) {
        const auto it = grid.find(k);
        if (it == grid.end()) return;
        for (const auto& [b, sb] : it->second) {
          // A pair of chord segments is met from both lines: taken from the lower one only.
          if (b == a || (b < a && on_chord(b, sb))) continue;
          const Polyline& lb = *lines[b];
          if (boxes_apart(la[sa], la[sa + 1], lb[sb], lb[sb + 1])) continue;
          const SegmentApproach ap = segment_approach(la[sa], la[sa + 1], lb[sb], lb[sb + 1]);
          if (ap.distance > near) continue;
          const Vec3 at = la[sa] + ap.s * (la[sa + 1] - la[sa]);
          if (cross_seen_along(outward_normal(tree, at, near), la[sa], la[sa + 1], lb[sb], lb[sb + 1]) &&
              reported.insert({a, sa, b, sb}).second)
            found.push_back({a, sa, b, sb, ap.s, ap.t});
        }
      });
    }
  }
  return found;
}

// Whether the polyline leaves the loop point at `arc` at more than 30° to the loop's tangent,
// measured over the same reach the knot's rotation is read over.
bool crosses_loop_at(const Polyline& line, const SurfaceCurve& loop, const std::vector<double>& arc, double at) {
  const double reach = 0.01;
  const Vec3 tangent = (point_at_arc(loop, arc, at + reach) - point_at_arc(loop, arc, at - reach)).normalized();
  const Vec3 away = (point_at_arc_length(line, reach) - line.front()).normalized();
  return std::abs(away.dot(tangent)) < std::cos(M_PI / 6);
}

}  // namespace

CurveNetwork build_curve_network(const TriMesh& mesh, const std::vector<KeyLoop>& loops,
                                 const TraceResult& trace, int port_stride,
                                 const std::vector<char>& active) {
  const MeshAdjacency adj(mesh);
  const TriangleTree tree(mesh);
  const double scale = bounding_box(mesh).diagonal(), edge = mean_edge_length(mesh);
  CurveNetwork net;
  const int nl = static_cast<int>(loops.size());
  std::vector<std::vector<double>> arcs(nl);
  // Ports: every `port_stride` seeds, at the middle seed of their group.
  auto port_of_seed = [&](int loop, int seed) {
    const int ports = static_cast<int>(net.port_arcs[loop].size());
    return std::min(seed / port_stride, ports - 1);
  };
  for (int l = 0; l < nl; ++l) {
    arcs[l] = arc_lengths(loops[l].curve);
    const auto& seeds = trace.seed_arcs[l];
    const int ports = std::max(1, static_cast<int>(seeds.size()) / port_stride);
    std::vector<double> port_arc;
    std::vector<Vec3> pts;
    for (int p = 0; p < ports; ++p) {
      const int lo = p * port_stride, hi = (p == ports - 1) ? static_cast<int>(seeds.size()) - 1 : lo + port_stride - 1;
      const double a = seeds[(lo + hi) / 2];
      port_arc.push_back(a);
      pts.push_back(point_at_arc(loops[l].curve, arcs[l], a));
    }
    net.port_arcs.push_back(std::move(port_arc));
    net.loop_lengths.push_back(arcs[l].back());
    net.port_points.push_back(std::move(pts));
  }
  net.active = active;
  net.ending_side = ending_sides(loops, trace, active);
  for (int l = 0; l < nl; ++l)
    if (!active[l]) net.ending_side[l] = 0;

  // Loop–loop crossings: knots of degree 4 already.
  std::vector<std::vector<double>> crossing_arcs(nl);
  std::vector<const SurfaceCurve*> loop_curves;
  for (const KeyLoop& l : loops) loop_curves.push_back(&l.curve);
  const CurveFaceIndex loop_index(mesh, adj, loop_curves);  // once: hundreds of loops on a perforated part
  for (int a = 0; a < nl; ++a)
    for (int b : curves_sharing_faces(mesh, adj, loops[a].curve, loop_index)) {
      if (b <= a || !active[a] || !active[b]) continue;
      for (const Vec3& p : curve_crossings(mesh, adj, loops[a].curve, loop_index, b, loops[b].curve)) {
        Node node;
        node.kind = NodeKind::kLoopCrossing;
        node.position = p;
        node.loop = {a, b};
        node.arc = {arc_of_point(loops[a].curve, arcs[a], p), arc_of_point(loops[b].curve, arcs[b], p)};
        crossing_arcs[a].push_back(node.arc[0]);
        crossing_arcs[b].push_back(node.arc[1]);
        net.nodes.push_back(node);
      }
    }

  std::map<std::pair<int, int>, int> loop_node;  // (loop, port) → node
  auto node_at = [&](int loop, int port) {
    const auto [it, fresh] = loop_node.emplace(std::make_pair(loop, port), static_cast<int>(net.nodes.size()));
    if (fresh) {
      Node node;
      node.kind = NodeKind::kLoopNode;
      node.position = net.port_points[loop][port];
      node.loop = {loop, -1};
      node.arc = {net.port_arcs[loop][port], 0};
      node.port = port;
      net.nodes.push_back(node);
    }
    return it->second;
  };
  auto near_loop_crossing = [&](int loop, double arc) {
    const double spacing = arcs[loop].back() / net.port_arcs[loop].size();
    for (double c : crossing_arcs[loop])
      if (circular_distance(arc, c, arcs[loop].back()) < 1.5 * spacing) return true;
    return false;
  };

  std::vector<const SurfaceCurve*> candidate_curves;
  std::vector<PortChords> chords;  // per candidate
  for (int i = 0; i < static_cast<int>(trace.curves.size()); ++i) {
    const AssistantCurve& c = trace.curves[i];
    if (!active[c.from.loop] || !active[c.to.loop]) continue;
    if (net.ending_side[c.from.loop] == c.from.side || net.ending_side[c.to.loop] == c.to.side) continue;
    // The arrival moves to the nearest port of its loop, so chains can pass through loops.
    const auto& ports = net.port_arcs[c.to.loop];
    int end_port = 0;
    for (int p = 1; p < static_cast<int>(ports.size()); ++p)
      if (circular_distance(ports[p], c.to.arc, arcs[c.to.loop].back()) <
          circular_distance(ports[end_port], c.to.arc, arcs[c.to.loop].back()))
        end_port = p;
    const int start_port = port_of_seed(c.from.loop, c.seed);
    if (near_loop_crossing(c.from.loop, net.port_arcs[c.from.loop][start_port]) ||
        near_loop_crossing(c.to.loop, ports[end_port]))
      continue;
    Candidate cand;
    cand.trace_index = i;
    const Vec3 start = net.port_points[c.from.loop][start_port], end = net.port_points[c.to.loop][end_port];
    // Points this close to a port are replaced by a chord to it (less on short curves between
    // nearby loops, which must keep a middle).
    // A curve must leave and reach its loop across it (one that runs along the loop at a port
    // would leave the knot in the loop's own direction), and a chord that cuts once across a
    // bend of its own loop leaves the knot on the wrong side: then shorter chords are tried,
    // and if none will do the candidate is marked (the program takes it only as a relaxation).
    const double full_reach = std::min(edge * port_stride, 0.25 * c.curve.length());
    const double start_arc = net.port_arcs[c.from.loop][start_port], end_arc = ports[end_port];
    PortChords cand_chords, fallback_chords;
    Polyline fallback;  // the first that leaves its loops across them, on the wrong side or not
    bool attached = false;
    for (double shrink : {1.0, 0.5, 0.25}) {
      const double reach = shrink * full_reach;
      cand.polyline = attach_to_ports(c.curve.points, start, end, reach, tree, 0.25 * edge, cand_chords);
      if (cand.polyline.size() < 2) break;  // a chord through a thin part: given up
      if (!crosses_loop_at(cand.polyline, loops[c.from.loop].curve, arcs[c.from.loop], start_arc) ||
          !crosses_loop_at(reversed(cand.polyline), loops[c.to.loop].curve, arcs[c.to.loop], end_arc))
        continue;
      if (fallback.empty()) fallback = cand.polyline, fallback_chords = cand_chords;
      const double window = reach + 2 * edge, near = 0.05 * edge, margin = 1e-6 * scale;
      const Polyline tail_from_port = reversed(cand.polyline);
      if (own_loop_crossings(cand.polyline, cand_chords.head, loops[c.from.loop].curve, arcs[c.from.loop], start_arc,
                             window, tree, near, margin) % 2 ||
          own_loop_crossings(tail_from_port, cand_chords.tail, loops[c.to.loop].curve, arcs[c.to.loop], end_arc, window,
                             tree, near, margin) % 2)
        continue;
      attached = true;
      break;
    }
    if (!attached) {
      if (fallback.empty()) continue;
      cand.polyline = std::move(fallback);
      cand_chords = fallback_chords;
      cand.wrong_side_chord = true;
    }
    cand.start_node = node_at(c.from.loop, start_port);
    cand.end_node = node_at(c.to.loop, end_port);
    if (cand.start_node == cand.end_node && c.from.side == c.to.side) continue;  // a dead loop
    cand.start_side = c.from.side;
    cand.end_side = c.to.side;
    cand.start_loop = c.from.loop;
    cand.end_loop = c.to.loop;
    cand.arc.assign(cand.polyline.size(), 0.0);
    for (size_t k = 1; k < cand.polyline.size(); ++k)
      cand.arc[k] = cand.arc[k - 1] + (cand.polyline[k] - cand.polyline[k - 1]).norm();
    cand.length = cand.arc.back();
    net.candidates.push_back(std::move(cand));
    candidate_curves.push_back(&c.curve);
    chords.push_back(cand_chords);
  }

  // One search over the chords, against the candidates and the active loops (the loops come
  // after the candidates in `lines`).
  const double chord_near = 0.05 * edge;
  std::vector<ChordCrossing> with_chords;
  {
    std::vector<const Polyline*> lines;
    std::vector<PortChords> line_chords = chords;
    std::vector<int> line_loop;  // per line after the candidates: its loop
    for (const Candidate& cd : net.candidates) lines.push_back(&cd.polyline);
    for (int l = 0; l < nl; ++l)
      if (active[l]) lines.push_back(&loops[l].curve.points), line_chords.push_back({}), line_loop.push_back(l);
    const int nc = static_cast<int>(net.candidates.size());
    // A chord that crosses another key loop would pass a rope through it without a knot: such
    // a candidate is given up.
    std::vector<char> crossing_a_loop(nc, 0);
    const double margin = 1e-6 * scale;
    const std::vector<ChordCrossing> found = chord_crossings(lines, line_chords, tree, chord_near);
    for (const ChordCrossing& x : found) {
      if (x.b < nc) continue;
      const Candidate& cd = net.candidates[x.a];
      const double at = cd.arc[x.sa] + x.s * (cd.arc[x.sa + 1] - cd.arc[x.sa]);
      if (at <= margin || at >= cd.length - margin) continue;  // at its own port
      // Its own loop was checked when the chord was laid (an even number of crossings is a
      // bend cut across and back).
      const bool head = x.sa < chords[x.a].head - 1;
      if (line_loop[x.b - nc] != (head ? cd.start_loop : cd.end_loop)) crossing_a_loop[x.a] = 1;
    }
    std::vector<int> renumbered(nc, -1);
    int kept = 0;
    for (int c = 0; c < nc; ++c)
      if (!crossing_a_loop[c]) {
        if (kept != c) net.candidates[kept] = std::move(net.candidates[c]);
        candidate_curves[kept] = candidate_curves[c];
        chords[kept] = chords[c];
        renumbered[c] = kept++;
      }
    net.candidates.resize(kept);
    candidate_curves.resize(kept);
    chords.resize(kept);
    // Crossings of two kept candidates, in the new numbering.
    for (ChordCrossing x : found)
      if (x.b < nc && renumbered[x.a] >= 0 && renumbered[x.b] >= 0) {
        x.a = renumbered[x.a];
        x.b = renumbered[x.b];
        with_chords.push_back(x);
      }
  }

  // Crossings between candidates, found face by face.
  const CurveFaceIndex index(mesh, adj, candidate_curves);
  const double tol = 1e-10 * scale, end_margin = 1e-6 * scale;
  std::map<std::pair<int, int>, std::vector<std::array<double, 2>>> seen;
  // A crossing of candidates a and b at arc positions at_a, at_b (point `at`, directions da, db
  // there), unless it is where they end or already known.
  const auto add_crossing = [&](int a, int b, double at_a, double at_b, const Vec3& at, const Vec3& da,
                                const Vec3& db) {
    if (a > b) std::swap(a, b), std::swap(at_a, at_b);
    const auto& arc_a = net.candidates[a].arc;
    const auto& arc_b = net.candidates[b].arc;
    if (at_a < end_margin || at_b < end_margin || at_a > arc_a.back() - end_margin ||
        at_b > arc_b.back() - end_margin)
      return;  // curves sharing a port, or meeting where they end: not a crossing
    auto& known = seen[{a, b}];
    const bool duplicate = std::any_of(known.begin(), known.end(), [&](const std::array<double, 2>& k) {
      return std::abs(k[0] - at_a) < end_margin && std::abs(k[1] - at_b) < end_margin;
    });
    if (duplicate) return;
    known.push_back({at_a, at_b});
    Crossing x;
    x.curve = {a, b};
    x.at = {at_a, at_b};
    x.angle = std::acos(std::clamp(std::abs(da.normalized().dot(db.normalized())), 0.0, 1.0));
    Node node;
    node.kind = NodeKind::kCurveCrossing;
    node.position = at;
    x.node = static_cast<int>(net.nodes.size());
    net.nodes.push_back(node);
    net.crossings.push_back(x);
  };
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto& entries = index.in_face(f);
    for (size_t i = 0; i < entries.size(); ++i)
      for (size_t j = i + 1; j < entries.size(); ++j) {
        int a = entries[i].curve, b = entries[j].curve, sa = entries[i].segment, sb = entries[j].segment;
        if (a == b) continue;
        if (a > b) std::swap(a, b), std::swap(sa, sb);
        const SurfaceCurve& ca = *candidate_curves[a];
        const SurfaceCurve& cb = *candidate_curves[b];
        const SegmentApproach ap = segment_approach(ca.points[sa], ca.points[sa + 1], cb.points[sb], cb.points[sb + 1]);
        if (ap.distance > tol) continue;
        // Arc positions on the candidates' polylines (their ends were moved onto ports, so
        // the traced curves' arc lengths do not carry over); a crossing in a dropped end part
        // is no crossing of the candidates.
        const Vec3 at = ca.points[sa] + ap.s * (ca.points[sa + 1] - ca.points[sa]);
        double gap_a = 0, gap_b = 0;
        const double at_a = arc_on_polyline(net.candidates[a].polyline, net.candidates[a].arc, at, gap_a);
        const double at_b = arc_on_polyline(net.candidates[b].polyline, net.candidates[b].arc, at, gap_b);
        if (gap_a > 1e-9 * scale || gap_b > 1e-9 * scale) continue;
        add_crossing(a, b, at_a, at_b, at, ca.points[sa + 1] - ca.points[sa], cb.points[sb + 1] - cb.points[sb]);
      }
  }
  for (const ChordCrossing& x : with_chords) {
    const Candidate &ca = net.candidates[x.a], &cb = net.candidates[x.b];
    const Vec3 da = ca.polyline[x.sa + 1] - ca.polyline[x.sa], db = cb.polyline[x.sb + 1] - cb.polyline[x.sb];
    const double at_a = ca.arc[x.sa] + x.s * (ca.arc[x.sa + 1] - ca.arc[x.sa]);
    const double at_b = cb.arc[x.sb] + x.t * (cb.arc[x.sb + 1] - cb.arc[x.sb]);
    add_crossing(x.a, x.b, at_a, at_b, ca.polyline[x.sa] + x.s * da, da, db);
  }
  return net;
}

std::vector<std::vector<int>> similar_curve_groups(const CurveNetwork& net, int max_clusters, std::uint64_t seed) {
  std::map<std::pair<int, int>, std::vector<std::pair<int, bool>>> by_side;  // → (candidate, reversed)
  for (int c = 0; c < static_cast<int>(net.candidates.size()); ++c) {
    const Candidate& cd = net.candidates[c];
    by_side[{cd.start_loop, cd.start_side}].push_back({c, false});
    if (!(cd.end_loop == cd.start_loop && cd.end_side == cd.start_side))
      by_side[{cd.end_loop, cd.end_side}].push_back({c, true});
  }
  std::vector<std::vector<int>> groups;
  for (const auto& [key, members] : by_side) {
    if (members.size() < 2) continue;
    std::vector<Polyline> shapes;
    for (const auto& [c, rev] : members)
      shapes.push_back(rev ? reversed(net.candidates[c].polyline) : net.candidates[c].polyline);
    const std::uint64_t side_seed = seed * 1000003ull + key.first * 2 + (key.second > 0);
    const std::vector<int> label = cluster_curves(shapes, max_clusters, side_seed);
    std::map<int, std::vector<int>> clusters;
    for (size_t i = 0; i < members.size(); ++i) clusters[label[i]].push_back(members[i].first);
    for (auto& [l, group] : clusters) {
      std::sort(group.begin(), group.end());
      group.erase(std::unique(group.begin(), group.end()), group.end());
      if (group.size() >= 2) groups.push_back(group);
    }
  }
  return groups;
}

}  // namespace ropenet::network_detail
