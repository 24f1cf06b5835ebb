// Tightening (paper §5.1): edges shortened between fixed knots, knots moved to balance.
#include "ropenet/tighten/tighten.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/core/shortest_rope.h"
#include "ropenet/core/work_meter.h"
#include "ropenet/tighten/joint_settle.h"

namespace ropenet {
namespace {

// Moves the knots of `net` one at a time (Gauss–Seidel, fixed order: deterministic) and keeps
// each edge the shortest rope between its knots.
class KnotRelaxer {
 public:
  KnotRelaxer(const SurfaceDistance& distance, const TightenOptions& opt, double spacing, RopeGraph& net)
      : dist_(distance), opt_(opt), net_(net), incident_(incident_halfedges(net)) {
    shorten_.clearance = opt.rope_radius;
    shorten_.spacing = spacing;
    // A rope point stays where friction holds it, with the share of μ the verdict allows a
    // knot (decision 064): a strand that is straight enough is not swung off it by shortening.
    shorten_.friction = kOneTensionFrictionShare * opt.friction;
    knot_size_ = opt.knot_size > 0 ? opt.knot_size : kKnotSizeRadii * opt.rope_radius;
    min_edge_ = opt.min_edge_length > 0 ? opt.min_edge_length : knot_size_;
    contact_ = opt.rope_radius + 1e-3;
    max_step_ = 5 * spacing;
  }

  double knot_size() const { return knot_size_; }
  double min_edge() const { return min_edge_; }
  double contact() const { return contact_; }
  int blocked_edges() const { return blocked_; }
  int accepted() const { return accepted_; }
  int rejected() const { return rejected_; }

  // Lifts the net to the rope's clearance and shortens every edge between its (fixed) knots.
  void lift_and_shorten() {
    for (Vec3& k : net_.nodes) k = dist_.push_out(k, opt_.rope_radius);
    for (int e = 0; e < net_.num_edges(); ++e) {
      Polyline& line = net_.edges[e].polyline;
      for (Vec3& p : line) p = dist_.push_out(p, opt_.rope_radius);
      attach_ends(e);
    }
  }
  void shorten_all() {
    for (int e = 0; e < net_.num_edges(); ++e) shorten(e);
  }

  // Ropes are not obstacles to one another in the shortener, so two ropes leaving a knot may
  // come out crossed: shortest, each passes over the other. Real ropes cannot; where they
  // meet again they press on each other and go on. Exchanging the two ropes' parts from the
  // knot to where they meet gives exactly that, with the same total length, and puts them back
  // in the net's order. Returns the number of knots so repaired.
  int uncross_ropes() {
    int repaired = 0;
    for (int k = 0; k < net_.num_nodes(); ++k)
      if (!layout_kept(k)) repaired += uncross_at(k, nullptr);
    return repaired;
  }

  // Exchanges the first pair of k's ropes whose exchange restores k's layout; their previous
  // polylines go to `exchanged` (if given). False if no pair does.
  bool uncross_at(int k, std::vector<std::pair<int, Polyline>>* exchanged) {
    for (size_t a = 0; a < incident_[k].size(); ++a)
      for (size_t b = a + 1; b < incident_[k].size(); ++b) {
        const int ea = incident_[k][a].edge, eb = incident_[k][b].edge;
        const Polyline pa = net_.edges[ea].polyline, pb = net_.edges[eb].polyline;
        if (!exchange_prefixes(k, incident_[k][a], incident_[k][b])) continue;
        if (exchanged) {
          exchanged->emplace_back(ea, pa);
          exchanged->emplace_back(eb, pb);
        }
        return true;
      }
    return false;
  }

  // The layout is read once the edges are shortest with the initial knots; a knot whose
  // ropes are already out of the net's order there cannot be judged by moves, so only the
  // knots that start in order are guarded (the final check still covers every knot).
  void record_layout() {
    guarded_.assign(net_.num_nodes(), false);
    for (int k = 0; k < net_.num_nodes(); ++k) guarded_[k] = layout_kept(k);
  }

  // A knot whose ropes left the net's order when its edges were first shortened is pulled by
  // them out of place: a real knot would slide until its ropes leave it in the order it is tied
  // in. Small moves about it (eight directions in its tangent plane, growing from half its
  // size) are tried, the smallest that brings its ropes back in order kept — if its edges
  // stay clear of the object and of the other ropes (no more rope pairs meeting away from the
  // knots than before), no knot's guarded layout changes, no edge shrinks through the knot
  // size and the net stays no longer than it started. A restored knot is guarded from then
  // on. Returns the number of knots restored.
  int restore_layouts() {
    int restored = 0;
    for (int k = 0; k < net_.num_nodes(); ++k) {
      if (guarded_[k]) continue;
      if (layout_kept(k) || restore_layout(k)) {
        guarded_[k] = true;
        ++restored;
      }
    }
    return restored;
  }

  // The residuals at k and at the far knots of its edges (a move changes all of them): the
  // largest, and the sum of squares.
  struct Residuals {
    double worst = 0, squares = 0;
    void add(double r) {
      worst = std::max(worst, r);
      squares += r * r;
    }
  };

