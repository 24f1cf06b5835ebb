// Tightening by relaxation of all rope points against the offset surface (paper §5.1).
#include "ropenet/tighten/tighten.h"

#include <algorithm>
#include <cmath>

#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/signed_distance.h"

namespace ropenet {
namespace {

// The net as points: knots, and per edge its interior points between its two knots.
struct RopeState {
  std::vector<Vec3> knots;
  std::vector<std::array<int, 2>> ends;
  std::vector<std::vector<Vec3>> inner;

  Polyline polyline(int e) const {
    Polyline p = {knots[ends[e][0]]};
    p.insert(p.end(), inner[e].begin(), inner[e].end());
    p.push_back(knots[ends[e][1]]);
    return p;
  }
  double length() const {
    double sum = 0;
    for (size_t e = 0; e < inner.size(); ++e) sum += polyline_length(polyline(static_cast<int>(e)));
    return sum;
  }
};

class Relaxer {
 public:
  Relaxer(const SurfaceDistance& distance, const TightenOptions& opt, RopeState& state)
      : dist_(distance), opt_(opt), s_(state) {}

  // Lifts every point to the rope's clearance and makes every segment clear of the object.
  void lift() {
    for (Vec3& k : s_.knots) k = dist_.push_out(k, opt_.rope_radius);
    for (auto& pts : s_.inner)
      for (Vec3& p : pts) p = dist_.push_out(p, opt_.rope_radius);
    for (size_t e = 0; e < s_.inner.size(); ++e) refine(static_cast<int>(e), 0.0);
  }

  // Resamples every edge to spacing h (new points on the old, collision-free polyline).
  void resample(double h) {
    for (size_t e = 0; e < s_.inner.size(); ++e) {
      const Polyline line = s_.polyline(static_cast<int>(e));
      const double len = polyline_length(line);
      const int pieces = std::max(2, static_cast<int>(std::ceil(len / h)));
      std::vector<Vec3> pts;
      for (int i = 1; i < pieces; ++i) pts.push_back(dist_.push_out(point_at_arc_length(line, len * i / pieces), opt_.rope_radius));
      s_.inner[e] = std::move(pts);
      refine(static_cast<int>(e), h);
    }
  }

  // Held by friction: in contact, and the sideways pull within μ times the pull inwards.
  bool held(const Vec3& p, const std::vector<const Vec3*>& neighbours) const {
    if (opt_.friction <= 0) return false;
    const SurfaceDistance::Query q = dist_.query(p);
    if (q.signed_distance > 1.1 * opt_.rope_radius) return false;
    Vec3 f = Vec3::Zero();
    for (const Vec3* n : neighbours) {
      const Vec3 d = *n - p;
      if (d.norm() > 0) f += d.normalized();
    }
    const Vec3 normal = q.signed_distance > 1e-12 ? Vec3((p - q.closest).normalized()) : q.normal;
    return balance_residual(f, normal, true, opt_.friction) == 0;
  }

  // One Gauss–Seidel sweep; returns the largest move. Knots move only if `knots`.
  double sweep(double h, bool forward, bool knots) {
    double moved = 0;
    for (size_t e = 0; e < s_.inner.size(); ++e) {
      auto& pts = s_.inner[e];
      const int n = static_cast<int>(pts.size());
      for (int j = 0; j < n; ++j) {
        const int i = forward ? j : n - 1 - j;
        const Vec3& prev = i == 0 ? s_.knots[s_.ends[e][0]] : pts[i - 1];
        const Vec3& next = i == n - 1 ? s_.knots[s_.ends[e][1]] : pts[i + 1];
        if (held(pts[i], {&prev, &next})) continue;
        const Vec3 before = pts[i];
        const double m = try_move(pts[i], 0.5 * (prev + next), {&prev, &next}, h);
        // Near a knot a point steers the rope's direction there: keep the knot's layout.
        if (m > 0 && (near_knot(pts[i], s_.ends[e][0]) || near_knot(pts[i], s_.ends[e][1])) &&
            !(layout_kept(s_.ends[e][0]) && layout_kept(s_.ends[e][1]))) {
          pts[i] = before;
          ++rejected_;
          continue;
        }
        moved = std::max(moved, m);
      }
    }
    // Knots: one Weiszfeld step towards the geometric median of their neighbours.
    std::vector<std::vector<const Vec3*>> around(s_.knots.size());
    for (size_t e = 0; e < s_.inner.size(); ++e) {
      const auto& pts = s_.inner[e];
      const int a = s_.ends[e][0], b = s_.ends[e][1];
      around[a].push_back(pts.empty() ? &s_.knots[b] : &pts.front());
      around[b].push_back(pts.empty() ? &s_.knots[a] : &pts.back());
    }
    for (size_t k = 0; k < s_.knots.size() && knots; ++k) {
      if (knot_held(static_cast<int>(k))) continue;
      Vec3 num = Vec3::Zero();
      double den = 0;
      for (const Vec3* q : around[k]) {
        const double d = std::max((*q - s_.knots[k]).norm(), 1e-12);
        num += *q / d;
        den += 1 / d;
      }
      if (den <= 0) continue;
      const Vec3 before = s_.knots[k];
      const double m = try_move(s_.knots[k], num / den, around[k], h);
      if (m > 0 && !layout_kept(static_cast<int>(k))) {
        s_.knots[k] = before;
        ++rejected_;
        continue;
      }
      moved = std::max(moved, m);
    }
    for (size_t e = 0; e < s_.inner.size(); ++e) refine(static_cast<int>(e), h);
    return moved;
  }

