// Tightening as one optimisation of the whole net (paper §5.1, eq. 10; docs/method/tighten.md).
#include "ropenet/tighten/joint_settle.h"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "ropenet/core/shortest_rope.h"
#include "ropenet/core/work_meter.h"

namespace ropenet {
namespace {

// A contact point's motion along its normal is held by this stiffness (relative to its ropes').
constexpr double kContactStiffness = 1e4;
// A point held still (it crossed the object or disturbed a layout) by this one.
constexpr double kPinStiffness = 1e8;
// Rope points are resampled to the spacing, and held points let go, every this many kept steps.
constexpr int kResampleEvery = 5;
// A rope point pressing on the surface by less than this (of the tension) is not held by
// friction: on a flat face a straight rope's press is rounding, and held it could not follow
// its neighbours straight.
constexpr double kLeastPress = 1e-9;
// Points beside a knot held with it when its layout changes (they set the ropes' order there).
constexpr int kPointsHeldBesideKnot = 3;

// The net as one vector of positions: the knots first, then each edge's interior points.
struct FlatNet {
  std::vector<Vec3> x;
  std::vector<std::vector<int>> chain;  ///< per edge, the indices of its points, knots at the ends
  std::vector<double> weight;           ///< per edge, segments / length: unit tension at even spacing
  std::vector<int> edge_of;             ///< per point, its edge (−1 for knots)
  int knots = 0;

  explicit FlatNet(const RopeGraph& net)
      : x(net.nodes), chain(net.num_edges()), edge_of(net.num_nodes(), -1), knots(net.num_nodes()) {
    for (int e = 0; e < net.num_edges(); ++e) {
      const Polyline& line = net.edges[e].polyline;
      chain[e].push_back(net.edges[e].ends[0]);
      for (size_t i = 1; i + 1 < line.size(); ++i) {
        chain[e].push_back(static_cast<int>(x.size()));
        x.push_back(line[i]);
        edge_of.push_back(e);
      }
      chain[e].push_back(net.edges[e].ends[1]);
    }
    reweight();
  }

  // Each edge's weight, segments / length: its points' pull is then a unit tension.
  void reweight() {
    weight.assign(chain.size(), 0);
    for (size_t e = 0; e < chain.size(); ++e) {
      double length = 0;
      for (size_t i = 1; i < chain[e].size(); ++i) length += (x[chain[e][i]] - x[chain[e][i - 1]]).norm();
      weight[e] = (chain[e].size() - 1) / std::max(length, 1e-12);
    }
  }

  void write(const std::vector<Vec3>& at, RopeGraph& net) const {
    for (int k = 0; k < knots; ++k) net.nodes[k] = at[k];
    for (size_t e = 0; e < chain.size(); ++e) {
      Polyline& line = net.edges[e].polyline;
      line.resize(chain[e].size());
      for (size_t i = 0; i < chain[e].size(); ++i) line[i] = at[chain[e][i]];
    }
  }

  // ½ Σ w_e |p_{i+1} − p_i|², the weights held for the step: reweighted every step, its
  // minimum with the knots free is the shortest net, evenly sampled.
  double energy(const std::vector<Vec3>& at) const {
    double sum = 0;
    for (size_t e = 0; e < chain.size(); ++e)
      for (size_t i = 1; i < chain[e].size(); ++i) sum += 0.5 * weight[e] * (at[chain[e][i]] - at[chain[e][i - 1]]).squaredNorm();
    return sum;
  }

