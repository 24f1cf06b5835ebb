// Tightness (paper eq. 14, §6.2) and penetration of a net.
#include "ropenet/tighten/net_metrics.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/shortest_rope.h"

namespace ropenet {
namespace {

// The part of `line` between arc lengths [from, to], with its end points interpolated.
Polyline sub_polyline(const Polyline& line, double from, double to) {
  Polyline out = {point_at_arc_length(line, from)};
  double s = 0;
  for (size_t i = 1; i < line.size(); ++i) {
    s += (line[i] - line[i - 1]).norm();
    if (s > from && s < to) out.push_back(line[i]);
  }
  out.push_back(point_at_arc_length(line, to));
  return out;
}

// Length of the shortest rope from `line`'s first point to `end`, starting from `line` with its
// last point carried to `end` and the points before it carried along in proportion.
double shortest_to(const SurfaceDistance& distance, Polyline line, const Vec3& end, const ShortenOptions& opt) {
  const Vec3 shift = end - line.back();
  const double length = std::max(polyline_length(line), 1e-12);
  Polyline carried = line;
  double s = 0;
  for (size_t i = 1; i < line.size(); ++i) {
    s += (line[i] - line[i - 1]).norm();
    carried[i] = distance.push_out(line[i] + (s / length) * shift, opt.clearance);
  }
  carried.back() = end;
  line.swap(carried);
  shorten_between_fixed_ends(distance, line, opt);
  return polyline_length(line);
}

// The rate of eq. (14) for one edge: the larger of the two sides, or nothing if its midpoint is
// off the surface.
std::optional<double> edge_tightness(const SurfaceDistance& distance, const Polyline& edge, const TightnessOptions& opt,
                                     const ShortenOptions& shorten) {
  const double length = polyline_length(edge);
  if (length < 4 * opt.step) return std::nullopt;  // too short to push its middle aside
  const Vec3 p = point_at_arc_length(edge, length / 2);
  const SurfaceDistance::Query at = distance.query(p);
  if (at.signed_distance > opt.contact) return std::nullopt;
  const Vec3 tangent = point_at_arc_length(edge, length / 2 + 0.5 * opt.step) -
                       point_at_arc_length(edge, length / 2 - 0.5 * opt.step);
  const Vec3 side = at.normal.cross(tangent).normalized();
  const Polyline first = sub_polyline(edge, 0, length / 2);
  const Polyline second = reversed(sub_polyline(edge, length / 2, length));
  double best = -1e300;
  for (const double sign : {1.0, -1.0}) {
    const Vec3 q = onto_offset(distance, p + sign * opt.step * side, opt.clearance);
    const double perturbed = shortest_to(distance, first, q, shorten) + shortest_to(distance, second, q, shorten);
    best = std::max(best, (perturbed - length) / (q - p).norm());
  }
  return best;
}

}  // namespace

Tightness net_tightness(const SurfaceDistance& distance, const RopeGraph& net, const TightnessOptions& opt) {
  ShortenOptions shorten;
  shorten.clearance = opt.clearance;
  shorten.spacing = opt.spacing;
  Tightness t;
  t.max = -1e300;
  t.min = 1e300;
  for (const RopeEdge& e : net.edges) {
    const std::optional<double> rate = edge_tightness(distance, e.polyline, opt, shorten);
    if (!rate) continue;
    t.max = std::max(t.max, *rate);
    t.min = std::min(t.min, *rate);
    t.mean += *rate;
    ++t.sampled_edges;
  }
  if (t.sampled_edges == 0) return Tightness{};
  t.mean /= t.sampled_edges;
  return t;
}

double max_penetration(const SurfaceDistance& distance, const RopeGraph& net, double spacing) {
  double deepest = 0;
  for (const RopeEdge& e : net.edges)
    for (const Vec3& p : densify(e.polyline, spacing)) deepest = std::max(deepest, -distance.query(p).signed_distance);
  return deepest;
}

}  // namespace ropenet
