// The curve network (paper §4.3, Fig. 8): candidates, loop nodes, crossings, ending loops.
#include "network/detail/curve_network.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "ropenet/core/aabb_tree.h"
#include "ropenet/core/knot_geometry.h"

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
Polyline attach_to_ports(const Polyline& line, const Vec3& start, const Vec3& end, double reach,
                         const TriangleTree& tree, double step) {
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
  return out;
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
  for (int a = 0; a < nl; ++a)
    for (int b = a + 1; b < nl; ++b) {
      if (!active[a] || !active[b]) continue;
      for (const Vec3& p : curve_crossings(mesh, adj, loops[a].curve, loops[b].curve)) {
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
    const double reach = std::min(edge * port_stride, 0.25 * c.curve.length());
    cand.polyline = attach_to_ports(c.curve.points, start, end, reach, tree, 0.25 * edge);
    if (cand.polyline.size() < 2) continue;
    // A curve must leave and reach its loop across it; one that runs along the loop at a port
    // would leave the knot in the loop's own direction.
    if (!crosses_loop_at(cand.polyline, loops[c.from.loop].curve, arcs[c.from.loop], net.port_arcs[c.from.loop][start_port]) ||
        !crosses_loop_at(reversed(cand.polyline), loops[c.to.loop].curve, arcs[c.to.loop], ports[end_port]))
      continue;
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
  }

  // Crossings between candidates, found face by face.
  const CurveFaceIndex index(mesh, adj, candidate_curves);
  const double tol = 1e-10 * scale, end_margin = 1e-6 * scale;
  std::map<std::pair<int, int>, std::vector<std::array<double, 2>>> seen;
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
        const auto& arc_a = net.candidates[a].arc;
        const auto& arc_b = net.candidates[b].arc;
        if (at_a < end_margin || at_b < end_margin || at_a > arc_a.back() - end_margin ||
            at_b > arc_b.back() - end_margin)
          continue;  // curves sharing a port, or meeting where they end: not a crossing
        auto& known = seen[{a, b}];
        const bool duplicate = std::any_of(known.begin(), known.end(), [&](const std::array<double, 2>& k) {
          return std::abs(k[0] - at_a) < end_margin && std::abs(k[1] - at_b) < end_margin;
        });
        if (duplicate) continue;
        known.push_back({at_a, at_b});
        const Vec3 da = (ca.points[sa + 1] - ca.points[sa]).normalized();
        const Vec3 db = (cb.points[sb + 1] - cb.points[sb]).normalized();
        Crossing x;
        x.curve = {a, b};
        x.at = {at_a, at_b};
        x.angle = std::acos(std::clamp(std::abs(da.dot(db)), 0.0, 1.0));
        Node node;
        node.kind = NodeKind::kCurveCrossing;
        node.position = at;
        x.node = static_cast<int>(net.nodes.size());
        net.nodes.push_back(node);
        net.crossings.push_back(x);
      }
  }
  return net;
}

}  // namespace ropenet::network_detail
