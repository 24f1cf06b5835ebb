// NetStatics (ropenet/hoist/net_statics.h): the cable statics of a tightened net lifted at one
// anchor pair — the anchors' V, the touchdowns, the members and the QP, on the unmoved net or
// on a form found for the load (form_finding.cpp).
#include "ropenet/hoist/net_statics.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "hoist/detail/form_finding.h"
#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/shortest_rope.h"

namespace ropenet {

using detail::find_lifted_form;
using detail::FormFindingOptions;
using detail::FormFindingStats;

// NetStatics' state: the net's rope points with their contact and the knots' contact, read
// once; solve() builds each pair's cable network on them.
class NetStatics::Model {
 public:
  Model(const TriMesh& surface, const RopeGraph& net, const HoistOptions& opt)
      : dist_(surface), net_(net), opt_(opt) {
    contact_ = opt.rope_radius + 1e-3;
    for (int e = 0; e < net.num_edges(); ++e) {
      const Polyline& line = net.edges[e].polyline;
      std::vector<double> arcs(line.size(), 0.0);
      for (size_t i = 1; i < line.size(); ++i) arcs[i] = arcs[i - 1] + (line[i] - line[i - 1]).norm();
      length_.push_back(arcs.back());
      arcs_.push_back(std::move(arcs));
    }
    knot_reactions_.resize(net.num_nodes());
    for (int e = 0; e < net.num_edges(); ++e)
      for (int end = 0; end < 2; ++end) add_knot_contact(e, end);
    for (int e = 0; e < net.num_edges(); ++e) rope_points_.push_back(rope_points(e));
    const MaterialSpec* m = find_material(opt.material);
    axial_stiffness_ = (m ? m->youngs_modulus_pa : 1e9) * M_PI * opt.rope_diameter_m * opt.rope_diameter_m / 4;
  }

  const SurfaceDistance& distance() const { return dist_; }
  double edge_length(int e) const { return length_[e]; }

  PairStatics solve(const AnchorPair& pair, const Vec3& lift, const Vec3& up, double weight, const SolveAs& as = {}) const {
    PairStatics out;
    std::array<Vec3, 2> sling;
    for (int i = 0; i < 2; ++i) sling[i] = (lift - pair.anchors[i].position).normalized();
    double hook_residual = 0;
    if (!sling_tensions(sling, up.normalized(), weight, out.sling_tension, hook_residual)) return out;

    CableNetwork cn;
    const int knots = net_.num_nodes();
    cn.nodes.resize(knots + 2);
    for (int k = 0; k < knots; ++k) cn.nodes[k].reactions = knot_reactions_[k];
    std::vector<Vec3> positions = net_.nodes;
    std::array<Tent, 2> tents;
    for (int i = 0; i < 2; ++i) {
      const NetPoint& a = pair.anchors[i];
      tents[i] = a.knot >= 0 ? knot_tent(a.knot, sling[i], out.sling_tension[i])
                             : tent_at(a, sling[i], out.sling_tension[i]);
      positions.push_back(a.position + tents[i].offset);
      // A sling tied to a knot loads the knot; its anchor node is then not used.
      const int node = a.knot >= 0 ? a.knot : knots + i;
      tents[i].node = node;
      cn.nodes[knots + i].fixed = a.knot >= 0;
      if (a.knot >= 0) positions[node] = a.position + tents[i].offset;
      if (!tents[i].on_surface) cn.nodes[node].reactions.clear();
      else if (a.knot < 0) cn.nodes[node].reactions = reactions_at(a.position);
      cn.nodes[node].load += out.sling_tension[i] * sling[i];
    }
    // Members per edge, between its knots, rope points and anchors; pieces[e] = edge e's members.
    std::vector<std::vector<int>> pieces(net_.num_edges());
    for (int e = 0; e < net_.num_edges(); ++e) add_edge_members(e, pair, tents, sling, knots, cn, positions, pieces[e]);

    for (int i = 0; i < 2; ++i) out.sling_length[i] = (lift - pair.anchors[i].position).norm();
    if (as.net == FormFind::kNever) {
      CableStaticsOptions qp;
      qp.expect_infeasible = as.expect_slip;
      qp.first_penalty = as.first_penalty;
      const CableSolution s = solve_cable_statics(cn, qp);
      out.qp_penalty = s.penalty;
      fill_tensions(s, pieces, out);
      out.feasible = s.feasible && hook_residual <= 1e-9 * weight;
      out.max_residual = std::max(s.max_residual, hook_residual);
      if (!out.feasible) note_slip(s.worst_node, positions, out);
      return out;
    }
    out.form_found = true;
    const bool sliding = as.net == FormFind::kSlide;
    FormFindingStats form;
    const std::optional<HungForm> found = solve_hung(cn, positions, tents, lift, up, weight, sliding, as.shorter, form);
    if (!found) {
      out.slide_stalled_at = sliding ? form.stalled_at : 0;
      return out;
    }
    // The hook is a node of the found form's statics: its balance is in the QP's.
    out.on_found_form = true;
    out.slid = sliding;
    out.sling_tension = found->sling_tension;
    out.loaded_hook = found->hook;
    out.loaded_anchors = found->anchors;
    out.sling_length = found->sling_length;
    fill_tensions(found->statics, pieces, out);
    if (!out.feasible) note_slip(found->statics.worst_node, found->positions, out);
    return out;
  }

