// Tying a reinforcement loop into the net as it stands
// (docs/decisions/039-tie-in-loop.md).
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

// Whether boxes a and b come within d of each other.
bool boxes_near(const Box3& a, const Box3& b, double d) {
  return !((a.min - b.max).array() > d).any() && !((b.min - a.max).array() > d).any();
}

Box3 segment_box(const Vec3& a, const Vec3& b) {
  Box3 box;
  box.extend(a), box.extend(b);
  return box;
}

std::vector<double> arcs_of(const Polyline& line) {
  std::vector<double> arc(line.size(), 0);
  for (size_t i = 1; i < line.size(); ++i) arc[i] = arc[i - 1] + (line[i] - line[i - 1]).norm();
  return arc;
}

std::vector<Crossing> find_crossings(const RopeGraph& net, const Polyline& lifted, const std::vector<Vec3>& normals,
                                     double max_rise, std::string& why_not) {
  const std::vector<double> loop_arc = arcs_of(lifted);
  std::vector<Box3> loop_boxes;
  for (size_t j = 1; j < lifted.size(); ++j) loop_boxes.push_back(segment_box(lifted[j - 1], lifted[j]));
  std::vector<Crossing> out;
  for (int e = 0; e < net.num_edges(); ++e) {
    const Polyline& rope = net.edges[e].polyline;
    double arc = 0;
    for (size_t i = 1; i < rope.size(); ++i) {
      const double len = (rope[i] - rope[i - 1]).norm();
      const Box3 rope_box = segment_box(rope[i - 1], rope[i]);
      for (size_t j = 1; j < lifted.size(); ++j) {
        // A rope far above the loop still crosses it seen along the normal: the margin finds it.
        if (!boxes_near(rope_box, loop_boxes[j - 1], 4 * max_rise)) continue;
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

// The tied net, built in steps: the ropes split at the crossings, the loop's pieces between
// them, then every knot's rotation. Each step returns the reason it cannot go on, or "".
class TiedNet {
 public:
  TiedNet(const RopeGraph& net, std::vector<Crossing> crossings, const TieInOptions& opt)
      : net_(net), crossings_(std::move(crossings)), opt_(opt), first_new_(net.num_nodes()),
        at_(crossings_.size()), end_of_(net.num_edges()) {
    out_.nodes = net.nodes;
  }

  // Each rope cut into pieces at its crossings; a crossing near a knot moves a knot's size
  // from it along the rope (the loop's ends are drawn to it: the tightening straightens the
  // detour).
  std::string split_ropes() {
    for (int e = 0; e < net_.num_edges(); ++e) {
      const Polyline& line = net_.edges[e].polyline;
      const std::vector<double> arc = arcs_of(line);
      std::vector<int> here;  // crossings on this rope, along it
      for (size_t i = 0; i < crossings_.size(); ++i)
        if (crossings_[i].edge == e) here.push_back(static_cast<int>(i));
      std::sort(here.begin(), here.end(), [&](int a, int b) { return crossings_[a].rope_arc < crossings_[b].rope_arc; });
      if (!here.empty() && arc.back() < 2 * opt_.min_gap) return "rope " + std::to_string(e) + " is too short for a knot";
      std::vector<double> arcs;
      for (int i : here) {
        Crossing& c = crossings_[i];
        const double moved = std::clamp(c.rope_arc, opt_.min_gap, arc.back() - opt_.min_gap);
        if (moved != c.rope_arc) c.rope_arc = moved, c.at = point_at_arc_length(line, moved);
        arcs.push_back(c.rope_arc);
      }
      if (crowded(arcs, opt_.min_gap)) return "two crossings closer than a knot on rope " + std::to_string(e);
      add_rope_pieces(e, here, arc);
    }
    for (size_t i = 0; i < crossings_.size(); ++i) out_.nodes.push_back(crossings_[i].at);
    return "";
  }

  // The new knots must stay a knot's size from each other and from every old knot (the loop
  // may pass a knot on another rope).
  std::string check_spacing() const {
    for (size_t i = 0; i < crossings_.size(); ++i) {
      for (size_t j = 0; j < i; ++j)
        if ((crossings_[i].at - crossings_[j].at).norm() < opt_.min_gap)
          return "two of its knots would be closer than a knot's size";
      for (const Vec3& knot : net_.nodes)
        if ((crossings_[i].at - knot).norm() < opt_.min_gap)
          return "one of its knots would be closer than a knot's size to a knot of the net";
    }
    return "";
  }

  // The loop's pieces between its crossings, in order round it.
  void add_loop_pieces(const Polyline& lifted) {
    const std::vector<double> arc = arcs_of(lifted);
    const double length = arc.back();
    // The last piece runs on past the loop's end: the points twice round, arcs up to 2 × length.
    Polyline twice = lifted;
    twice.insert(twice.end(), lifted.begin() + 1, lifted.end());
    std::vector<double> arc2 = arc;
    for (size_t i = 1; i < lifted.size(); ++i) arc2.push_back(length + arc[i]);
    std::vector<int> round(crossings_.size());
    for (size_t i = 0; i < round.size(); ++i) round[i] = static_cast<int>(i);
    std::sort(round.begin(), round.end(), [&](int a, int b) { return crossings_[a].loop_arc < crossings_[b].loop_arc; });
    for (size_t k = 0; k < round.size(); ++k) {
      const int a = round[k], b = round[(k + 1) % round.size()];
      const double s0 = crossings_[a].loop_arc;
      const double s1 = crossings_[b].loop_arc + (k + 1 < round.size() ? 0 : length);
      const int id = out_.num_edges();
      out_.edges.push_back({{first_new_ + a, first_new_ + b},
                            piece_of(twice, arc2, s0, s1, crossings_[a].at, crossings_[b].at), EdgeKind::kReinforcement});
      at_[a][3] = {id, 0};  // loop out
      at_[b][2] = {id, 1};  // loop in
    }
  }

  // Old knots keep their order, naming the parts of their split ropes. A crossing's ropes go
  // counter-clockwise about the normal: rope out, the loop's half that leaves to its left,
  // rope in, the other half.
  RopeGraph with_rotations() {
    out_.rotation.resize(out_.nodes.size());
    for (int k = 0; k < net_.num_nodes(); ++k)
      for (int i = 0; i < 4; ++i) out_.rotation[k][i] = end_of_[net_.rotation[k][i].edge][net_.rotation[k][i].end];
    for (size_t i = 0; i < crossings_.size(); ++i) {
      const std::array<HalfEdgeRef, 4>& h = at_[i];  // rope in, rope out, loop in, loop out
      const Vec3 rope_out = halfedge_direction(out_, h[1], opt_.min_gap);
      const Vec3 loop_out = halfedge_direction(out_, h[3], opt_.min_gap);
      const bool loop_out_left = rope_out.cross(loop_out).dot(crossings_[i].normal) > 0;
      out_.rotation[first_new_ + i] = loop_out_left ? std::array<HalfEdgeRef, 4>{h[1], h[3], h[0], h[2]}
                                                     : std::array<HalfEdgeRef, 4>{h[1], h[2], h[0], h[3]};
    }
    return std::move(out_);
  }

 private:
  void add_rope_pieces(int e, const std::vector<int>& here, const std::vector<double>& arc) {
    const RopeEdge& old = net_.edges[e];
    int from = old.ends[0];
    double from_arc = 0;
    Vec3 from_at = old.polyline.front();
    for (size_t k = 0; k <= here.size(); ++k) {
      const bool last = k == here.size();
      const int to = last ? old.ends[1] : first_new_ + here[k];
      const double to_arc = last ? arc.back() : crossings_[here[k]].rope_arc;
      const Vec3 to_at = last ? old.polyline.back() : crossings_[here[k]].at;
      const int id = out_.num_edges();
      out_.edges.push_back({{from, to}, piece_of(old.polyline, arc, from_arc, to_arc, from_at, to_at), old.kind});
      if (k == 0) end_of_[e][0] = {id, 0};
      if (last) end_of_[e][1] = {id, 1};
      if (k > 0) at_[here[k - 1]][1] = {id, 0};  // rope out of the crossing before
      if (!last) at_[here[k]][0] = {id, 1};      // rope into this crossing
      from = to, from_arc = to_arc, from_at = to_at;
    }
  }

  const RopeGraph& net_;
  std::vector<Crossing> crossings_;
  const TieInOptions& opt_;
  const int first_new_;
  RopeGraph out_;
  std::vector<std::array<HalfEdgeRef, 4>> at_;     // per crossing: rope in, rope out, loop in, loop out
  std::vector<std::array<HalfEdgeRef, 2>> end_of_;  // per old edge: the half-edges for its two ends
};

// The loop lifted to the rope's clearance, with the normal of each segment's face (it orders
// the knots); closed (last point = first).
std::pair<Polyline, std::vector<Vec3>> lifted_loop(const SurfaceDistance& distance, const SurfaceCurve& loop,
                                                   double clearance) {
  const TriMesh& mesh = distance.tree().mesh();
  Polyline lifted;
  std::vector<Vec3> normals;
  for (int s = 0; s < loop.num_segments(); ++s) {
    const Vec3 n = loop.faces[s] >= 0 ? face_normal(mesh, loop.faces[s]) : distance.query(loop.points[s]).normal;
    normals.push_back(n);
    lifted.push_back(distance.push_out(loop.points[s] + clearance * n, clearance));
  }
  lifted.push_back(lifted.front());
  normals.push_back(normals.front());
  return {lifted, normals};
}

}  // namespace

TieInResult tie_in_loop(const SurfaceDistance& distance, const RopeGraph& net, const SurfaceCurve& loop,
                        const TieInOptions& opt) {
  TieInResult result;
  if (!loop.closed || loop.num_segments() < 3 || net.rotation.size() != net.nodes.size()) {
    result.why_not = "not a closed loop, or a net without its rotation";
    return result;
  }
  const auto [lifted, normals] = lifted_loop(distance, loop, opt.clearance);
  std::vector<Crossing> crossings = find_crossings(net, lifted, normals, opt.max_rise, result.why_not);
  if (!result.why_not.empty()) return result;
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
  TiedNet tied(net, std::move(crossings), opt);
  result.why_not = tied.split_ropes();
  if (result.why_not.empty()) result.why_not = tied.check_spacing();
  if (!result.why_not.empty()) return result;
  tied.add_loop_pieces(lifted);
  result.net = tied.with_rotations();
  return result;
}

}  // namespace ropenet