  // −∇ of the objective: at a rope point its ropes' pull, at a knot Σ of its ropes' unit tensions.
  std::vector<Vec3> forces() const {
    std::vector<Vec3> f(x.size(), Vec3::Zero());
    for (size_t e = 0; e < chain.size(); ++e)
      for (size_t i = 1; i < chain[e].size(); ++i) {
        const int a = chain[e][i - 1], b = chain[e][i];
        const Vec3 pull = weight[e] * (x[b] - x[a]);
        f[a] += pull;
        f[b] -= pull;
      }
    return f;
  }
};

struct Contact {
  Vec3 normal = Vec3::UnitZ();
  bool active = false;  ///< on the offset surface and pulled into it: moves in its tangent plane
  bool held = false;    ///< a knot friction holds where it is
};

// One projected Newton step of the whole net: H Δ = f, H the weighted graph Laplacian (3×3
// identity blocks) stiffened along the normals of points in contact and fully at held ones.
std::vector<Vec3> newton_step(const FlatNet& net, const std::vector<Vec3>& force, const std::vector<Contact>& contact,
                              const std::vector<bool>& pinned, bool& solved) {
  const int n = static_cast<int>(net.x.size());
  std::vector<double> scale(n, 0);
  std::vector<Eigen::Triplet<double>> t;
  const auto add_block = [&t](int i, int j, const Eigen::Matrix3d& m) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        if (m(r, c) != 0) t.emplace_back(3 * i + r, 3 * j + c, m(r, c));
  };
  const Eigen::Matrix3d id = Eigen::Matrix3d::Identity();
  for (size_t e = 0; e < net.chain.size(); ++e)
    for (size_t i = 1; i < net.chain[e].size(); ++i) {
      const int a = net.chain[e][i - 1], b = net.chain[e][i];
      if (a == b) continue;
      const double w = net.weight[e];
      add_block(a, a, w * id);
      add_block(b, b, w * id);
      add_block(a, b, -w * id);
      add_block(b, a, -w * id);
      scale[a] = std::max(scale[a], w);
      scale[b] = std::max(scale[b], w);
    }
  Eigen::VectorXd rhs(3 * n);
  for (int i = 0; i < n; ++i) {
    const Vec3& nrm = contact[i].normal;
    Vec3 f = force[i];
    // A small proximal term keeps the system definite where the net could drift as a whole.
    Eigen::Matrix3d m = 1e-9 * scale[i] * id;
    if (pinned[i] || contact[i].held) {
      m += kPinStiffness * scale[i] * id;
      f.setZero();
    } else if (contact[i].active) {
      m += kContactStiffness * scale[i] * nrm * nrm.transpose();
      f -= f.dot(nrm) * nrm;
    }
    add_block(i, i, m);
    rhs.segment<3>(3 * i) = f;
  }
  Eigen::SparseMatrix<double> h(3 * n, 3 * n);
  h.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(h);
  solved = solver.info() == Eigen::Success;
  std::vector<Vec3> step(n, Vec3::Zero());
  if (!solved) return step;
  const Eigen::VectorXd delta = solver.solve(rhs);
  solved = delta.allFinite();
  for (int i = 0; i < n && solved; ++i) step[i] = delta.segment<3>(3 * i);
  return step;
}

class JointSettler {
 public:
  JointSettler(const SurfaceDistance& distance, RopeGraph& net, const JointSettleOptions& opt,
               const std::function<bool(int)>& layout_ok, const std::function<bool(int)>& knot_holds)
      : dist_(distance), net_(net), opt_(opt), layout_ok_(layout_ok), knot_holds_(knot_holds), flat_(net) {}

  // Rope points put back at the spacing (edges shorten, so their points crowd), held points let go.
  void resample() {
    for (RopeEdge& e : net_.edges) e.polyline = resample_rope(dist_, e.polyline, opt_.spacing, opt_.clearance);
    flat_ = FlatNet(net_);
    pinned_.assign(flat_.x.size(), false);
  }

  // One step: solved, then solved again with the points that broke a rule held still, then
  // halved. Returns whether a step was kept; `stalled`: no step size lowered the energy.
  bool step(double& moved, bool& stalled, int& pinned_count) {
    flat_.reweight();  // unit tension at the current lengths
    const std::vector<Vec3> force = flat_.forces();
    const std::vector<Contact> contact = contacts(force);
    const double energy = flat_.energy(flat_.x);
    meeting_before_ = meeting_points(flat_.x);  // the same for every trial of this step
    stalled = false;
    for (int solve = 0; solve < 4; ++solve) {
      bool solved = false;
      const std::vector<Vec3> step = newton_step(flat_, force, contact, pinned_, solved);
      if (!solved) return false;
      double scale = step_scale(step);
      std::vector<int> culprits;
      for (int attempt = 0; attempt < 8; ++attempt, scale *= 0.5) {
        const std::vector<Vec3> trial = placed(step, scale, contact);
        if (flat_.energy(trial) > energy * (1 + 1e-12)) {
          stalled = true;
          continue;
        }
        stalled = false;
        culprits = rule_breakers(trial);
        if (culprits.empty()) {
          moved = 0;
          for (size_t i = 0; i < trial.size(); ++i) moved = std::max(moved, (trial[i] - flat_.x[i]).norm());
          flat_.x = trial;
          flat_.write(flat_.x, net_);
          return true;
        }
        if (solve < 3) break;  // hold them and solve again before halving
      }
      if (culprits.empty()) return false;
      for (int i : culprits) {
        pinned_count += !pinned_[i];
        pinned_[i] = true;
      }
    }
    flat_.write(flat_.x, net_);
    return false;
  }