  KnotForces forces(int k) const {
    return knot_forces(net_, incident_[k], k, dist_, contact_, opt_.rope_radius, knot_size_, min_edge_);
  }
  // At one tension (ratio 1) the knots are moved with the friction the verdict allows (½ μ,
  // kOneTensionFrictionShare), so a knot the moves leave is one the verdict passes.
  double move_friction() const { return opt_.tension_ratio >= 1 ? kOneTensionFrictionShare * opt_.friction : opt_.friction; }
  double residual(int k) const { return tied_balance(forces(k), move_friction(), opt_.tension_ratio).residual; }

  // Moves knot k out of imbalance: first along what is left of its ropes' pull once the
  // surface and friction have taken their share (the way the net slides, shortening it), by
  // a Newton-sized step; if that leaves it no better balanced (a knot sliding off a convex
  // part), against it — the tied net is then balanced a little uphill — and, in the second
  // phase of the rule for keeping a move (accept_lower_sums), across it (off the surface, both
  // ways across). Steps are halved until the residuals at k and its neighbours go down
  // (`better`) without crossing the object, knots passing into each other, a guarded layout
  // changing (after uncrossing side-by-side ropes), or the net growing longer than it started.
  bool move_knot(int k) {
    const Vec3 knot = net_.nodes[k];
    const SurfaceDistance::Query q = dist_.query(knot);
    const TiedBalance tied = tied_balance(forces(k), move_friction(), opt_.tension_ratio);
    const Vec3 pull = tied.force, normal = tied.push;
    const bool stays_on = q.signed_distance <= contact_ && pull.dot(normal) < 0;
    Vec3 drive = pull;
    if (stays_on) {
      // Friction takes up to μ times the push into the surface; only the excess moves it.
      const Vec3 sideways = pull - pull.dot(normal) * normal;
      const double excess = sideways.norm() - move_friction() * -pull.dot(normal);
      if (excess <= 0) return false;
      drive = sideways * (excess / sideways.norm());
    }
    // The length's Hessian at a knot is about Σ (I − u uᵀ)/L_e: a Newton step is drive / Σ 1/L_e.
    double inverse_length = 0, shortest = 1e300;
    for (const HalfEdgeRef& h : incident_[k]) {
      const double l = std::max(polyline_length(net_.edges[h.edge].polyline), 1e-9);
      inverse_length += 1 / l;
      shortest = std::min(shortest, l);
    }
    Vec3 newton = drive * (2 / inverse_length);
    const double cap = std::min(0.25 * shortest, max_step_);
    if (newton.norm() > cap) newton *= cap / newton.norm();

    const std::vector<int> edges = incident_edges(k);
    std::vector<Polyline> saved;
    for (int e : edges) saved.push_back(net_.edges[e].polyline);
    const Residuals residuals_before = residuals_around(k);
    const double edges_before = edges_length(edges);
    // Along the pull, against it, then across it (either way, in the tangent plane): the
    // residual is not smooth where a rope bends round an edge near the knot or a knot's
    // tensions change which bound they sit on, and can rise both ways along the pull.
    const Vec3 across = normal.cross(newton);
    std::vector<Vec3> directions = {newton, -newton};
    if (lower_sums_) directions.insert(directions.end(), {across, -across});
    // A knot off the surface may move in space: the third direction of the frame too.
    if (lower_sums_ && !stays_on && across.norm() > 1e-12) {
      const Vec3 third = newton.cross(across).normalized() * newton.norm();
      directions.insert(directions.end(), {third, -third});
    }
    for (const Vec3& direction : directions) {
      Vec3 step = direction;
      for (int attempt = 0; attempt < 6 && step.norm() > 1e-9; ++attempt, step *= 0.5) {
        const Vec3 moved = place_knot(knot + step, stays_on);
        if (segment_crosses_object(dist_, knot, moved)) continue;
        const bool ok = place_knot_and_ropes(k, moved, edges, saved);
        const double longer = edges_length(edges) - edges_before;
        std::vector<std::pair<int, Polyline>> exchanged;  // ropes uncrossed at neighbours, as they were
        if (ok && total_length_ + longer <= length_limit_ &&
            (layouts_kept_around(k) || uncross_around(k, exchanged)) && improves_around(k, residuals_before)) {
          total_length_ += longer;
          ++accepted_;
          return true;
        }
        net_.nodes[k] = knot;
        for (auto it = exchanged.rbegin(); it != exchanged.rend(); ++it) net_.edges[it->first].polyline = it->second;
        for (size_t i = 0; i < edges.size(); ++i) net_.edges[edges[i]].polyline = saved[i];
      }
    }
    ++rejected_;
    return false;
  }

  // What knot k's four ropes leave unbalanced at one tension (paper eq. 11): their unit pulls
  // summed, less what touching knots and the surface can push back, and less what friction
  // (the verdict's share of μ) holds of the sideways part: a knot friction holds, however far
  // from frictionless balance (a corner pressed hard), asks no step of the others.
  Vec3 one_tension_imbalance(int k) const {
    const KnotForces f = forces(k);
    Vec3 pull = Vec3::Zero();
    for (const Vec3& u : f.directions) pull += u;
    pull = without_touching_push(pull, f.touching);
    if (!f.in_contact) return pull;
    const double pn = pull.dot(f.normal);
    if (pn > 0) return pull;
    const Vec3 sideways = pull - pn * f.normal;
    const double held = kOneTensionFrictionShare * opt_.friction * -pn, n = sideways.norm();
    return n > held ? Vec3(sideways * ((n - held) / n)) : Vec3::Zero();
  }

