// Closed geodesics of the space outside the object, found as roots of the one-tension balance
// of every rope point (docs/decisions/051-cage-of-closed-geodesics.md).
#include "ropenet/core/closed_geodesic.h"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>

#include "ropenet/core/contact_cone.h"
#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/shortest_rope.h"

namespace ropenet {
namespace {

// Weight of even spacing against straightness in a point's balance: spacing only fixes where
// the points sit along the rope, which the tension does not.
constexpr double kSpacingWeight = 0.5;
// A point on the clearance leaves the surface only when its segments pull it off by more than
// this (of the tension).
constexpr double kLiftOff = 1e-3;

Vec3 unit(const Vec3& v) {
  const double n = v.norm();
  return n > 1e-300 ? Vec3(v / n) : Vec3::Zero();
}

// The loop as n points, evenly spaced by arc length, on or outside the clearance.
std::vector<Vec3> evenly_spaced(const SurfaceDistance& distance, Polyline line, double spacing, double clearance) {
  if (line.size() > 1 && (line.front() - line.back()).norm() > 1e-12) line.push_back(line.front());
  const double length = polyline_length(line);
  const int n = std::max(24, 3 * static_cast<int>(std::ceil(length / (3 * spacing))));
  std::vector<Vec3> points;
  points.reserve(n);
  for (int k = 0; k < n; ++k) {
    const Vec3 p = point_at_arc_length(line, length * k / n);
    points.push_back(distance.query(p).signed_distance < clearance ? onto_offset(distance, p, clearance) : p);
  }
  return points;
}

struct PointFrame {
  Vec3 t1, t2, normal;
  bool contact = false;  ///< pressed on the surface: moves in its tangent plane only
};

class LoopBalance {
 public:
  LoopBalance(const SurfaceDistance& distance, const ClosedGeodesicOptions& o) : dist_(distance), opt_(o) {}

  double contact_band() const { return opt_.clearance * (1 + 1e-3) + 1e-9; }

