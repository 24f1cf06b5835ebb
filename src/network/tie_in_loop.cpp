// Tying a reinforcement loop into the net as it stands (docs/design-notes.md, "Tying a loop
// into the net").
#include "ropenet/network/tie_in_loop.h"

#include <algorithm>
#include <cmath>

#include "ropenet/core/knot_geometry.h"

namespace ropenet {
namespace {

// A place where the loop crosses a rope: along the rope (edge, arc length) and along the loop.
struct Crossing {
  int edge = -1;
  double rope_arc = 0, loop_arc = 0;
  Vec3 at = Vec3::Zero();      ///< on the rope: the new knot
  Vec3 normal = Vec3::UnitZ();  ///< the surface's there, to order the four ropes
};

// Where segments [a, b] and [c, d] cross, seen along n: their parameters, or none. Half-open
// ([0, 1) on both), so a crossing at a shared point of two segments is found once.
std::optional<std::pair<double, double>> crossing_along(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                                                        const Vec3& n) {
  const Vec3 x = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized(), y = n.cross(x);
  const auto flat = [&](const Vec3& p) { return Eigen::Vector2d(p.dot(x), p.dot(y)); };
  const Eigen::Vector2d p = flat(a), r = flat(b) - p, q = flat(c), s = flat(d) - q;
  const double den = r.x() * s.y() - r.y() * s.x();
  if (std::abs(den) < 1e-18) return std::nullopt;  // parallel
  const Eigen::Vector2d w = q - p;
  const double t = (w.x() * s.y() - w.y() * s.x()) / den, u = (w.x() * r.y() - w.y() * r.x()) / den;
  if (t < 0 || t >= 1 || u < 0 || u >= 1) return std::nullopt;
  return std::make_pair(t, u);
}

struct Box {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  void add(const Vec3& p) { lo = lo.cwiseMin(p), hi = hi.cwiseMax(p); }
  bool near(const Box& o, double d) const {
    return !((lo - o.hi).array() > d).any() && !((o.lo - hi).array() > d).any();
  }
};

std::vector<Crossing> find_crossings(const RopeGraph& net, const Polyline& lifted, const std::vector<Vec3>& normals,
                                     double max_rise, std::string& why_not) {
  std::vector<double> loop_arc(lifted.size(), 0);
  for (size_t i = 1; i < lifted.size(); ++i) loop_arc[i] = loop_arc[i - 1] + (lifted[i] - lifted[i - 1]).norm();
  std::vector<Crossing> out;
  for (int e = 0; e < net.num_edges(); ++e) {
    const Polyline& rope = net.edges[e].polyline;
    double arc = 0;
    for (size_t i = 1; i < rope.size(); ++i) {
      const double len = (rope[i] - rope[i - 1]).norm();
      Box rb;
      rb.add(rope[i - 1]), rb.add(rope[i]);
      for (size_t j = 1; j < lifted.size(); ++j) {
        Box lb;
        lb.add(lifted[j - 1]), lb.add(lifted[j]);
        // A rope far above the loop still crosses it seen along the normal: the margin finds it.
        if (!rb.near(lb, 4 * max_rise)) continue;
        const auto hit = crossing_along(rope[i - 1], rope[i], lifted[j - 1], lifted[j], normals[j - 1]);
        if (!hit) continue;
        Crossing c;
        c.edge = e;
        c.rope_arc = arc + hit->first * len;
        c.loop_arc = loop_arc[j - 1] + hit->second * (loop_arc[j] - loop_arc[j - 1]);
        c.at = rope[i - 1] + hit->first * (rope[i] - rope[i - 1]);
        c.normal = normals[j - 1];
        const Vec3 on_loop = lifted[j - 1] + hit->second * (lifted[j] - lifted[j - 1]);
        const double rise = (c.at - on_loop).dot(c.normal);
        if (rise < -max_rise) continue;  // a rope on the far side of a thin part: no crossing
        if ((c.at - on_loop).norm() > max_rise) {
          why_not = "the loop passes under rope " + std::to_string(e) + " where it spans a hollow";
          return {};
        }
        out.push_back(c);
      }
      arc += len;
    }
  }
  return out;
}

// True if some two of the (arc) positions are closer than gap.
bool crowded(std::vector<double> arcs, double gap) {
  std::sort(arcs.begin(), arcs.end());
  for (size_t i = 1; i < arcs.size(); ++i)
    if (arcs[i] - arcs[i - 1] < gap) return true;
  return false;
}

// Two crossings of the same rope that follow each other along the rope and along the loop,
// closer than `gap` on the rope, are the loop touching the rope and turning back (a bigon with
// nothing inside): it is moved off, both crossings dropped, rather than tied twice in a knot's
// size.
std::vector<Crossing> without_touches(std::vector<Crossing> crossings, double gap) {
  std::vector<int> round(crossings.size());
  for (size_t i = 0; i < round.size(); ++i) round[i] = static_cast<int>(i);
  std::sort(round.begin(), round.end(), [&](int a, int b) { return crossings[a].loop_arc < crossings[b].loop_arc; });
  std::vector<bool> drop(crossings.size(), false);
  for (size_t k = 0; k + 1 < round.size() + (round.size() > 2 ? 1 : 0); ++k) {
    const int a = round[k], b = round[(k + 1) % round.size()];
    if (drop[a] || drop[b] || crossings[a].edge != crossings[b].edge) continue;
    if (std::abs(crossings[a].rope_arc - crossings[b].rope_arc) >= gap) continue;
    bool between = false;  // another crossing of the rope between them
    for (size_t i = 0; i < crossings.size(); ++i) {
      const double lo = std::min(crossings[a].rope_arc, crossings[b].rope_arc);
      const double hi = std::max(crossings[a].rope_arc, crossings[b].rope_arc);
      between |= static_cast<int>(i) != a && static_cast<int>(i) != b && crossings[i].edge == crossings[a].edge &&
                 crossings[i].rope_arc > lo && crossings[i].rope_arc < hi;
    }
    if (!between) drop[a] = drop[b] = true;
  }
  std::vector<Crossing> kept;
  for (size_t i = 0; i < crossings.size(); ++i)
    if (!drop[i]) kept.push_back(crossings[i]);
  return kept;
}

// The part of `line` between arc lengths s0 < s1, starting at `from` and ending at `to`.
Polyline piece_of(const Polyline& line, const std::vector<double>& arc, double s0, double s1, const Vec3& from,
                  const Vec3& to) {
  Polyline out = {from};
  for (size_t i = 0; i < line.size(); ++i)
    if (arc[i] > s0 && arc[i] < s1) out.push_back(line[i]);
  out.push_back(to);
  return out;
}

std::vector<double> arcs_of(const Polyline& line) {
  std::vector<double> arc(line.size(), 0);
  for (size_t i = 1; i < line.size(); ++i) arc[i] = arc[i - 1] + (line[i] - line[i - 1]).norm();
  return arc;
}

}  // namespace

TieInResult tie_in_loop(const SurfaceDistance& distance, const RopeGraph& net, const SurfaceCurve& loop,
                        const TieInOptions& opt) {
  TieInResult result;
  if (!loop.closed || loop.num_segments() < 3 || net.rotation.size() != net.nodes.size()) {
    result.why_not = "not a closed loop, or a net without its rotation";
    return result;
  }
  // The loop lifted to the rope's clearance; the normal of each segment's face orders the knots.
  const TriMesh& mesh = distance.tree().mesh();
  Polyline lifted;
  std::vector<Vec3> normals;
  for (int s = 0; s < loop.num_segments(); ++s) {
    const Vec3 n = loop.faces[s] >= 0 ? face_normal(mesh, loop.faces[s]) : distance.query(loop.points[s]).normal;
    normals.push_back(n);
    lifted.push_back(distance.push_out(loop.points[s] + opt.clearance * n, opt.clearance));
  }
  lifted.push_back(lifted.front());
  normals.push_back(normals.front());

  std::vector<Crossing> crossings = find_crossings(net, lifted, normals, opt.max_rise, result.why_not);
  if (!result.why_not.empty()) return result;
  result.crossings = static_cast<int>(crossings.size());
  if (crossings.empty()) {
    result.why_not = "the loop crosses no rope of the net";
    return result;
  }
  crossings = without_touches(std::move(crossings), opt.min_gap);
  result.crossings = static_cast<int>(crossings.size());
  if (crossings.empty()) {
    result.why_not = "the loop only touches ropes of the net";
    return result;
  }
  const std::vector<double> loop_arc = arcs_of(lifted);

  RopeGraph out;
  out.nodes = net.nodes;
  const int first_new = net.num_nodes();
  out.nodes.resize(first_new + crossings.size());  // placed once the crossings near knots have moved
  // Per crossing, its four half-edges: rope in (ending at it), rope out, loop in, loop out.
  std::vector<std::array<HalfEdgeRef, 4>> at(crossings.size());
  // Per old edge, the new half-edges that stand for its two ends.
  std::vector<std::array<HalfEdgeRef, 2>> end_of(net.num_edges());

  for (int e = 0; e < net.num_edges(); ++e) {
    const RopeEdge& old = net.edges[e];
    const std::vector<double> arc = arcs_of(old.polyline);
    std::vector<int> here;  // crossings on this edge, along it
    for (size_t i = 0; i < crossings.size(); ++i)
      if (crossings[i].edge == e) here.push_back(static_cast<int>(i));
    std::sort(here.begin(), here.end(), [&](int a, int b) { return crossings[a].rope_arc < crossings[b].rope_arc; });
    // A crossing near a knot is tied a knot's size from it along the rope: the loop's ends
    // there are drawn to it (the tightening straightens the detour).
    std::vector<double> arcs;
    for (int i : here) {
      Crossing& c = crossings[i];
      const double moved = std::clamp(c.rope_arc, opt.min_gap, arc.back() - opt.min_gap);
      if (moved != c.rope_arc) c.rope_arc = moved, c.at = point_at_arc_length(old.polyline, moved);
      arcs.push_back(c.rope_arc);
    }
    if (!here.empty() && (arc.back() < 2 * opt.min_gap || crowded(arcs, opt.min_gap))) {
      result.why_not = "two crossings closer than a knot, or a rope too short for one, on rope " + std::to_string(e);
      return result;
    }
    int from = old.ends[0];
    double from_arc = 0;
    Vec3 from_at = old.polyline.front();
    for (size_t k = 0; k <= here.size(); ++k) {
      const bool last = k == here.size();
      const int to = last ? old.ends[1] : first_new + here[k];
      const double to_arc = last ? arc.back() : crossings[here[k]].rope_arc;
      const Vec3 to_at = last ? old.polyline.back() : crossings[here[k]].at;
      const int id = out.num_edges();
      out.edges.push_back({{from, to}, piece_of(old.polyline, arc, from_arc, to_arc, from_at, to_at), old.kind});
      if (k == 0) end_of[e][0] = {id, 0};
      if (last) end_of[e][1] = {id, 1};
      if (k > 0) at[here[k - 1]][1] = {id, 0};  // rope out of the crossing before
      if (!last) at[here[k]][0] = {id, 1};      // rope into this crossing
      from = to, from_arc = to_arc, from_at = to_at;
    }
  }

  for (size_t i = 0; i < crossings.size(); ++i) out.nodes[first_new + i] = crossings[i].at;

  // The new knots, each now a knot's size along its rope from the old ones, must stay as far
  // from each other and from every old knot (the loop may pass a knot on another rope).
  for (size_t i = 0; i < crossings.size(); ++i) {
    for (size_t j = 0; j < i; ++j)
      if ((crossings[i].at - crossings[j].at).norm() < opt.min_gap) {
        result.why_not = "two of its knots would be closer than a knot's size";
        return result;
      }
    for (const Vec3& knot : net.nodes)
      if ((crossings[i].at - knot).norm() < opt.min_gap) {
        result.why_not = "one of its knots would be closer than a knot's size to a knot of the net";
        return result;
      }
  }

  // The loop's pieces between its crossings, in order round it.
  std::vector<int> round(crossings.size());
  for (size_t i = 0; i < round.size(); ++i) round[i] = static_cast<int>(i);
  std::sort(round.begin(), round.end(), [&](int a, int b) { return crossings[a].loop_arc < crossings[b].loop_arc; });
  const double length = loop_arc.back();
  for (size_t k = 0; k < round.size(); ++k) {
    const int a = round[k], b = round[(k + 1) % round.size()];
    const double s0 = crossings[a].loop_arc;
    const double s1 = k + 1 < round.size() ? crossings[b].loop_arc : crossings[b].loop_arc + length;
    // Past the loop's end the arc wraps: take the lifted points twice round.
    Polyline twice = lifted;
    twice.insert(twice.end(), lifted.begin() + 1, lifted.end());
    std::vector<double> arc2 = loop_arc;
    for (size_t i = 1; i < lifted.size(); ++i) arc2.push_back(length + loop_arc[i]);
    const int id = out.num_edges();
    out.edges.push_back({{first_new + a, first_new + b}, piece_of(twice, arc2, s0, s1, crossings[a].at, crossings[b].at),
                         EdgeKind::kReinforcement});
    at[a][3] = {id, 0};  // loop out
    at[b][2] = {id, 1};  // loop in
  }

  out.rotation.resize(out.nodes.size());
  for (int k = 0; k < net.num_nodes(); ++k)
    for (int i = 0; i < 4; ++i) {
      const HalfEdgeRef h = net.rotation[k][i];
      out.rotation[k][i] = end_of[h.edge][h.end];
    }
  // A crossing's ropes counter-clockwise about the normal: rope out, then the loop's half that
  // leaves to the left of it, rope in, the other half.
  for (size_t i = 0; i < crossings.size(); ++i) {
    const int k = first_new + static_cast<int>(i);
    const Vec3 rope_out = halfedge_direction(out, at[i][1], opt.min_gap);
    const Vec3 loop_out = halfedge_direction(out, at[i][3], opt.min_gap);
    const bool loop_out_left = rope_out.cross(loop_out).dot(crossings[i].normal) > 0;
    out.rotation[k] = loop_out_left ? std::array<HalfEdgeRef, 4>{at[i][1], at[i][3], at[i][0], at[i][2]}
                                    : std::array<HalfEdgeRef, 4>{at[i][1], at[i][2], at[i][0], at[i][3]};
  }
  result.net = std::move(out);
  return result;
}

}  // namespace ropenet