  int rejected() const { return rejected_; }

  // The rope points at arc length `reach` from each knot along each of its half-edges.
  std::vector<Vec3> reach_points(int knot, double reach) const {
    std::vector<Vec3> out;
    for (size_t e = 0; e < s_.inner.size(); ++e)
      for (int end = 0; end < 2; ++end) {
        if (s_.ends[e][end] != knot) continue;
        Polyline line = s_.polyline(static_cast<int>(e));
        if (end == 1) line = reversed(line);
        out.push_back(point_at_arc_length(line, reach));
      }
    return out;
  }

  // A knot is held when the pull of its ropes, read over its size, is inside the friction cone.
  bool knot_held(int knot) const {
    const std::vector<Vec3> pts = reach_points(knot, knot_size_);
    std::vector<const Vec3*> ptrs;
    for (const Vec3& p : pts) ptrs.push_back(&p);
    return held(s_.knots[knot], ptrs);
  }

  double knot_size_ = 0;
  std::vector<std::array<HalfEdgeRef, 4>> rotation_;  // the net's rotation, to be kept
  std::vector<Vec3> normal_at_start_;

  bool near_knot(const Vec3& p, int knot) const { return (p - s_.knots[knot]).norm() < 1.5 * knot_size_; }

  // The knot's four ropes still leave it in the net's counter-clockwise order, no two within
  // 3° of each other (read over the knot's size, about the surface normal there).
  bool layout_kept(int knot) const {
    if (rotation_.empty()) return true;
    const Vec3 n = normal_at_start_[knot];
    const Vec3 x = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
    const Vec3 y = n.cross(x);
    std::array<double, 4> angle;
    for (int i = 0; i < 4; ++i) {
      const HalfEdgeRef h = rotation_[knot][i];
      Polyline line = s_.polyline(h.edge);
      if (h.end == 1) line = reversed(line);
      const Vec3 d = point_at_arc_length(line, knot_size_) - s_.knots[knot];
      angle[i] = std::atan2(d.dot(y), d.dot(x));
    }
    // Counter-clockwise: each next angle is reached turning left, and the turns add to 2π.
    double total = 0;
    for (int i = 0; i < 4; ++i) {
      double turn = angle[(i + 1) % 4] - angle[i];
      while (turn <= 0) turn += 2 * M_PI;
      if (turn < 3 * M_PI / 180) return false;
      total += turn;
    }
    return std::abs(total - 2 * M_PI) < 1e-6;
  }

 private:
  // Moves p towards `target` (at most half a spacing), pushed out of the offset surface; the
  // move is refused if a segment to one of `neighbours` would then cross the object.
  double try_move(Vec3& p, const Vec3& target, const std::vector<const Vec3*>& neighbours, double h) {
    Vec3 step = target - p;
    const double cap = 0.5 * h;
    if (step.norm() > cap) step *= cap / step.norm();
    const Vec3 candidate = dist_.push_out(p + step, opt_.rope_radius);
    for (const Vec3* q : neighbours)
      if (crosses(candidate, *q)) {
        ++rejected_;
        return 0;
      }
    const double moved = (candidate - p).norm();
    p = candidate;
    return moved;
  }

  // Whether segment [a, b] meets the object. Clear without a ray query when the clearances
  // of its ends add up to more than its length (the distance is 1-Lipschitz).
  bool crosses(const Vec3& a, const Vec3& b) const {
    const double len = (b - a).norm();
    if (dist_.query(a).signed_distance + dist_.query(b).signed_distance > len) return false;
    return dist_.tree().first_intersection(a, b).has_value();
  }

  // Splits segments that are too long (> 1.5 h, h > 0) or that cut into the clearance band.
  void refine(int e, double h) {
    auto& pts = s_.inner[e];
    std::vector<Vec3> out;
    Vec3 prev = s_.knots[s_.ends[e][0]];
    const Vec3 last = s_.knots[s_.ends[e][1]];
    auto emit = [&](const Vec3& next, auto&& self, int depth) -> void {
      const Vec3 mid = 0.5 * (prev + next);
      const double len = (next - prev).norm();
      const bool too_long = h > 0 && len > 1.5 * h;
      // A chord on a curved surface always sags a little below it; only a real dip (a crease
      // cut, more than a hundredth of a spacing) is split, and never below a quarter spacing.
      const bool dips = dist_.query(mid).signed_distance < 0.5 * opt_.rope_radius - 0.01 * std::max(h, len) &&
                        (h <= 0 || len > 0.25 * h);
      if (depth < 8 && (too_long || dips) && len > 1e-6) {
        const Vec3 m = dist_.push_out(mid, opt_.rope_radius);
        self(m, self, depth + 1);
        self(next, self, depth + 1);
        return;
      }
      if (&next != &last) out.push_back(next);
      prev = next;
    };
    for (const Vec3& p : pts) {
      Vec3 q = p;
      emit(q, emit, 0);
    }
    emit(last, emit, 0);
    pts = std::move(out);
  }

