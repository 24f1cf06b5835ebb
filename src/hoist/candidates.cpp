// Anchor candidates (paper §5.2 "Candidate pairs of anchor points").
#include "ropenet/hoist/candidates.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace ropenet {
namespace {

struct Frame2 {
  Vec3 up, x, y;  // y = up × x: a horizontal basis
};

Frame2 horizontal_frame(const Vec3& up) {
  Frame2 f;
  f.up = up.normalized();
  f.x = (std::abs(f.up.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(f.up).normalized();
  f.y = f.up.cross(f.x);
  return f;
}

// The vertical and the hook an object hangs from when it hangs from two slings.
struct Hang {
  Vec3 up, lift;
  double tilt = 0;
};

class Rules {
 public:
  Rules(const TriangleTree& object, const Vec3& cog, const Vec3& lift, const Vec3& up, const CandidateOptions& o)
      : object_(object), cog_(cog), level_{up.normalized(), lift, 0}, opt_(o) {}

  const Hang& level() const { return level_; }

  // Angle of the sling from p to the hook above the horizontal of `hang`.
  static double sling_angle(const Vec3& p, const Hang& hang) {
    return std::asin(std::clamp((hang.lift - p).normalized().dot(hang.up), -1.0, 1.0));
  }

  // An anchor on its own: away from knots, above the centre of gravity, a sling in the angle
  // range that reaches the hook without touching the object.
  bool qualifies(const NetPoint& p, double edge_length, const Hang& hang) const {
    if (p.knot < 0 && (p.arc < opt_.end_margin || p.arc > edge_length - opt_.end_margin)) return false;
    if ((p.position - cog_).dot(hang.up) <= 0) return false;
    const double a = sling_angle(p.position, hang);
    if (a < opt_.min_sling_angle || a > opt_.max_sling_angle) return false;
    // The sling starts a little off the net (the rope's own point is at the clearance).
    const Vec3 dir = (hang.lift - p.position).normalized();
    return !object_.first_intersection(p.position + 2e-3 * dir, hang.lift).has_value();
  }

  // The object hung from anchors at a and b turns until its centre of gravity is in their
  // slings' plane: its vertical is up turned the least way into the plane through a, b and the
  // centre of gravity, and the hook is on that vertical as far from the centre of gravity as
  // the level lift point. None where the plane is vertical no way (a, b and the centre of
  // gravity in one line, or the plane horizontal).
  std::optional<Hang> hang_from(const Vec3& a, const Vec3& b) const {
    const Vec3 normal = (a - cog_).cross(b - cog_);
    if (normal.norm() <= 1e-12 * (a - cog_).norm() * (b - cog_).norm()) return std::nullopt;
    const Vec3 m = normal.normalized();
    const Vec3 u = level_.up - level_.up.dot(m) * m;
    if (u.norm() < 1e-9) return std::nullopt;
    const Vec3 up = u.normalized();
    const double reach = (level_.lift - cog_).dot(level_.up);
    return Hang{up, cog_ + reach * up, std::acos(std::clamp(up.dot(level_.up), -1.0, 1.0))};
  }

  // The tilt a pair (a, b) gives: the angle between up and the plane through a, b and the
  // centre of gravity (cheap: no hook, no rules).
  double tilt_of(const Vec3& a, const Vec3& b) const {
    const Vec3 normal = (a - cog_).cross(b - cog_);
    const double n = normal.norm();
    return n > 0 ? std::asin(std::min(1.0, std::abs(normal.dot(level_.up)) / n)) : M_PI / 2;
  }

  double apex(const Vec3& a, const Vec3& b, const Hang& hang) const {
    return std::acos(std::clamp((a - hang.lift).normalized().dot((b - hang.lift).normalized()), -1.0, 1.0));
  }
  bool apex_ok(double angle) const { return angle >= opt_.min_apex_angle && angle <= opt_.max_apex_angle; }

  // The pair (a, b) hung from `hang`, if both anchors and the angle between the slings meet
  // the rules there.
  std::optional<AnchorPair> pair(const NetPoint& a, double length_a, const NetPoint& b, double length_b,
                                 const Hang& hang) const {
    const double apex_angle = apex(a.position, b.position, hang);
    // (a itself qualified on the level; a tilted hook it must meet again)
    if (!apex_ok(apex_angle) || (hang.tilt > 0 && !qualifies(a, length_a, hang)) || !qualifies(b, length_b, hang))
      return std::nullopt;
    AnchorPair p;
    p.anchors = {a, b};
    p.sling_angle = {sling_angle(a.position, hang), sling_angle(b.position, hang)};
    p.apex_angle = apex_angle;
    p.up = hang.up;
    p.lift = hang.lift;
    p.tilt = hang.tilt;
    return p;
  }

 private:
  const TriangleTree& object_;
  Vec3 cog_;
  Hang level_;
  CandidateOptions opt_;
};

std::vector<NetPoint> sample_net(const RopeGraph& net, double step) {
  std::vector<NetPoint> out;
  for (int e = 0; e < net.num_edges(); ++e) {
    const Polyline& line = net.edges[e].polyline;
    double start = 0, next = 0;  // arc length at line[i−1], next sample
    for (size_t i = 1; i < line.size(); ++i) {
      const double len = (line[i] - line[i - 1]).norm();
      for (; next <= start + len; next += step) {
        const double t = len > 0 ? (next - start) / len : 0;
        out.push_back({line[i - 1] + t * (line[i] - line[i - 1]), e, next, (line[i] - line[i - 1]) / std::max(len, 1e-300)});
      }
      start += len;
    }
  }
  return out;
}

// Points where the net crosses the plane through `origin` with normal `m`, on the side where
// (p − origin)·side < 0.
std::vector<NetPoint> plane_crossings(const RopeGraph& net, const Vec3& origin, const Vec3& m, const Vec3& side) {
  std::vector<NetPoint> out;
  for (int e = 0; e < net.num_edges(); ++e) {
    const Polyline& line = net.edges[e].polyline;
    double arc = 0;
    for (size_t i = 1; i < line.size(); ++i) {
      const double d0 = (line[i - 1] - origin).dot(m), d1 = (line[i] - origin).dot(m);
      const double len = (line[i] - line[i - 1]).norm();
      if ((d0 < 0) != (d1 < 0)) {
        const double t = d0 / (d0 - d1);
        const Vec3 p = line[i - 1] + t * (line[i] - line[i - 1]);
        if ((p - origin).dot(side) < 0) out.push_back({p, e, arc + t * len, (line[i] - line[i - 1]) / std::max(len, 1e-300)});
      }
      arc += len;
    }
  }
  return out;
}

}  // namespace

CandidateSet find_anchor_pairs(const RopeGraph& net, const TriangleTree& object, const Vec3& cog, const Vec3& lift,
                               const Vec3& up, const CandidateOptions& opt) {
  const Rules rules(object, cog, lift, up, opt);
  const Frame2 f = horizontal_frame(up);
  std::vector<double> length(net.num_edges());
  for (int e = 0; e < net.num_edges(); ++e) length[e] = polyline_length(net.edges[e].polyline);

  CandidateSet set;
  std::vector<NetPoint> samples = sample_net(net, opt.step);
  std::vector<bool> knot_seen(net.num_nodes(), false);
  for (int e = 0; e < net.num_edges(); ++e)
    for (int end = 0; end < 2; ++end) {
      const int k = net.edges[e].ends[end];
      if (knot_seen[k]) continue;
      knot_seen[k] = true;
      samples.push_back({net.nodes[k], e, end == 0 ? 0.0 : length[e], Vec3::Zero(), k});
    }
  set.samples = static_cast<int>(samples.size());
  for (const NetPoint& p : samples)
    if (rules.qualifies(p, length[p.edge], rules.level())) set.anchors.push_back(p);

  const auto bearing_of = [&](const Vec3& p) {
    const Vec3 offset = p - cog;
    const Vec3 horizontal = offset - offset.dot(f.up) * f.up;
    return std::atan2(horizontal.dot(f.y), horizontal.dot(f.x));
  };
  // The level pairs: each anchor on one half of the compass (angle in [0, π)) with the points
  // where the net crosses the vertical plane through it and the plumb line, on the far side.
  const auto side_of = [&](const NetPoint& a) -> std::optional<Vec3> {
    const Vec3 offset = a.position - cog;
    const Vec3 horizontal = offset - offset.dot(f.up) * f.up;
    const double bearing = bearing_of(a.position);
    if (horizontal.norm() < 1e-9 || bearing < 0 || bearing >= M_PI) return std::nullopt;
    return Vec3(horizontal.normalized());
  };
  for (const NetPoint& a : set.anchors) {
    const std::optional<Vec3> side = side_of(a);
    if (!side) continue;
    for (const NetPoint& b : plane_crossings(net, cog, f.up.cross(*side), *side))
      if (std::optional<AnchorPair> p = rules.pair(a, length[a.edge], b, length[b.edge], rules.level()))
        set.pairs.push_back(*p);
  }
  if (!set.pairs.empty()) return set;  // the object hangs level
  std::vector<std::vector<const NetPoint*>> anchors_on(net.num_edges());
  for (const NetPoint& p : set.anchors) anchors_on[p.edge].push_back(&p);
  // None: on each edge, the partner that tilts the object least, the slings' angles as even as
  // may be among partners that tilt it alike (a tenth of a degree of tilt is worth a degree of
  // difference between the slings).
  for (const NetPoint& a : set.anchors) {
    const std::optional<Vec3> side = side_of(a);
    if (!side) continue;
    const double angle_a = Rules::sling_angle(a.position, rules.level());
    for (int e = 0; e < net.num_edges(); ++e) {
      const NetPoint* best = nullptr;
      double best_cost = INFINITY;
      for (const NetPoint* b : anchors_on[e]) {
        if ((b->position - cog).dot(*side) >= 0) continue;
        const double be = bearing_of(b->position);
        if (be >= 0 && be < M_PI) continue;  // found from b's side
        const double tilt = rules.tilt_of(a.position, b->position);
        if (tilt > opt.max_tilt) continue;
        const double cost = tilt + 0.1 * std::abs(Rules::sling_angle(b->position, rules.level()) - angle_a);
        if (cost < best_cost) best_cost = cost, best = b;
      }
      if (!best) continue;
      const std::optional<Hang> hang = rules.hang_from(a.position, best->position);
      if (!hang) continue;
      if (std::optional<AnchorPair> p = rules.pair(a, length[a.edge], *best, length[best->edge], *hang))
        set.pairs.push_back(*p);
    }
  }
  return set;
}

bool offers_anchor_pair(const RopeGraph& net, const TriangleTree& object, const Vec3& cog, const Vec3& up_in,
                        double top, const std::vector<double>& heights, const CandidateOptions& options) {
  const Vec3 up = up_in.normalized();
  for (double h : heights)
    if (!find_anchor_pairs(net, object, cog, cog + (top + h - cog.dot(up)) * up, up, options).pairs.empty()) return true;
  return false;
}

}  // namespace ropenet