 private:
  // The slings' tensions: S₁ s₁ + S₂ s₂ = W up (the hook's balance), least squares in the
  // pair's vertical plane; false if one would have to push.
  static bool sling_tensions(const std::array<Vec3, 2>& sling, const Vec3& up, double weight,
                             std::array<double, 2>& tension, double& residual) {
    Eigen::Matrix<double, 3, 2> m;
    m.col(0) = sling[0];
    m.col(1) = sling[1];
    const Eigen::Vector2d s = m.colPivHouseholderQr().solve(weight * up);
    tension = {s[0], s[1]};
    residual = (m * s - weight * up).norm();
    return s[0] > 0 && s[1] > 0;
  }

  // The pair's figures from a statics: balance, and per edge the tensions at its ends and the
  // largest along it.
  static void fill_tensions(const CableSolution& s, const std::vector<std::vector<int>>& pieces, PairStatics& out) {
    out.feasible = s.feasible;
    out.max_residual = s.max_residual;
    out.iterations = s.iterations;
    for (const std::vector<int>& p : pieces) {
      out.edge_tension.push_back({s.tension[p.front()], s.tension[p.back()]});
      double worst = 0;
      for (int m : p) worst = std::max(worst, s.tension[m]);
      out.edge_max_tension.push_back(worst);
    }
  }

  // Where the pair's balance fails most: node `worst` of the statics, at `positions`.
  void note_slip(int worst, const std::vector<Vec3>& positions, PairStatics& out) const {
    if (worst < 0 || worst >= static_cast<int>(positions.size())) return;
    out.slip_point = positions[worst];
    out.slip_knot = worst < net_.num_nodes() ? worst : -1;
  }

  // A knot stands for the rope within half a statics spacing of it (as a rope point does): it
  // takes the contact of that stretch of each of its edges, so a knot on an edge or corner of
  // the object bears on every face there.
  void add_knot_contact(int e, int end) {
    const Polyline& line = net_.edges[e].polyline;
    const int k = net_.edges[e].ends[end];
    double arc = 0;
    for (size_t j = 0; j + 1 < line.size() && arc <= 0.5 * opt_.statics_spacing; ++j) {
      const size_t i = end == 0 ? j : line.size() - 1 - j;
      const size_t next = end == 0 ? i + 1 : i - 1;
      add_contact(line[i], line[next] - line[i], knot_reactions_[k]);
      arc += (line[next] - line[i]).norm();
    }
  }

  // Adds the friction pyramid of the contact at p (direction `along` the rope) unless one about
  // a normal within kDistinctNormal is there already; nothing if p is off the object.
  void add_contact(const Vec3& p, const Vec3& along, std::vector<Vec3>& reactions) const {
    const SurfaceDistance::Query q = dist_.query(p);
    if (q.signed_distance > contact_) return;
    const Vec3 n = offset_normal(q, p);
    const std::vector<Vec3> pyramid = friction_pyramid(n, opt_.friction, along);
    for (size_t g = 0; g < reactions.size(); g += pyramid.size()) {
      Vec3 axis = Vec3::Zero();
      for (size_t h = g; h < g + pyramid.size() && h < reactions.size(); ++h) axis += reactions[h];
      if (axis.normalized().dot(n) > std::cos(kDistinctNormal)) return;
    }
    reactions.insert(reactions.end(), pyramid.begin(), pyramid.end());
  }

