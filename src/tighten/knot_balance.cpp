// Tied-net balance at a knot: best tensions by coordinate descent, evenness by bisection.
#include "ropenet/tighten/knot_balance.h"

#include <algorithm>
#include <cmath>

#include "ropenet/core/contact_cone.h"

namespace ropenet {
namespace {

Vec3 net_force(const KnotForces& k, const std::vector<double>& t) {
  Vec3 f = Vec3::Zero();
  for (size_t i = 0; i < k.directions.size(); ++i) f += t[i] * k.directions[i];
  return without_touching_push(f, k.touching);
}

// The directions the surface may push the knot along: its normal, the normals under its body,
// and their pairwise and overall means (the cone they span, sampled).
std::vector<Vec3> push_directions(const KnotForces& k) {
  std::vector<Vec3> n = {k.normal};
  for (const Vec3& b : k.body_normals)
    if (b.dot(k.normal) < 1 - 1e-6) n.push_back(b);
  const size_t base = n.size();
  Vec3 all = Vec3::Zero();
  for (size_t i = 0; i < base; ++i) {
    all += n[i];
    for (size_t j = i + 1; j < base; ++j)
      if ((n[i] + n[j]).norm() > 1e-9) n.push_back((n[i] + n[j]).normalized());
  }
  if (base > 2 && all.norm() > 1e-9) n.push_back(all.normalized());
  return n;
}

// In units of the largest tension, so that scaling every tension down does not count.
double residual_of(const KnotForces& k, const std::vector<Vec3>& pushes, const std::vector<double>& t,
                   double friction) {
  const double largest = *std::max_element(t.begin(), t.end());
  const Vec3 f = net_force(k, t);
  double best = 1e300;
  for (const Vec3& n : pushes) best = std::min(best, balance_residual(f, n, k.in_contact, friction));
  return best / std::max(largest, 1e-12);
}

}  // namespace

double balance_residual(const Vec3& f, const Vec3& normal, bool in_contact, double friction) {
  if (!in_contact) return f.norm();
  const double fn = f.dot(normal);
  if (fn > 0) return f.norm();  // pulled away from the surface: nothing holds it
  const double ft = (f - fn * normal).norm();
  return std::max(0.0, ft - friction * (-fn));
}

Vec3 without_touching_push(Vec3 f, const std::vector<Vec3>& touching) {
  for (int pass = 0; pass < (touching.size() > 1 ? 20 : 1); ++pass) {
    bool changed = false;
    for (const Vec3& u : touching) {
      const double push = f.dot(u);
      if (push > 0) {
        f -= push * u;
        changed = true;
      }
    }
    if (!changed) break;  // a pass that removes nothing leaves every later pass the same
  }
  return f;
}

// The tensions in [ratio, 1] that balance the knot best against one push direction. The residual
// is convex in each tension for a fixed push: a line search per coordinate, a few cycles.
std::vector<double> best_tensions(const KnotForces& k, const std::vector<Vec3>& push, double friction, double ratio,
                                  double& residual) {
  std::vector<double> best(k.directions.size(), 1.0);
  residual = residual_of(k, push, best, friction);
  for (int cycle = 0; cycle < 8 && residual > 1e-12 && ratio < 1; ++cycle) {
    const std::vector<double> start = best;
    for (size_t i = 0; i < best.size(); ++i) {
      // Golden-section search: one new evaluation per step, the interval down to 1e-7.
      constexpr double kGold = 0.6180339887498949;
      double lo = ratio, hi = 1;
      std::vector<double> t = best;
      double a = hi - kGold * (hi - lo), b = lo + kGold * (hi - lo);
      t[i] = a;
      double ra = residual_of(k, push, t, friction);
      t[i] = b;
      double rb = residual_of(k, push, t, friction);
      for (int it = 0; it < 34; ++it) {
        if (ra <= rb) {
          hi = b, b = a, rb = ra;
          a = hi - kGold * (hi - lo);
          t[i] = a;
          ra = residual_of(k, push, t, friction);
        } else {
          lo = a, a = b, ra = rb;
          b = lo + kGold * (hi - lo);
          t[i] = b;
          rb = residual_of(k, push, t, friction);
        }
      }
      t[i] = 0.5 * (lo + hi);
      const double r = residual_of(k, push, t, friction);
      if (r < residual) {
        residual = r;
        best = t;
      }
    }
    if (best == start) break;  // a cycle that changed nothing would repeat itself
  }
  return best;
}

TiedBalance tied_balance(const KnotForces& k, double friction, double ratio) {
  // The least residual over several push directions is not convex: descend against each one
  // alone (started together, the descent stayed in one direction's basin: a knot balanced at
  // ratio 0.25 could come out unbalanced at 0).
  TiedBalance best;
  best.residual = 1e300;
  for (const Vec3& n : push_directions(k)) {
    if (best.residual == 0) break;  // none can do better (the same answer, sooner)
    double r = 0;
    std::vector<double> t = best_tensions(k, {n}, friction, ratio, r);
    if (r < best.residual) {
      best.residual = r;
      best.tensions = std::move(t);
      best.push = n;
    }
  }
  best.force = net_force(k, best.tensions);
  return best;
}

double tension_evenness(const KnotForces& k, double friction, double tol) {
  // The descent is a local one: at a lower ratio it can stop worse than at a higher (the
  // feasible set grows, the path to its best changes), so a knot balanced at 0.25 could read
  // as unbalanced at 0. Scanning down from 1 finds the largest balanced ratio on a grid of 0.05
  // (the tension ratios a net is tightened at are on it); bisection refines it below the next.
  constexpr int kSteps = 20;
  for (int i = kSteps; i >= 0; --i) {
    const double ratio = double(i) / kSteps;
    if (tied_balance(k, friction, ratio).residual > tol) continue;
    if (i == kSteps) return 1.0;
    double lo = ratio, hi = double(i + 1) / kSteps;  // balanced at lo, not at hi
    for (int it = 0; it < 8; ++it) {
      const double mid = 0.5 * (lo + hi);
      (tied_balance(k, friction, mid).residual <= tol ? lo : hi) = mid;
    }
    return lo;
  }
  return -1.0;
}

OneTensionBalance one_tension_balance(const KnotForces& knot, double friction) {
  OneTensionBalance b{tied_balance(knot, 0, 1).residual, tied_balance(knot, friction, 1).residual};
  if (!knot.in_contact) return b;
  // The surface under the knot's body pushes along every mix of its normals at once, not one
  // direction at a time (over an edge, on a corner). What no such push takes is at right angles
  // to the normals that push, so friction at each of them may act against it.
  std::vector<Vec3> normals = {knot.normal};
  normals.insert(normals.end(), knot.body_normals.begin(), knot.body_normals.end());
  const ConePush push = push_in_cone(net_force(knot, std::vector<double>(knot.directions.size(), 1.0)), normals);
  const double left = push.leftover.norm();
  b.frictionless = std::min(b.frictionless, left);
  b.friction_held = std::min(b.friction_held, std::max(0.0, left - friction * push.press));
  return b;
}

}  // namespace ropenet