  const SurfaceDistance& dist_;
  const TightenOptions& opt_;
  RopeState& s_;
  int rejected_ = 0;
};

}  // namespace

double balance_residual(const Vec3& f, const Vec3& normal, bool in_contact, double friction) {
  if (!in_contact) return f.norm();
  const double fn = f.dot(normal);
  if (fn > 0) return f.norm();  // pulled away from the surface: nothing holds it
  const double ft = (f - fn * normal).norm();
  return std::max(0.0, ft - friction * (-fn));
}

double knot_residual(const RopeGraph& graph, const std::vector<HalfEdgeRef>& incident, int knot,
                     const SurfaceDistance& distance, double contact, double friction, double reach) {
  Vec3 sum = Vec3::Zero();
  for (const HalfEdgeRef& h : incident) sum += halfedge_direction(graph, h, reach);
  const SurfaceDistance::Query q = distance.query(graph.nodes[knot]);
  const bool touching = q.signed_distance <= contact;
  const Vec3 normal = q.signed_distance > 1e-12 ? Vec3((graph.nodes[knot] - q.closest).normalized()) : q.normal;
  return balance_residual(sum, normal, touching, friction);
}

TightenResult tighten_net(const TriMesh& mesh, const RopeGraph& net, const TightenOptions& opt) {
  const SurfaceDistance dist(mesh);
  RopeState s;
  s.knots = net.nodes;
  for (const RopeEdge& e : net.edges) {
    s.ends.push_back(e.ends);
    s.inner.emplace_back(e.polyline.begin() + 1, e.polyline.end() - 1);
  }
  Relaxer relax(dist, opt, s);
  const double knot_size = opt.knot_size > 0 ? opt.knot_size : 6 * opt.rope_radius;
  relax.knot_size_ = knot_size;
  if (net.rotation.size() == net.nodes.size()) {
    relax.rotation_ = net.rotation;
    for (const Vec3& k : net.nodes) relax.normal_at_start_.push_back(dist.query(k).normal);
  }
  relax.lift();
  TightenResult result;
  TightenStats& st = result.stats;
  st.length_before = s.length();
  const double fine = opt.spacing > 0 ? opt.spacing : mean_edge_length(mesh);
  // Coarse levels straighten the edges between fixed knots (a coarse rope would take short
  // cuts a fine one cannot); the finest level moves everything.
  for (int level = opt.levels - 1; level >= 0; --level) {
    const double h = fine * std::pow(2.0, level);
    relax.resample(h);
    for (int i = 0; i < opt.max_sweeps; ++i) {
      ++st.sweeps;
      if (relax.sweep(h, i % 2 == 0, level == 0 && opt.move_knots) < opt.move_tol) break;
    }
  }
  st.length_after = s.length();
  st.rejected_moves = relax.rejected();

  result.graph = net;
  result.graph.nodes = s.knots;
  for (size_t e = 0; e < net.edges.size(); ++e) result.graph.edges[e].polyline = s.polyline(static_cast<int>(e));
  const double contact = opt.rope_radius + 1e-3;
  double sum = 0;
  const auto incident = incident_halfedges(result.graph);
  for (int k = 0; k < result.graph.num_nodes(); ++k) {
    const double r = knot_residual(result.graph, incident[k], k, dist, contact, opt.friction, knot_size);
    st.max_residual = std::max(st.max_residual, r);
    sum += r;
  }
  st.mean_residual = result.graph.num_nodes() ? sum / result.graph.num_nodes() : 0;
  for (const RopeEdge& e : result.graph.edges)
    for (size_t i = 1; i + 1 < e.polyline.size(); ++i) {
      if (dist.query(e.polyline[i]).signed_distance <= contact) continue;
      const Vec3 a = e.polyline[i] - e.polyline[i - 1], b = e.polyline[i + 1] - e.polyline[i];
      if (a.norm() > 0 && b.norm() > 0)
        st.max_bend_off_surface = std::max(st.max_bend_off_surface, 1 - a.normalized().dot(b.normalized()));
    }
  st.converged = st.max_residual <= opt.residual_tol;
  for (int k = 0; k < result.graph.num_nodes() && !net.rotation.empty(); ++k) {
    const auto rot = rotation_from_geometry(result.graph, k, dist.query(result.graph.nodes[k]).normal, 0.01);
    if (!rot || !same_cyclic_order(*rot, net.rotation[k])) st.layout_kept = false;
  }
  st.friction = opt.friction;
  st.knot_size = knot_size;
  return result;
}

}  // namespace ropenet