  // Contact at p: a friction pyramid about the offset surface's normal if the rope touches.
  std::vector<Vec3> reactions_at(const Vec3& p) const {
    std::vector<Vec3> reactions;
    add_contact(p, Vec3::UnitX(), reactions);
    return reactions;
  }

  // A rope point on the object, where the rope's force polygon bends (and friction acts).
  struct RopePoint {
    double arc;
    Vec3 position;
    std::vector<Vec3> reactions;
  };

  // Where a sling pulls the net across its rope, the rope there forms a V (a tent off the
  // surface if it peels the net off, else a kink on it): the two pieces leave the anchor
  // tilted by β against the pull. β comes from the rope's stretch: a V of half-angle β over
  // pieces of length ℓ needs ℓβ² more rope, which a tension t ≈ P/(2β) gives by stretching
  // them 2ℓ t/EA, so β³ = P/EA — soft nylon kinks at 20–30°, stiff aramid at a few degrees
  // (and pulls harder on the net).
  // The anchor is drawn out of the rope's line by the V's depth, β over the half spacing to its
  // neighbouring rope points; the chords to them are then the V's pieces, straight, so every
  // member stays in balance on its own.
  struct Tent {
    int node = -1;               // the node the sling pulls
    double beta = 0;
    Vec3 offset = Vec3::Zero();  // of a V on the surface
    bool on_surface = true;  // the anchor still rests on the object (its contact acts)
  };

  // The apex of a V off the surface between rope points p and q, drawn by a sling along s: in
  // the plane through p and q that holds s (so the two pieces and the sling balance exactly),
  // across the line pq from a's foot on it, at angle β to the nearer neighbour.
  static Vec3 v_apex(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& s, double beta) {
    const Vec3 line = q - p;
    if (line.norm() < 1e-12) return a;
    const Vec3 e = line.normalized();
    Vec3 w = s - s.dot(e) * e;
    if (w.norm() < 1e-12) return a;
    w.normalize();
    const double along = std::clamp((a - p).dot(e), 0.0, line.norm());
    const double nearer = std::max(std::min(along, line.norm() - along), 1e-6);
    return p + along * e + std::tan(beta) * nearer * w;
  }

  // A sling tied to a knot that pulls it off the object lifts it along the normal: each of its
  // ropes then runs straight down to where it touches the object, in its own normal plane.
  Tent knot_tent(int k, const Vec3& sling, double sling_tension) const {
    Tent tent;
    const Vec3& p = net_.nodes[k];
    const SurfaceDistance::Query q = dist_.query(p);
    if (q.signed_distance > contact_) return tent;  // already in the air: its ropes take it
    const Vec3 n = offset_normal(q, p);
    const double peel = sling.dot(n);
    if (peel <= 0) return tent;
    tent.on_surface = false;
    tent.beta = std::clamp(std::cbrt(sling_tension * peel / axial_stiffness_), 1e-3, 0.6);
    tent.offset = std::tan(tent.beta) * opt_.statics_spacing * n;
    return tent;
  }

  Tent tent_at(const NetPoint& a, const Vec3& sling, double sling_tension) const {
    Tent tent;
    const Polyline& line = net_.edges[a.edge].polyline;
    const double h = 0.5 * opt_.statics_spacing;
    Vec3 tangent = point_at_arc_length(line, a.arc + h) - point_at_arc_length(line, a.arc - h);
    if (tangent.norm() <= 0) return tent;
    tangent.normalize();
    Vec3 across = sling - sling.dot(tangent) * tangent;
    const SurfaceDistance::Query q = dist_.query(a.position);
    if (q.signed_distance <= contact_) {
      const Vec3 n = offset_normal(q, a.position);
      if (across.dot(n) > 0) tent.on_surface = false;  // peeled off: the V stands off the surface
      else across -= across.dot(n) * n;                // pressed on: the V lies on it
    } else {
      tent.on_surface = false;
    }
    const double force = sling_tension * across.norm();
    if (across.norm() < 1e-9) return tent;
    const double beta = std::clamp(std::cbrt(force / axial_stiffness_), 1e-3, 0.6);
    tent.beta = beta;
    tent.offset = std::tan(beta) * h * across.normalized();  // a first apex, for a peeled one
    return tent;
  }