  // Where each point stands: on the surface and pressed on it, or free.
  std::vector<PointFrame> frames(const std::vector<Vec3>& p) const {
    const int n = static_cast<int>(p.size());
    std::vector<PointFrame> out(n);
    for (int i = 0; i < n; ++i) {
      const SurfaceDistance::Query q = dist_.query(p[i]);
      PointFrame& f = out[i];
      f.normal = offset_normal(q, p[i]);
      f.t1 = unit((std::abs(f.normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(f.normal));
      f.t2 = f.normal.cross(f.t1);
      const Vec3 pull = unit(p[(i + n - 1) % n] - p[i]) + unit(p[(i + 1) % n] - p[i]);
      // On the clearance and not pulled clearly off it (a straight stretch on a face pulls
      // neither way): moves along the surface.
      f.contact = q.signed_distance <= contact_band() && pull.dot(f.normal) < kLiftOff;
    }
    return out;
  }

  // Each point's balance at one tension: its two unit pulls less the surface's push (where it
  // is pressed on), across the rope; along the rope, the difference of its segments' lengths.
  Eigen::VectorXd residual(const std::vector<Vec3>& p, const std::vector<PointFrame>& fr) const {
    const int n = static_cast<int>(p.size());
    Eigen::VectorXd r(3 * n);
    for (int i = 0; i < n; ++i) {
      const Vec3& a = p[(i + n - 1) % n];
      const Vec3& b = p[i];
      const Vec3& c = p[(i + 1) % n];
      Vec3 pull = unit(a - b) + unit(c - b);
      if (fr[i].contact) {
        const Vec3 normal = offset_normal(dist_.query(b), b);
        pull -= std::min(0.0, pull.dot(normal)) * normal;
      }
      const Vec3 t = unit(c - a);
      const double uneven = ((c - b).norm() - (b - a).norm()) / opt_.spacing;
      r.segment<3>(3 * i) = pull - pull.dot(t) * t + kSpacingWeight * uneven * t;
    }
    return r;
  }

  // p[i] moved by d in its frame (a pressed point stays on the clearance; no point goes inside it).
  Vec3 moved(const Vec3& p, const PointFrame& f, const Vec3& d) const {
    Vec3 q = p + d.x() * f.t1 + d.y() * f.t2;
    if (!f.contact) q += d.z() * f.normal;
    const double sd = dist_.query(q).signed_distance;
    return f.contact || sd < opt_.clearance ? onto_offset(dist_, q, opt_.clearance) : q;
  }

  // Forward-difference Jacobian, three colours: points three apart never share a residual row.
  Eigen::SparseMatrix<double> jacobian(const std::vector<Vec3>& p, const std::vector<PointFrame>& fr,
                                       const Eigen::VectorXd& r) const {
    const int n = static_cast<int>(p.size());
    const double h = 1e-3 * opt_.spacing;
    std::vector<Eigen::Triplet<double>> entries;
    for (int colour = 0; colour < 3; ++colour)
      for (int axis = 0; axis < 3; ++axis) {
        std::vector<Vec3> q = p;
        std::vector<double> step(n, 0);
        for (int j = colour; j < n; j += 3) {
          if (axis == 2 && fr[j].contact) continue;
          q[j] = moved(p[j], fr[j], h * Vec3::Unit(axis));
          step[j] = h;
        }
        const Eigen::VectorXd rq = residual(q, fr);
        for (int j = colour; j < n; j += 3) {
          if (step[j] == 0) continue;
          for (int di = -1; di <= 1; ++di) {
            const int i = (j + di + n) % n;
            for (int row = 0; row < 3; ++row) {
              const double v = (rq(3 * i + row) - r(3 * i + row)) / step[j];
              if (v != 0) entries.emplace_back(3 * i + row, 3 * j + axis, v);
            }
          }
        }
      }
    Eigen::SparseMatrix<double> jac(3 * n, 3 * n);
    jac.setFromTriplets(entries.begin(), entries.end());
    return jac;
  }

  // Per segment, whether it meets the object (a start on the surface may cut a crease).
  std::vector<char> crossing_segments(const std::vector<Vec3>& p) const {
    const int n = static_cast<int>(p.size());
    std::vector<char> out(n);
    for (int i = 0; i < n; ++i) out[i] = segment_crosses_object(dist_, p[i], p[(i + 1) % n]);
    return out;
  }

 private:
  const SurfaceDistance& dist_;
  const ClosedGeodesicOptions& opt_;
};

Polyline closed(std::vector<Vec3> p) {
  if (!p.empty()) p.push_back(p.front());
  return p;
}

}  // namespace

double max_loop_pull(const SurfaceDistance& distance, const Polyline& loop, double reach, double contact) {
  const int n = static_cast<int>(loop.size()) - 1;  // the last point repeats the first
  if (n < 3) return 0;
  std::vector<double> seg(n);
  for (int i = 0; i < n; ++i) seg[i] = (loop[i + 1] - loop[i]).norm();
  // The point at arc length `reach` from point i, walking `dir` (+1 or −1).
  const auto along = [&](int i, int dir) {
    double left = reach;
    int k = i;
    for (int guard = 0; guard < n; ++guard) {
      const int next = (k + dir + n) % n;
      const double s = seg[dir > 0 ? k : next];
      if (s >= left) return Vec3(loop[k] + (loop[next] - loop[k]) * (left / s));
      left -= s;
      k = next;
    }
    return loop[k];
  };
  // The normal of every rope point pressed on the surface (within `contact`); the rope within
  // `reach` of point i may be pushed along any non-negative mix of those (the surface pushes
  // wherever the rope lies on it: over a sharp edge, along every normal of its rounded offset).
  std::vector<Vec3> normal(n);
  std::vector<char> pressed(n);
  for (int i = 0; i < n; ++i) {
    const SurfaceDistance::Query q = distance.query(loop[i]);
    pressed[i] = q.signed_distance <= contact;
    if (pressed[i]) normal[i] = offset_normal(q, loop[i]);
  }
  double worst = 0;
  std::vector<Vec3> under;
  for (int i = 0; i < n; ++i) {
    const Vec3 ahead = along(i, 1), behind = along(i, -1);
    const Vec3 pull = unit(ahead - loop[i]) + unit(behind - loop[i]);
    under.clear();
    const auto add = [&](int k) {
      if (!pressed[k]) return;
      for (const Vec3& u : under)
        if (u.dot(normal[k]) > 1 - 1e-9) return;  // the same push
      under.push_back(normal[k]);
    };
    add(i);
    for (const Vec3& x : {ahead, behind}) {  // where the pull is read
      const SurfaceDistance::Query q = distance.query(x);
      if (q.signed_distance <= contact) under.push_back(offset_normal(q, x));
    }
    for (int dir : {1, -1}) {
      double walked = 0;
      for (int k = i, guard = 0; guard < n; ++guard) {
        const int next = (k + dir + n) % n;
        walked += seg[dir > 0 ? k : next];
        if (walked > reach) break;
        add(next);
        k = next;
      }
    }
    worst = std::max(worst, push_in_cone(pull, under).leftover.norm());
  }
  return worst;
}

ClosedGeodesicResult closed_geodesic_near(const SurfaceDistance& distance, const Polyline& start,
                                          const ClosedGeodesicOptions& options) {
  const LoopBalance balance(distance, options);
  std::vector<Vec3> p = evenly_spaced(distance, start, options.spacing, options.clearance);
  const int n = static_cast<int>(p.size());
  const double contact = balance.contact_band();
  ClosedGeodesicResult out;
  double damping = 1e-3;
  for (int step = 0; step < options.max_steps; ++step) {
    out.max_pull = max_loop_pull(distance, closed(p), options.reach, contact);
    if (out.max_pull <= options.tol) break;
    const std::vector<PointFrame> fr = balance.frames(p);
    const std::vector<char> was_cut = balance.crossing_segments(p);
    const Eigen::VectorXd r = balance.residual(p, fr);
    const double cost = r.squaredNorm();
    const Eigen::SparseMatrix<double> jac = balance.jacobian(p, fr, r);
    Eigen::SparseMatrix<double> jtj = jac.transpose() * jac;
    const Eigen::VectorXd jtr = jac.transpose() * r;
    Eigen::VectorXd diag = jtj.diagonal();
    bool kept = false;
    for (int attempt = 0; attempt < 8 && !kept; ++attempt, damping *= 4) {
      Eigen::SparseMatrix<double> a = jtj;
      for (int k = 0; k < 3 * n; ++k) {
        const bool pinned = k % 3 == 2 && fr[k / 3].contact;
        a.coeffRef(k, k) += pinned ? 1e12 : damping * std::max(diag(k), 1e-9) + 1e-12;
      }
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(a);
      if (solver.info() != Eigen::Success) continue;
      const Eigen::VectorXd delta = -solver.solve(jtr);
      if (!delta.allFinite()) continue;
      double largest = 0;
      for (int i = 0; i < n; ++i) largest = std::max(largest, delta.segment<3>(3 * i).norm());
      const double scale = largest > 0.5 * options.spacing ? 0.5 * options.spacing / largest : 1.0;
      std::vector<Vec3> q(n);
      for (int i = 0; i < n; ++i) q[i] = balance.moved(p[i], fr[i], scale * delta.segment<3>(3 * i));
      const std::vector<char> cut = balance.crossing_segments(q);
      bool new_cut = false;
      for (int i = 0; i < n; ++i) new_cut = new_cut || (cut[i] && !was_cut[i]);
      if (new_cut) continue;
      if (balance.residual(q, fr).squaredNorm() >= cost) continue;  // as linearised: contacts as they were
      p = std::move(q);
      kept = true;
      ++out.steps;
      damping = std::max(1e-9, damping / 16);
    }
    if (!kept) break;
  }
  out.loop = closed(p);
  out.max_pull = max_loop_pull(distance, out.loop, options.reach, contact);
  out.settled = out.max_pull <= options.tol;
  out.length = polyline_length(out.loop);
  return out;
}

}  // namespace ropenet