  double one_tension_cost() const {
    double sum = 0;
    for (int k = 0; k < net_.num_nodes(); ++k) sum += one_tension_imbalance(k).squaredNorm();
    return sum;
  }

  // Settling at one tension: every knot's one-tension imbalance driven to zero together by
  // Levenberg–Marquardt over the knots' positions in their tangent planes, the Jacobian by
  // finite differences (each knot moved alone, its edges dragged and shortened again). It finds
  // the nearest balance, a minimum of the length or a saddle that friction holds, which rounds
  // of single-knot moves that may only shorten the net slide past on convex parts. A step is
  // kept only if it lowers the imbalance without a rope crossing the object, an edge shrinking
  // through the knot size or a guarded layout changing. Returns the steps kept.
  int settle_at_one_tension(int max_steps, double tol) {
    const int n = net_.num_nodes();
    int kept = 0;
    double damping = 1e-3;
    // Every edge shortened as a step's edges are, so the imbalance a step is judged against is
    // that of the net as the steps make it (the rounds leave edges straightened in mid-air).
    for (int e = 0; e < net_.num_edges(); ++e) {
      const Polyline line = net_.edges[e].polyline;
      if (!drag_edge(e, line)) net_.edges[e].polyline = line;
      else if (shorten(e); polyline_length(net_.edges[e].polyline) > polyline_length(line)) net_.edges[e].polyline = line;
    }
    for (int step = 0; step < max_steps; ++step) {
      Eigen::VectorXd r(3 * n);
      double worst = 0;
      for (int k = 0; k < n; ++k) {
        r.segment<3>(3 * k) = one_tension_imbalance(k);
        worst = std::max(worst, r.segment<3>(3 * k).norm());
      }
      if (worst <= tol) break;
      std::vector<Vec3> t1(n), t2(n);
      std::vector<bool> on(n);
      std::vector<double> reach(n);
      const Eigen::MatrixXd jac = one_tension_jacobian(r, t1, t2, on, reach);
      const Eigen::MatrixXd jtj = jac.transpose() * jac;
      const Eigen::VectorXd jtr = jac.transpose() * r;
      bool improved = false;
      for (int tries = 0; tries < 8 && !improved; ++tries, damping *= 4) {
        Eigen::MatrixXd a = jtj;
        // A knot on the surface has no normal column (it is all zero): pinned, its normal move
        // solves to zero.
        for (int i = 0; i < a.rows(); ++i)
          a(i, i) += i % 3 == 2 && on[i / 3] ? 1e12 : damping * std::max(jtj(i, i), 1e-9);
        Eigen::VectorXd delta = -a.ldlt().solve(jtr);
        if (!delta.allFinite()) continue;
        double scale = 1;
        for (int k = 0; k < n; ++k) {
          const double move = delta.segment<3>(3 * k).norm();
          if (move > reach[k]) scale = std::min(scale, reach[k] / move);
        }
        // Backtracking along the step: an edge shrinking towards the knot size (two knots the
        // balance draws together, which then touch) stops a full step but not a shorter one.
        for (int half = 0; half < 4 && !improved; ++half, scale *= 0.5)
          improved = try_knot_steps(delta * scale, t1, t2, on, r.squaredNorm());
      }
      if (!improved) break;
      ++kept;
      damping = std::max(1e-6, damping / 16);
    }
    total_length_ = net_.total_length();
    return kept;
  }

  // A move is kept if it lowers the largest residual about the knot — or, once that alone
  // leaves every knot stuck, if it lowers either that or the sum of their squares. The largest
  // alone refuses every first move where a knot's neighbours are as unbalanced as it is (a
  // ring of knots all pulled the same way, round a neck: balancing one unsettles the others a
  // little); the sum alone trades one bad knot for several slightly worse ones and can stall
  // nets the largest balances. So the first is tried to the end, then the second.
  void accept_lower_sums() { lower_sums_ = true; }
  bool accepts_lower_sums() const { return lower_sums_; }
  bool better(const Residuals& after, const Residuals& before) const {
    return after.worst < before.worst || (lower_sums_ && after.squares < before.squares);
  }

  // The net may not end longer than this (the initial net, lifted to the rope's clearance).
  void limit_length(double limit) {
    length_limit_ = limit;
    total_length_ = net_.total_length();
  }

  // The layout at k is kept, or was not kept when it was recorded (not guarded).
  bool guarded_layout_kept(int k) const { return guarded_.empty() || !guarded_[k] || layout_kept(k); }

  // The net's length taken again after steps made elsewhere.
  void resync_length() { total_length_ = net_.total_length(); }

  // The knot's ropes still leave it in the net's counter-clockwise order; knots that touch
  // (an edge between them no longer than kTouchBand × min_edge) are judged as one bunch.
  bool layout_kept(int k) const {
    const auto normal_at = [this](const Vec3& p) { return offset_normal(dist_.query(p), p); };
    return layout_allowed(net_, k, kTouchBand * min_edge_, normal_at, opt_.layout_reach, kBundleAngle);
  }