  // The rope's force polygon: a point every ~statics_spacing of arc where the edge touches the
  // object, the rope taken as the chord between points. Each point stands for the stretch of
  // rope around it and takes the contact of all of it — the friction pyramids of every
  // distinct normal there — so a chord that cuts a corner still bends where the rope did, and
  // the friction of what the stretch wraps acts (the discrete capstan: over a turn θ split
  // into n points the tension ratio tends to e^{μθ}).
  std::vector<RopePoint> rope_points(int e) const {
    const Polyline& line = net_.edges[e].polyline;
    const std::vector<double>& arc = arcs_[e];
    const double h = opt_.statics_spacing, length = length_[e];
    // Where the rope meets or leaves the object a point goes exactly there: a span in the air
    // is then one straight member, as the tightened rope is, and a knot in the air keeps the
    // directions it was balanced with. In between, a point every ~h.
    std::vector<double> at, transitions;
    std::vector<bool> touching(line.size());
    for (size_t i = 0; i < line.size(); ++i) touching[i] = dist_.query(line[i]).signed_distance <= contact_;
    for (size_t i = 1; i + 1 < line.size(); ++i)
      if (touching[i] && (!touching[i - 1] || !touching[i + 1])) transitions.push_back(arc[i]);
    for (int k = 1; k < static_cast<int>(std::floor(length / h)); ++k) {
      bool near = false;
      for (double t : transitions) near |= std::abs(t - k * h) < 0.25 * h;
      if (!near) at.push_back(k * h);
    }
    at.insert(at.end(), transitions.begin(), transitions.end());
    std::sort(at.begin(), at.end());
    std::vector<RopePoint> out;
    for (size_t k = 0; k < at.size(); ++k) {
      RopePoint p;
      p.arc = at[k];
      p.position = point_at_arc_length(line, p.arc);
      const double lo = 0.5 * (p.arc + (k == 0 ? 0.0 : at[k - 1]));
      const double hi = 0.5 * (p.arc + (k + 1 == at.size() ? length : at[k + 1]));
      add_contact_between(e, lo, hi, p.reactions);
      if (!p.reactions.empty()) out.push_back(std::move(p));
    }
    return out;
  }
  static constexpr double kDistinctNormal = 0.1;  // radians
  static constexpr double kPrestrain = 1e-5;      // of the net before the lift, for form-finding
  static constexpr double kSlingLengthTol = 5e-4;  // a found form's sling: span against cut, stretched (half validate's 1e-3)

  struct Stop {
    double arc;
    int node;
  };

  // The farthest point of the edge's polyline, going from arc `from` towards arc `to`, that
  // `apex` sees with nothing of the object in between: where a V's piece touches down.
  Stop touchdown(int e, double from, double to, const Vec3& apex, std::vector<Vec3>& at) const {
    const Polyline& line = net_.edges[e].polyline;
    const std::vector<double>& arcs = arcs_[e];
    double best = from;
    Vec3 point = point_at_arc_length(line, from);
    const bool forward = to > from;
    for (size_t k = 0; k < line.size(); ++k) {
      const size_t i = forward ? k : line.size() - 1 - k;
      if (forward ? arcs[i] <= from : arcs[i] >= from) continue;
      if (forward ? arcs[i] >= to : arcs[i] <= to) {
        best = to;
        point = point_at_arc_length(line, to);
        break;
      }
      if (dist_.tree().first_intersection(apex, line[i]).has_value()) break;
      best = arcs[i];
      point = line[i];
    }
    at.push_back(point);
    return {best, -1};
  }

  // The contact of a polyline's interior points with arcs in [lo, hi].
  void add_contact_along(const Polyline& line, const std::vector<double>& arcs, double lo, double hi,
                         std::vector<Vec3>& reactions) const {
    for (size_t i = 1; i + 1 < line.size(); ++i)
      if (arcs[i] >= lo && arcs[i] <= hi) add_contact(line[i], line[i + 1] - line[i - 1], reactions);
  }

  // The contact of edge e's interior polyline points with arcs in [lo, hi].
  void add_contact_between(int e, double lo, double hi, std::vector<Vec3>& reactions) const {
    add_contact_along(net_.edges[e].polyline, arcs_[e], lo, hi, reactions);
  }