 private:
  std::vector<Contact> contacts(const std::vector<Vec3>& force) const {
    const double band = 0.1 * opt_.clearance + 1e-9;
    std::vector<Contact> c(flat_.x.size());
    for (size_t i = 0; i < flat_.x.size(); ++i) {
      const SurfaceDistance::Query q = dist_.query(flat_.x[i]);
      c[i].normal = offset_normal(q, flat_.x[i]);
      const double push = -force[i].dot(c[i].normal);
      c[i].active = q.signed_distance <= opt_.clearance + band && push > 0;
      if (static_cast<int>(i) < flat_.knots)
        c[i].held = knot_holds_(static_cast<int>(i));
      else if (c[i].active)
        c[i].held = push > kLeastPress && (force[i] + push * c[i].normal).norm() <= opt_.rope_friction * push;
    }
    return c;
  }

  // At most two spacings for any point (a step cannot jump over a thin part), a quarter of its
  // shortest edge for a knot.
  double step_scale(const std::vector<Vec3>& step) const {
    double scale = 1;
    for (size_t i = 0; i < step.size(); ++i) {
      const double s = step[i].norm();
      if (s > 2 * opt_.spacing) scale = std::min(scale, 2 * opt_.spacing / s);
    }
    for (size_t e = 0; e < flat_.chain.size(); ++e) {
      const double quarter = 0.25 * polyline_length(net_.edges[e].polyline);
      for (int k : {flat_.chain[e].front(), flat_.chain[e].back()}) {
        const double s = step[k].norm();
        if (s > quarter) scale = std::min(scale, quarter / s);
      }
    }
    return scale;
  }

  std::vector<Vec3> placed(const std::vector<Vec3>& step, double scale, const std::vector<Contact>& contact) const {
    std::vector<Vec3> trial = flat_.x;
    for (size_t i = 0; i < trial.size(); ++i) {
      if (pinned_[i] || contact[i].held) continue;
      const Vec3 p = flat_.x[i] + scale * step[i];
      trial[i] = contact[i].active ? onto_offset(dist_, p, opt_.clearance) : dist_.push_out(p, opt_.clearance);
    }
    return trial;
  }

  // Points whose move or new segments pass through the object, the knots of an edge shrunk
  // below the knot size, and each knot whose layout the step changed with the points beside it.
  std::vector<int> rule_breakers(const std::vector<Vec3>& trial) {
    std::vector<int> culprits;
    for (size_t i = 0; i < trial.size(); ++i)
      if (trial[i] != flat_.x[i] && segment_passes_through(dist_, flat_.x[i], trial[i], opt_.clearance))
        culprits.push_back(static_cast<int>(i));
    for (size_t e = 0; e < flat_.chain.size(); ++e) {
      const std::vector<int>& c = flat_.chain[e];
      double before = 0, after = 0;
      for (size_t i = 1; i < c.size(); ++i) {
        before += (flat_.x[c[i]] - flat_.x[c[i - 1]]).norm();
        after += (trial[c[i]] - trial[c[i - 1]]).norm();
        if (segment_passes_through(dist_, trial[c[i - 1]], trial[c[i]], opt_.clearance))
          culprits.insert(culprits.end(), {c[i - 1], c[i]});
      }
      if (after < opt_.min_edge && after < before) culprits.insert(culprits.end(), {c.front(), c.back()});
    }
    if (!culprits.empty()) return culprits;
    // Ropes are obstacles to one another: no step may bring two together that were apart.
    const std::vector<char> after = meeting_points(trial);
    for (size_t i = 0; i < after.size(); ++i)
      if (after[i] && !meeting_before_[i]) culprits.push_back(static_cast<int>(i));
    if (!culprits.empty()) return culprits;
    flat_.write(trial, net_);
    for (int k = 0; k < flat_.knots; ++k) {
      if (layout_ok_(k)) continue;
      culprits.push_back(k);
      for (const std::vector<int>& c : flat_.chain) {
        const int n = static_cast<int>(c.size());
        for (int i = 1; i <= kPointsHeldBesideKnot && i < n - 1; ++i) {
          if (c.front() == k) culprits.push_back(c[i]);
          if (c.back() == k) culprits.push_back(c[n - 1 - i]);
        }
      }
    }
    flat_.write(flat_.x, net_);
    return culprits;
  }