 private:
  // The one-tension imbalances' finite-difference Jacobian in each knot's two tangent
  // directions (t1, t2: filled) and, for a knot in the air, along its normal too, each knot
  // moved alone by a step within its reach (a quarter of its knot size or a tenth of its
  // shortest edge, `reach` filled with the largest step a settling may take there); on: whether
  // it stays on the surface.
  Eigen::MatrixXd one_tension_jacobian(const Eigen::VectorXd& r, std::vector<Vec3>& t1, std::vector<Vec3>& t2,
                                       std::vector<bool>& on, std::vector<double>& reach) {
    const int n = net_.num_nodes();
    Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(3 * n, 3 * n);
    for (int k = 0; k < n; ++k) {
      const Vec3 knot = net_.nodes[k];
      const SurfaceDistance::Query q = dist_.query(knot);
      const Vec3 normal = offset_normal(q, knot);
      on[k] = q.signed_distance <= contact_;
      t1[k] = (std::abs(normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(normal).normalized();
      t2[k] = normal.cross(t1[k]);
      const std::vector<int> edges = incident_edges(k);
      std::vector<Polyline> saved;
      double shortest = 1e300;
      for (int e : edges) {
        saved.push_back(net_.edges[e].polyline);
        shortest = std::min(shortest, polyline_length(saved.back()));
      }
      reach[k] = std::min(knot_size_, 0.25 * shortest);
      const double h = std::min(0.25 * knot_size_, 0.1 * shortest);
      // A knot in the air (two ropes crossing over a hollow) also moves along the normal: the
      // gap between the ropes it joins is where it balances.
      for (int axis = 0; axis < (on[k] ? 2 : 3); ++axis) {
        const Vec3 dir = axis == 0 ? t1[k] : axis == 1 ? t2[k] : normal;
        const Vec3 moved = place_knot(knot + h * dir, on[k]);
        const Vec3 along = moved - knot;
        const double d = along.dot(dir);
        if (d > 1e-12 && place_knot_and_ropes(k, moved, edges, saved))
          for (int j : knots_around(k)) jac.block<3, 1>(3 * j, 3 * k + axis) = (one_tension_imbalance(j) - r.segment<3>(3 * j)) / d;
        net_.nodes[k] = knot;
        for (size_t i = 0; i < edges.size(); ++i) net_.edges[edges[i]].polyline = saved[i];
      }
    }
    return jac;
  }

  // Moves every knot by its part of `delta` (t1, t2, normal coordinates), drags and shortens every
  // edge; kept (true) if nothing crossed the object, no edge shrank through the knot size, no
  // guarded layout changed and the one-tension imbalance fell below `cost_before`.
  bool try_knot_steps(const Eigen::VectorXd& delta, const std::vector<Vec3>& t1, const std::vector<Vec3>& t2,
                      const std::vector<bool>& on, double cost_before) {
    const std::vector<Vec3> nodes = net_.nodes;
    std::vector<Polyline> lines;
    for (const RopeEdge& e : net_.edges) lines.push_back(e.polyline);
    const auto restore = [&] {
      net_.nodes = nodes;
      for (size_t e = 0; e < lines.size(); ++e) net_.edges[e].polyline = lines[e];
      return false;
    };
    for (int k = 0; k < net_.num_nodes(); ++k) {
      const Vec3 moved =
          place_knot(nodes[k] + delta(3 * k) * t1[k] + delta(3 * k + 1) * t2[k] + delta(3 * k + 2) * t1[k].cross(t2[k]), on[k]);
      if (segment_crosses_object(dist_, nodes[k], moved)) return restore();
      net_.nodes[k] = moved;
    }
    for (int e = 0; e < net_.num_edges(); ++e) {
      if (!drag_edge(e, lines[e])) return restore();
      shorten(e);
      const double l = polyline_length(net_.edges[e].polyline);
      if (l < min_edge_ && l < polyline_length(lines[e])) return restore();
    }
    for (int k = 0; k < net_.num_nodes(); ++k)
      if (guarded_[k] && !layout_kept(k)) return restore();
    if (net_.total_length() > length_limit_) return restore();  // pulled tight, a net gets no longer
    if (one_tension_cost() >= cost_before) return restore();
    return true;
  }

  // Puts knot k at `moved`, drags its edges (from `saved`) along and shortens them; false if an
  // edge was dragged through the object or shrank through the knot size (knots may come to
  // touch but not pass into each other). The caller restores the knot and `saved` if it rejects.
  bool place_knot_and_ropes(int k, const Vec3& moved, const std::vector<int>& edges, const std::vector<Polyline>& saved) {
    net_.nodes[k] = moved;
    for (size_t i = 0; i < edges.size(); ++i) {
      if (!drag_edge(edges[i], saved[i])) return false;
      shorten(edges[i]);
    }
    for (size_t i = 0; i < edges.size(); ++i) {
      const double l = polyline_length(net_.edges[edges[i]].polyline);
      if (l < min_edge_ && l < polyline_length(saved[i])) return false;
    }
    return true;
  }

  bool restore_layout(int k) {
    const Vec3 knot = net_.nodes[k];
    const SurfaceDistance::Query q = dist_.query(knot);
    const Vec3 n = offset_normal(q, knot);
    const bool on_surface = q.signed_distance <= contact_;
    const Vec3 x = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized(), y = n.cross(x);
    const std::vector<int> edges = incident_edges(k);
    std::vector<Polyline> saved;
    for (int e : edges) saved.push_back(net_.edges[e].polyline);
    double shortest = 1e300;
    for (const Polyline& line : saved) shortest = std::min(shortest, polyline_length(line));
    const double edges_before = edges_length(edges);
    const int meetings_before = meetings(edges);
    for (const double scale : {0.5, 1.0, 2.0, 4.0}) {
      const double size = scale * knot_size_;
      if (size > 0.5 * shortest) break;
      double best = 1e300;
      Vec3 best_at = knot;
      std::vector<Polyline> best_lines;
      for (int a = 0; a < 8; ++a) {
        const Vec3 moved = place_knot(knot + size * (std::cos(a * M_PI / 4) * x + std::sin(a * M_PI / 4) * y), on_surface);
        if (segment_crosses_object(dist_, knot, moved)) continue;
        const bool ok = place_knot_and_ropes(k, moved, edges, saved);
        const double longer = edges_length(edges) - edges_before;
        if (ok && longer < best && total_length_ + longer <= length_limit_ && layout_kept(k) && layouts_kept_around(k) &&
            meetings(edges) <= meetings_before) {
          best = longer;
          best_at = moved;
          best_lines.clear();
          for (int e : edges) best_lines.push_back(net_.edges[e].polyline);
        }
        net_.nodes[k] = knot;
        for (size_t i = 0; i < edges.size(); ++i) net_.edges[edges[i]].polyline = saved[i];
      }
      if (best_lines.empty()) continue;
      net_.nodes[k] = best_at;
      for (size_t i = 0; i < edges.size(); ++i) net_.edges[edges[i]].polyline = best_lines[i];
      total_length_ += best;
      return true;
    }
    return false;
  }

  // Rope pairs (one of `edges`, the other any edge) whose centre lines come within a rope's
  // radius of each other away from their knots (a knot's size): ropes passing through or
  // pressing on one another.
  int meetings(const std::vector<int>& edges) const {
    int count = 0;
    const auto box = [this](int e) {
      Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
      for (const Vec3& p : net_.edges[e].polyline) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
      return std::make_pair(lo, hi);
    };
    for (int a : edges) {
      const auto [alo, ahi] = box(a);
      for (int b = 0; b < net_.num_edges(); ++b) {
        if (b == a || (std::find(edges.begin(), edges.end(), b) != edges.end() && b < a)) continue;
        const auto [blo, bhi] = box(b);
        if (((alo - bhi).array() > opt_.rope_radius).any() || ((blo - ahi).array() > opt_.rope_radius).any()) continue;
        count += ropes_meet(net_.edges[a], net_.edges[b]);
      }
    }
    return count;
  }

  bool ropes_meet(const RopeEdge& A, const RopeEdge& B) const {
    const auto near_knot = [&](const Vec3& p) {
      for (int end : {A.ends[0], A.ends[1], B.ends[0], B.ends[1]})
        if ((p - net_.nodes[end]).norm() < knot_size_) return true;
      return false;
    };
    for (size_t i = 1; i < A.polyline.size(); ++i)
      for (size_t j = 1; j < B.polyline.size(); ++j) {
        const auto [p, q] = closest_points(A.polyline[i - 1], A.polyline[i], B.polyline[j - 1], B.polyline[j]);
        if ((p - q).norm() < opt_.rope_radius && !near_knot(p) && !near_knot(q)) return true;
      }
    return false;
  }

  // Nearest points of segments [a, b] and [c, d].
  static std::pair<Vec3, Vec3> closest_points(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const Vec3 u = b - a, v = d - c, w = a - c;
    const double A = u.dot(u), B = u.dot(v), C = v.dot(v), D = u.dot(w), E = v.dot(w), den = A * C - B * B;
    double s = den > 1e-18 ? std::clamp((B * E - C * D) / den, 0.0, 1.0) : 0.0;
    const double t = C > 0 ? std::clamp((B * s + E) / C, 0.0, 1.0) : 0.0;
    s = A > 0 ? std::clamp((B * t - D) / A, 0.0, 1.0) : 0.0;
    const double t2 = C > 0 ? std::clamp((B * s + E) / C, 0.0, 1.0) : 0.0;
    return {a + s * u, c + t2 * v};
  }

  // k, then the far knots of its edges (each once, in index order).
  std::vector<int> knots_around(int k) const {
    std::vector<int> knots;
    for (const HalfEdgeRef& h : incident_[k]) knots.push_back(net_.edges[h.edge].ends[1 - h.end]);
    std::sort(knots.begin(), knots.end());
    knots.erase(std::unique(knots.begin(), knots.end()), knots.end());
    knots.erase(std::remove(knots.begin(), knots.end(), k), knots.end());
    knots.insert(knots.begin(), k);
    return knots;
  }
  Residuals residuals_around(int k) const {
    Residuals r;
    for (int j : knots_around(k)) r.add(residual(j));
    return r;
  }
  // better(residuals_around(k), before), stopping as soon as the answer is no (both sums only
  // grow knot by knot): a knot's balance is the costly part of a trial move.
  bool improves_around(int k, const Residuals& before) const {
    Residuals r;
    for (int j : knots_around(k)) {
      r.add(residual(j));
      if (r.worst >= before.worst && (!lower_sums_ || r.squares >= before.squares)) return false;
    }
    return better(r, before);
  }

  // The polyline of half-edge h read from its knot outwards, and written back.
  Polyline outwards(const HalfEdgeRef& h) const {
    const Polyline& line = net_.edges[h.edge].polyline;
    return h.end == 0 ? line : reversed(line);
  }
  void set_outwards(const HalfEdgeRef& h, const Polyline& line) {
    net_.edges[h.edge].polyline = h.end == 0 ? line : reversed(line);
  }

  // Exchanges the parts of ropes a and b from knot k to where they meet again (beyond the
  // knot's size, within a rope's thickness); kept if that restores k's layout.
  bool exchange_prefixes(int k, const HalfEdgeRef& a, const HalfEdgeRef& b) {
    if (a.edge == b.edge) return false;
    const Polyline pa = outwards(a), pb = outwards(b);
    Polyline na = pa, nb = pb;
    if (!exchange_up_to_meeting(&dist_, na, nb, knot_size_, 2 * opt_.rope_radius + 1e-3)) return false;
    set_outwards(a, na);
    set_outwards(b, nb);
    if (layout_kept(k)) return true;
    set_outwards(a, pa);
    set_outwards(b, pb);
    return false;
  }

  // A knot's trial position: on the offset surface if it stays there, else just outside it.
  Vec3 place_knot(const Vec3& p, bool on_surface) const {
    return on_surface ? onto_offset(dist_, p, opt_.rope_radius) : dist_.push_out(p, opt_.rope_radius);
  }

  std::vector<int> incident_edges(int k) const {
    std::vector<int> edges;
    for (const HalfEdgeRef& h : incident_[k])
      if (std::find(edges.begin(), edges.end(), h.edge) == edges.end()) edges.push_back(h.edge);
    return edges;
  }

  double edges_length(const std::vector<int>& edges) const {
    double sum = 0;
    for (int e : edges) sum += polyline_length(net_.edges[e].polyline);
    return sum;
  }

  void attach_ends(int e) {
    Polyline& line = net_.edges[e].polyline;
    line.front() = net_.nodes[net_.edges[e].ends[0]];
    line.back() = net_.nodes[net_.edges[e].ends[1]];
  }

  // Carries the edge's points along with its moved end(s), each by the end's move weighted by
  // how near it is (arc length), then checks that nothing was dragged through the object.
  bool drag_edge(int e, const Polyline& old) {
    const Vec3 shift0 = net_.nodes[net_.edges[e].ends[0]] - old.front();
    const Vec3 shift1 = net_.nodes[net_.edges[e].ends[1]] - old.back();
    const double length = std::max(polyline_length(old), 1e-12);
    // Each end drags the rope near it, over a stretch of a few times its move: far parts stay
    // (the shortener straightens what is left), so a long rope round the object is not swung
    // through it, and a loop from a knot back to it keeps its far side.
    const double reach0 = std::min(0.5 * length, std::max(20 * shift0.norm(), 5 * shorten_.spacing));
    const double reach1 = std::min(0.5 * length, std::max(20 * shift1.norm(), 5 * shorten_.spacing));
    Polyline line = old;
    double s = 0;
    for (size_t i = 1; i + 1 < line.size(); ++i) {
      s += (old[i] - old[i - 1]).norm();
      const double w0 = std::max(0.0, 1 - s / reach0), w1 = std::max(0.0, 1 - (length - s) / reach1);
      line[i] = dist_.push_out(old[i] + w0 * shift0 + w1 * shift1, opt_.rope_radius);
      if (segment_passes_through(dist_, old[i], line[i], opt_.rope_radius)) return false;
    }
    net_.edges[e].polyline = std::move(line);
    attach_ends(e);
    Polyline& now = net_.edges[e].polyline;
    now = bent_round_corners(dist_, now, opt_.rope_radius);
    for (size_t i = 1; i < now.size(); ++i)
      if (segment_crosses_object(dist_, now[i - 1], now[i])) return false;
    return true;
  }

  void shorten(int e) {
    attach_ends(e);
    const ShortenReport r = shorten_between_fixed_ends(dist_, net_.edges[e].polyline, shorten_);
    if (r.blocked) ++blocked_;
  }

  // A move can leave two ropes that share their way out of a knot (side by side, the order
  // between them undefined) a little apart the wrong way round: shortest, each passes over the
  // other. Real ropes cannot; exchanging their parts up to where they meet again puts them back
  // in the net's order, at the same length (as uncross_ropes does after the first shortening).
  // Tried at every guarded knot about k whose layout the move changed; the ropes' previous
  // polylines go to `exchanged`, for the caller to restore. True if every layout is kept after.
  bool uncross_around(int k, std::vector<std::pair<int, Polyline>>& exchanged) {
    for (int j : knots_around(k))
      if (guarded_[j] && !layout_kept(j) && !uncross_at(j, &exchanged)) return false;
    return layouts_kept_around(k);
  }

  // The layout at k and at the far knots of its edges (their edges changed too).
  bool layouts_kept_around(int k) const {
    if (guarded_.empty()) return true;
    if (guarded_[k] && !layout_kept(k)) return false;
    for (const HalfEdgeRef& h : incident_[k]) {
      const int other = net_.edges[h.edge].ends[1 - h.end];
      if (guarded_[other] && !layout_kept(other)) return false;
    }
    return true;
  }

  const SurfaceDistance& dist_;
  const TightenOptions& opt_;
  RopeGraph& net_;
  const std::vector<std::vector<HalfEdgeRef>> incident_;
  ShortenOptions shorten_;
  std::vector<bool> guarded_;
  double knot_size_ = 0, min_edge_ = 0, contact_ = 0, max_step_ = 0;
  double length_limit_ = 1e300, total_length_ = 0;
  int blocked_ = 0, accepted_ = 0, rejected_ = 0;
  bool lower_sums_ = false;
};

void measure(const SurfaceDistance& dist, const KnotRelaxer& relax, const RopeGraph& net, const TightenOptions& opt,
             TightenStats& st) {
  st.max_residual = st.mean_residual = st.max_bend_off_surface = 0;
  st.max_one_tension_frictionless = st.max_one_tension_friction_held = 0;
  st.sliding_knots = 0;
  st.one_tension.clear();
  st.min_evenness = 1;
  st.mean_evenness = 0;
  for (int k = 0; k < net.num_nodes(); ++k) {
    const KnotForces f = relax.forces(k);
    const double r = relax.residual(k);
    st.max_residual = std::max(st.max_residual, r);
    st.mean_residual += r / net.num_nodes();
    const OneTensionBalance one = one_tension_balance(f, kOneTensionFrictionShare * opt.friction);
    st.one_tension.push_back(one);
    st.max_one_tension_frictionless = std::max(st.max_one_tension_frictionless, one.frictionless);
    st.max_one_tension_friction_held = std::max(st.max_one_tension_friction_held, one.friction_held);
    if (one.friction_held > opt.residual_tol) ++st.sliding_knots;
    const double even = tension_evenness(f, opt.friction, opt.residual_tol);
    st.min_evenness = std::min(st.min_evenness, even);
    st.mean_evenness += even / net.num_nodes();
  }
  for (const RopeEdge& e : net.edges)
    for (size_t i = 1; i + 1 < e.polyline.size(); ++i) {
      const double bend = bend_in_air(dist, relax.contact(), e.polyline, i);
      st.max_bend_off_surface = std::max(st.max_bend_off_surface, bend);
      if (bend > kStraightTol) ++st.bent_points;
    }
}

// Both knots of every edge with a point that bends in mid-air.
std::vector<int> knots_of_bent_edges(const SurfaceDistance& dist, const KnotRelaxer& relax, const RopeGraph& net) {
  std::vector<int> knots;
  for (const RopeEdge& e : net.edges)
    for (size_t i = 1; i + 1 < e.polyline.size(); ++i)
      if (bend_in_air(dist, relax.contact(), e.polyline, i) > kStraightTol) {
        knots.insert(knots.end(), e.ends.begin(), e.ends.end());
        break;
      }
  return knots;
}

// The whole net moved at once towards its shortest (joint_settle.h), until every knot holds at
// one tension (the verdict's rule, well inside its tolerance) or no step shortens it.
void settle_whole_net(const SurfaceDistance& dist, KnotRelaxer& relax, double spacing, const TightenOptions& opt,
                      RopeGraph& net, TightenStats& st) {
  JointSettleOptions jo;
  jo.clearance = opt.rope_radius;
  jo.spacing = spacing;
  jo.min_edge = relax.min_edge();
  jo.max_iterations = opt.joint_steps;
  jo.max_work = opt.max_work;
  jo.rope_friction = kOneTensionFrictionShare * opt.friction;
  const auto layout_ok = [&relax](int k) { return relax.guarded_layout_kept(k); };
  const auto holds = [&](int k) {
    return one_tension_balance(relax.forces(k), kOneTensionFrictionShare * opt.friction).friction_held <=
           0.5 * opt.residual_tol;
  };
  const auto settled = [&] {
    for (int k = 0; k < net.num_nodes(); ++k)
      if (!holds(k)) return false;
    return true;
  };
  const JointSettleReport report = settle_net_jointly(dist, net, jo, layout_ok, holds, settled);
  st.joint_steps = report.kept;
  st.joint_converged = report.converged;
  st.work_ended = report.work_ended;
  relax.resync_length();
}

}  // namespace

KnotForces knot_forces(const RopeGraph& graph, const std::vector<HalfEdgeRef>& incident, int knot,
                       const SurfaceDistance& distance, double contact, double rope_radius, double reach,
                       double min_edge) {
  KnotForces k;
  for (const HalfEdgeRef& h : incident) {
    const Vec3 u = halfedge_direction(graph, h, reach);
    k.directions.push_back(u);
    if (min_edge > 0 && polyline_length(graph.edges[h.edge].polyline) <= kTouchBand * min_edge) k.touching.push_back(u);
  }
  const SurfaceDistance::Query q = distance.query(graph.nodes[knot]);
  k.in_contact = q.signed_distance <= contact + kKnotThicknessRadii * rope_radius;
  k.normal = offset_normal(q, graph.nodes[knot]);
  // The knot's body rests where its ropes touch the surface within half its size.
  for (const HalfEdgeRef& h : incident) {
    const RopeEdge& e = graph.edges[h.edge];
    const Vec3 p = point_at_arc_length(h.end == 0 ? e.polyline : reversed(e.polyline), 0.5 * reach);
    const SurfaceDistance::Query at = distance.query(p);
    if (at.signed_distance <= contact) k.body_normals.push_back(offset_normal(at, p));
  }
  return k;
}

TightenResult tighten_net(const TriMesh& mesh, const RopeGraph& net, const TightenOptions& opt) {
  const long long work_start = surface_queries_made();
  const auto work_spent = [&] { return opt.max_work > 0 && surface_queries_made() - work_start >= opt.max_work; };
  const SurfaceDistance dist(mesh);
  TightenResult result;
  result.graph = net;
  TightenStats& st = result.stats;
  const double spacing = opt.spacing > 0 ? opt.spacing : mean_edge_length(mesh);
  KnotRelaxer relax(dist, opt, spacing, result.graph);
  relax.lift_and_shorten();
  st.length_before = result.graph.total_length();
  relax.shorten_all();
  st.uncrossed_knots = relax.uncross_ropes();
  relax.record_layout();
  relax.limit_length(st.length_before);
  if (opt.move_knots) st.restored_knots = relax.restore_layouts();
  const int knots = result.graph.num_nodes();
  if (opt.move_knots && opt.joint_steps > 0) settle_whole_net(dist, relax, spacing, opt, result.graph, st);
  // Rounds until balanced, until no knot can move, or until ten rounds bring the worst
  // residual down by less than 1 % (knots that only shuffle about a stuck one) — each of the
  // last two first under the stricter rule for keeping a move, then under the looser.
  double best_worst = 1e300;
  int stalled = 0;
  for (st.rounds = 0; opt.move_knots && st.rounds < opt.max_rounds && stalled < 10; ++st.rounds) {
    if (work_spent()) {
      st.work_ended = true;
      break;
    }
    int moved = 0;
    double worst = 0;
    for (int k = 0; k < knots; ++k) {
      const double r = relax.residual(k);
      worst = std::max(worst, r);
      // Knots already well inside the tolerance are left alone (they would only jitter).
      if (r > 0.5 * opt.residual_tol && relax.move_knot(k)) ++moved;
    }
    if (worst <= opt.residual_tol) break;
    stalled = worst < 0.99 * best_worst ? 0 : stalled + 1;
    best_worst = std::min(best_worst, worst);
    if ((moved == 0 || stalled >= 10) && !relax.accepts_lower_sums()) {
      relax.accept_lower_sums();
      stalled = 0;
    } else if (moved == 0) {
      break;
    }
  }
  // Then the net is settled at one tension, the rule it is judged by.
  if (opt.move_knots && opt.one_tension_steps > 0 && work_spent()) st.work_ended = true;
  if (opt.move_knots && opt.one_tension_steps > 0 && !st.work_ended)
    st.settle_steps = relax.settle_at_one_tension(opt.one_tension_steps, 0.5 * opt.residual_tol);
  // Points the last shortenings and uncrossings left bending in mid-air (DESIGN §6: straight
  // or on the surface), straightened before the net is measured.
  for (RopeEdge& e : result.graph.edges)
    st.straightened_points += straighten_in_air(dist, e.polyline, opt.rope_radius, relax.contact(), kStraightTol);
  st.length_after = result.graph.total_length();
  st.knot_moves = relax.accepted();
  st.rejected_moves = relax.rejected();
  st.blocked_edges = relax.blocked_edges();
  measure(dist, relax, result.graph, opt, st);
  st.converged = st.max_residual <= opt.residual_tol;
  st.holds_at_one_tension = st.sliding_knots == 0;
  for (int k = 0; k < knots; ++k) {
    const bool kept = relax.layout_kept(k);
    if (!kept) {
      st.layout_kept = false;
      st.layout_changed_knots.push_back(k);
    }
    if (!kept || relax.residual(k) > opt.residual_tol) st.unsettled_knots.push_back(k);
  }
  // A net that fails only by a rope bending in mid-air: that rope's knots.
  if (st.unsettled_knots.empty()) st.unsettled_knots = knots_of_bent_edges(dist, relax, result.graph);
  std::sort(st.unsettled_knots.begin(), st.unsettled_knots.end());
  st.unsettled_knots.erase(std::unique(st.unsettled_knots.begin(), st.unsettled_knots.end()), st.unsettled_knots.end());
  st.friction = opt.friction;
  st.residual_tol = opt.residual_tol;
  st.tension_ratio = opt.tension_ratio;
  st.knot_size = relax.knot_size();
  st.min_edge_length = relax.min_edge();
  std::vector<int> ends_of_short;
  for (const RopeEdge& e : result.graph.edges) {
    const double length = polyline_length(e.polyline);
    if (length <= kTouchBand * st.min_edge_length) ++st.touching_edges;
    if (length < st.knot_size * (1 - kShortEdgeTol)) {
      ++st.short_edges;
      ends_of_short.insert(ends_of_short.end(), {e.ends[0], e.ends[1]});
    }
  }
  // A net that fails only by two knots too close: those knots.
  if (st.unsettled_knots.empty() && !ends_of_short.empty()) {
    std::sort(ends_of_short.begin(), ends_of_short.end());
    ends_of_short.erase(std::unique(ends_of_short.begin(), ends_of_short.end()), ends_of_short.end());
    st.unsettled_knots = ends_of_short;
  }
  return result;
}

}  // namespace ropenet