  // A touchdown stands for the rope beyond it, up to half a statics spacing on (towards arc
  // `toward`), as a rope point does: where a piece in the air lands on an edge of the object and
  // the rope goes on over it, the faces beyond bear on it too.
  void add_stretch_contact(int e, double from, double toward, std::vector<Vec3>& reactions) const {
    const double reach = 0.5 * opt_.statics_spacing;
    add_contact_between(e, std::max(std::min(from, toward), from - reach), std::min(std::max(from, toward), from + reach),
                        reactions);
  }

  // Edge e's polyline from arc `from` to arc `to` (either way round), its ends interpolated.
  Polyline stretch_of(int e, double from, double to) const {
    const Polyline& line = net_.edges[e].polyline;
    const std::vector<double>& arcs = arcs_[e];
    Polyline out = {point_at_arc_length(line, from)};
    const double lo = std::min(from, to), hi = std::max(from, to);
    Polyline inner;
    for (size_t i = 0; i < line.size(); ++i)
      if (arcs[i] > lo && arcs[i] < hi) inner.push_back(line[i]);
    if (from > to) std::reverse(inner.begin(), inner.end());
    out.insert(out.end(), inner.begin(), inner.end());
    out.push_back(point_at_arc_length(line, to));
    return out;
  }

  // Rope points every ~statics_spacing along a piece that replaces the edge from arc `from` to
  // arc `to` (ends excluded), each with the contact of its stretch; their arcs are spread over
  // (from, to) in proportion, which orders them among the edge's stops.
  void add_piece_points(const Polyline& piece, double from, double to, CableNetwork& cn, std::vector<Vec3>& positions,
                        std::vector<Stop>& added) const {
    std::vector<double> arcs(piece.size(), 0.0);
    for (size_t i = 1; i < piece.size(); ++i) arcs[i] = arcs[i - 1] + (piece[i] - piece[i - 1]).norm();
    const double length = arcs.back(), h = opt_.statics_spacing;
    const int count = static_cast<int>(std::floor(length / h));
    for (int k = 1; k <= count; ++k) {
      const double s = length * k / (count + 1), half = 0.5 * length / (count + 1);
      CableNode node;
      add_contact_along(piece, arcs, s - half, s + half, node.reactions);
      if (node.reactions.empty()) continue;  // in the air: the chord is straight there anyway
      added.push_back({from + (to - from) * s / length, static_cast<int>(cn.nodes.size())});
      cn.nodes.push_back(node);
      positions.push_back(point_at_arc_length(piece, s));
    }
  }