  // Rope points (away from every knot by a knot's size) within a rope's clearance of another
  // edge's rope: two ropes pressed into one another, or crossing where there is no knot.
  std::vector<char> meeting_points(const std::vector<Vec3>& at) const {
    // A point within the clearance of a segment is within half a cell of its midpoint.
    double longest = 0;
    for (const std::vector<int>& c : flat_.chain)
      for (size_t i = 1; i < c.size(); ++i) longest = std::max(longest, (at[c[i]] - at[c[i - 1]]).norm());
    const double cell = longest + 2 * opt_.clearance;
    const auto key = [cell](const Vec3& p, int dx, int dy, int dz) {
      const auto q = [cell](double v, int d) { return static_cast<int64_t>(std::floor(v / cell)) + d; };
      return (q(p.x(), dx) * 73856093) ^ (q(p.y(), dy) * 19349663) ^ (q(p.z(), dz) * 83492791);
    };
    std::unordered_multimap<int64_t, std::pair<int, int>> segments;  // (edge, index of its first point)
    for (size_t e = 0; e < flat_.chain.size(); ++e)
      for (size_t i = 1; i < flat_.chain[e].size(); ++i)
        segments.emplace(key(0.5 * (at[flat_.chain[e][i]] + at[flat_.chain[e][i - 1]]), 0, 0, 0),
                         std::make_pair(static_cast<int>(e), static_cast<int>(i - 1)));
    const double knot = opt_.min_edge;
    const auto near_a_knot = [&](const Vec3& p, int e) {
      const std::vector<int>& c = flat_.chain[e];
      return (p - at[c.front()]).norm() <= knot || (p - at[c.back()]).norm() <= knot;
    };
    std::vector<char> meets(at.size(), 0);
    for (size_t i = flat_.knots; i < at.size(); ++i) {
      const Vec3& p = at[i];
      const int own = flat_.edge_of[i];
      if (near_a_knot(p, own)) continue;
      for (int d = 0; d < 27 && !meets[i]; ++d) {
        const auto range = segments.equal_range(key(p, d % 3 - 1, d / 3 % 3 - 1, d / 9 - 1));
        for (auto it = range.first; it != range.second && !meets[i]; ++it) {
          const auto [e, j] = it->second;
          if (e == own || near_a_knot(p, e)) continue;
          const Vec3& a = at[flat_.chain[e][j]];
          const Vec3& b = at[flat_.chain[e][j + 1]];
          const Vec3 ab = b - a;
          const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
          meets[i] = (a + t * ab - p).norm() < opt_.clearance;
        }
      }
    }
    return meets;
  }

  const SurfaceDistance& dist_;
  RopeGraph& net_;
  const JointSettleOptions& opt_;
  const std::function<bool(int)>& layout_ok_;
  const std::function<bool(int)>& knot_holds_;
  FlatNet flat_;
  std::vector<bool> pinned_;
  std::vector<char> meeting_before_;  ///< meeting_points at the step's start
};

}  // namespace

JointSettleReport settle_net_jointly(const SurfaceDistance& distance, RopeGraph& net, const JointSettleOptions& opt,
                                     const std::function<bool(int)>& layout_ok, const std::function<bool(int)>& knot_holds,
                                     const std::function<bool()>& settled) {
  JointSettleReport report;
  JointSettler settler(distance, net, opt, layout_ok, knot_holds);
  settler.resample();
  int since_resample = 0;
  const long long work_start = surface_queries_made();
  for (; report.iterations < opt.max_iterations; ++report.iterations) {
    if (settled()) {
      report.converged = true;
      break;
    }
    if (opt.max_work > 0 && surface_queries_made() - work_start >= opt.max_work) {
      report.work_ended = true;
      break;
    }
    if (since_resample == kResampleEvery) {
      settler.resample();
      since_resample = 0;
    }
    double moved = 0;
    bool stalled = false;
    if (!settler.step(moved, stalled, report.pinned)) {
      report.converged = stalled;
      break;
    }
    ++report.kept;
    ++since_resample;
    if (moved < opt.move_tol) {
      report.converged = true;
      break;
    }
  }
  // The steps let chords cut an edge by a little: each rope handed back goes round it.
  for (RopeEdge& e : net.edges) e.polyline = bent_round_corners(distance, e.polyline, opt.clearance);
  return report;
}

}  // namespace ropenet