  // `positions` holds the nodes' positions and grows with the network.
  void add_edge_members(int e, const AnchorPair& pair, const std::array<Tent, 2>& tents,
                        const std::array<Vec3, 2>& sling, int knots, CableNetwork& cn, std::vector<Vec3>& positions,
                        std::vector<int>& members) const {
    const RopeEdge& edge = net_.edges[e];
    std::vector<Stop> stops = {{0, edge.ends[0]}, {length_[e], edge.ends[1]}};
    for (int i = 0; i < 2; ++i)
      if (pair.anchors[i].edge == e && pair.anchors[i].knot < 0) stops.push_back({pair.anchors[i].arc, knots + i});
    std::sort(stops.begin(), stops.end(), [](const Stop& a, const Stop& b) { return a.arc < b.arc; });

    // A peeled anchor stands at the apex of its V; the rope between its touchdowns is in the air.
    std::vector<std::pair<double, double>> clear;  // arc ranges without rope points
    std::vector<Stop> added;
    // A lifted knot at an end: its rope is in the air from it to where it touches down.
    for (size_t j : {size_t(0), stops.size() - 1}) {
      bool lifted = false;
      for (const Tent& t : tents) lifted |= t.node == stops[j].node && !t.on_surface;
      if (!lifted) continue;
      const double at = stops[j].arc, toward = stops[j == 0 ? 1 : j - 1].arc;
      std::vector<Vec3> points;
      const Stop down = touchdown(e, at, toward, positions[stops[j].node], points);
      clear.push_back({std::min(at, down.arc), std::max(at, down.arc)});
      if (std::abs(down.arc - toward) < 1e-12 || std::abs(down.arc - at) < 1e-12) continue;
      CableNode node;
      add_contact(points[0], Vec3::Zero(), node.reactions);
      add_stretch_contact(e, down.arc, toward, node.reactions);
      added.push_back({down.arc, static_cast<int>(cn.nodes.size())});
      cn.nodes.push_back(node);
      positions.push_back(points[0]);
    }
    for (size_t j = 1; j + 1 < stops.size(); ++j) {
      const int anchor = stops[j].node - knots;
      if (anchor < 0 || anchor > 1) continue;
      const double lo = stops[j - 1].arc, hi = stops[j + 1].arc, at = stops[j].arc;
      if (tents[anchor].on_surface) {
        if (tents[anchor].offset.norm() <= 0) {
          clear.push_back({at - 0.25 * opt_.statics_spacing, at + 0.25 * opt_.statics_spacing});
          continue;
        }
        // A sling that pulls the rope along the surface drags it sideways until the edge runs
        // as two shortest ropes from the displaced anchor to its neighbouring stops: on the
        // object they need no friction, and the sideways pull goes to the stops.
        const double reach = std::min(at - lo, hi - at);
        const Vec3 apex = onto_offset(dist_, pair.anchors[anchor].position +
                                                 std::tan(tents[anchor].beta) * reach * tents[anchor].offset.normalized(),
                                      opt_.rope_radius);
        positions[stops[j].node] = apex;
        clear.push_back({lo, hi});
        for (int side = 0; side < 2; ++side) {
          const double from = side ? hi : lo;
          Polyline piece = stretch_of(e, from, at);
          piece.back() = apex;
          ShortenOptions so;
          so.clearance = opt_.rope_radius;
          so.spacing = std::max(1e-3, 0.2 * opt_.statics_spacing);
          shorten_between_fixed_ends(dist_, piece, so);
          add_piece_points(piece, from, at, cn, positions, added);
        }
        continue;
      }
      const Vec3 foot = pair.anchors[anchor].position;
      Vec3 apex = positions[stops[j].node];
      std::array<Stop, 2> down;
      std::vector<Vec3> points;
      for (int pass = 0; pass < 3; ++pass) {
        points.clear();
        down = {touchdown(e, at, lo, apex, points), touchdown(e, at, hi, apex, points)};
        apex = v_apex(points[0], points[1], foot, sling[anchor], tents[anchor].beta);
      }
      positions[stops[j].node] = apex;
      clear.push_back({down[0].arc, down[1].arc});
      for (int side = 0; side < 2; ++side) {
        if (std::abs(down[side].arc - (side ? hi : lo)) < 1e-12) continue;  // touches down at a stop
        CableNode node;
        add_contact(points[side], points[1] - points[0], node.reactions);
        add_stretch_contact(e, down[side].arc, side ? hi : lo, node.reactions);
        added.push_back({down[side].arc, static_cast<int>(cn.nodes.size())});
        cn.nodes.push_back(node);
        positions.push_back(points[side]);
      }
    }
    stops.insert(stops.end(), added.begin(), added.end());
    for (const RopePoint& p : rope_points_[e]) {
      bool skip = false;
      for (const auto& range : clear) skip |= p.arc >= range.first - 1e-9 && p.arc <= range.second + 1e-9;
      if (skip) continue;
      stops.push_back({p.arc, static_cast<int>(cn.nodes.size())});
      CableNode node;
      node.reactions = p.reactions;
      cn.nodes.push_back(node);
      positions.push_back(p.position);
    }
    std::sort(stops.begin(), stops.end(), [](const Stop& a, const Stop& b) { return a.arc < b.arc; });
    for (size_t i = 1; i < stops.size(); ++i) {
      CableMember m;
      m.a = stops[i - 1].node;
      m.b = stops[i].node;
      const Vec3 chord = positions[m.b] - positions[m.a];
      m.direction_at_a = chord.norm() > 0 ? Vec3(chord.normalized()) : Vec3::Zero();
      m.direction_at_b = -m.direction_at_a;
      m.compliance = std::max(stops[i].arc - stops[i - 1].arc, 1e-9);  // L / EA, one EA for the net
      members.push_back(static_cast<int>(cn.members.size()));
      cn.members.push_back(m);
    }
  }

  // Where the unmoved net cannot hold, the loaded net finds its shape (the tent a sling lifts off
  // the object) and the statics judges that; the ropes are unstretched at their length between
  // stops, or a hair under the chord where that is shorter (along a curved or flat stretch), so
  // the net starts just taut, not slack. The slings are cables of their unloaded length to a
  // hook node that the weight pulls up, so their pulls follow the net's shape (a fixed pull
  // cannot, and raised a sliding net's tent past the hook). `sliding`: the whole net slides on
  // a frictionless object (a tent over a box's flat top pulls its rims along the faces, which
  // no friction holds where they lay). Nothing if no shape was found.
  struct HungForm {
    CableSolution statics;
    std::array<double, 2> sling_tension{0, 0};
    Vec3 hook = Vec3::Zero();
    std::array<Vec3, 2> anchors;
    std::array<double, 2> sling_length{0, 0};  // unloaded, as cut
    std::vector<Vec3> positions;               // of the statics' nodes, as found
  };
  std::optional<HungForm> solve_hung(CableNetwork cn, std::vector<Vec3> positions, const std::array<Tent, 2>& tents,
                                     const Vec3& lift, const Vec3& up, double weight, bool sliding,
                                     const std::array<double, 2>& shorter, FormFindingStats& form) const {
    const int hook = static_cast<int>(cn.nodes.size());
    CableNode hook_node;
    hook_node.load = weight * up.normalized();
    cn.nodes.push_back(hook_node);
    positions.push_back(lift);
    const size_t first_sling = cn.members.size();
    std::array<double, 2> sling_length;
    for (int i = 0; i < 2; ++i) {
      const Tent& t = tents[i];
      cn.nodes[t.node].load = Vec3::Zero();
      CableMember m;
      m.a = t.node;
      m.b = hook;
      sling_length[i] = std::max(1e-3, (lift - positions[t.node]).norm() - shorter[i]);
      m.compliance = sling_length[i];
      cn.members.push_back(m);
    }
    if (!find_form(sliding, cn, positions, form)) return std::nullopt;
    HungForm out;
    out.statics = solve_cable_statics_of_form(cn);
    std::vector<double>& t = out.statics.tension;
    out.sling_tension = {t[first_sling], t[first_sling + 1]};
    t.resize(first_sling);
    out.hook = positions[hook];
    for (int i = 0; i < 2; ++i) out.anchors[i] = positions[tents[i].node];
    out.sling_length = sling_length;
    // The shape is written as the plan's loaded shape, and `validate` holds each sling to its
    // cut length stretched by its tension (t L / EA): a form whose slings are not is not one
    // (the search stopped short of it), and no verdict rests on it.
    for (int i = 0; i < 2; ++i) {
      const double span = (out.hook - out.anchors[i]).norm();
      const double stretched = sling_length[i] * (1 + out.sling_tension[i] / axial_stiffness_);
      if (!(std::abs(span - stretched) <= kSlingLengthTol * sling_length[i])) return std::nullopt;
    }
    out.positions = std::move(positions);
    return out;
  }

  // Form-finds `cn` from `positions`, its members unstretched at their length between stops or
  // a hair under their chord.
  bool find_form(bool sliding, CableNetwork& cn, std::vector<Vec3>& positions, FormFindingStats& form) const {
    std::vector<double> rest;
    for (const CableMember& m : cn.members)
      rest.push_back(std::min(m.compliance, (1 - kPrestrain) * (positions[m.b] - positions[m.a]).norm()));
    FormFindingOptions fo;
    fo.axial_stiffness = axial_stiffness_;
    fo.clearance = opt_.rope_radius;
    fo.friction = opt_.friction;
    fo.step = 0.5 * opt_.statics_spacing;
    fo.sliding = sliding;
    return find_lifted_form(dist_, fo, rest, cn, positions, &form);
  }

  SurfaceDistance dist_;
  const RopeGraph& net_;
  HoistOptions opt_;
  double contact_ = 0;
  std::vector<double> length_;
  std::vector<std::vector<double>> arcs_;  // per edge, arc length at each polyline point
  std::vector<std::vector<Vec3>> knot_reactions_;
  std::vector<std::vector<RopePoint>> rope_points_;
  double axial_stiffness_ = 1;  // EA, newtons
};

NetStatics::NetStatics(const TriMesh& surface, const RopeGraph& net, const HoistOptions& options)
    : model_(std::make_unique<const Model>(surface, net, options)) {}

NetStatics::~NetStatics() = default;

const SurfaceDistance& NetStatics::distance() const { return model_->distance(); }

double NetStatics::edge_length(int e) const { return model_->edge_length(e); }

PairStatics NetStatics::solve(const AnchorPair& pair, const Vec3& lift, const Vec3& up, double weight,
                              const SolveAs& as) const {
  return model_->solve(pair, lift, up, weight, as);
}

}  // namespace ropenet
