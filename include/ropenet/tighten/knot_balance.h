// Force balance at a knot of a tied net (docs/method/tighten.md). Paper eq. (11) is the
// balance of a rope sliding freely through its knots: one tension, the four unit tangents sum to
// a push the surface can take. A net's knots are tied, so each of its four ropes may carry its
// own tension; the net is balanced when tensions exist, none below `ratio` times the largest,
// whose pull the surface (with friction) can take. ratio = 1 is the paper's condition.
#pragma once

#include <vector>

#include "ropenet/core/mesh.h"

namespace ropenet {

struct KnotForces {
  std::vector<Vec3> directions;  ///< unit directions of the knot's ropes, read over its size
  std::vector<Vec3> touching;    ///< directions towards knots it touches (they push back)
  Vec3 normal = Vec3::UnitZ();   ///< outward normal of the surface at the knot
  /// Normals of the surface where the knot's body rests beyond its centre (where its ropes
  /// touch within its size): at an edge or a corner the surface pushes along any mix of them.
  std::vector<Vec3> body_normals;
  bool in_contact = false;       ///< the knot rests on the surface
};

struct TiedBalance {
  double residual = 0;           ///< of the best tensions, in units of the largest tension
  std::vector<double> tensions;  ///< the best tensions, in [ratio, 1]
  Vec3 force = Vec3::Zero();     ///< Σ tᵢ uᵢ less the touching knots' push
  Vec3 push = Vec3::UnitZ();     ///< the direction the surface pushes along at the best
};

/// Residual of a force f on a point: off the surface |f|; on it the surface takes a push f_n
/// into it and friction up to μ|f_n| sideways, so max(0, |f_t| − μ|f_n|) (|f| if f pulls away).
double balance_residual(const Vec3& f, const Vec3& normal, bool in_contact, double friction);

/// f less what the touching knots can take: each pushes back along −u with any force ≥ 0.
Vec3 without_touching_push(Vec3 f, const std::vector<Vec3>& touching);

/// The tensions in [ratio, 1] that balance the knot best (a small convex problem, solved by
/// cyclic coordinate descent).
TiedBalance tied_balance(const KnotForces& knot, double friction, double ratio);

/// A tight net tied from one rope carries one tension (paper eq. 11): the knot's four ropes
/// pull at the same tension. `frictionless`: what is left that no push of the surface can take;
/// `friction_held`: what is left once friction takes its share too, at `friction` (the rule
/// asks for at most kOneTensionFrictionShare of the real μ). Both in units of the tension. On
/// a frictionless surface a knot balances only where its ropes pass straight through it in
/// opposite pairs (four equal pulls that sum to nothing make a rhombus).
struct OneTensionBalance {
  double frictionless = 0;
  double friction_held = 0;
};
OneTensionBalance one_tension_balance(const KnotForces& knot, double friction);

/// A knot of a tight net holds at one tension when its friction-held residual, with at most
/// this share of the rope-on-object friction coefficient, is within the balance tolerance: the
/// margin against a rope or a surface slipperier than the coefficient given.
constexpr double kOneTensionFrictionShare = 0.5;

/// The largest ratio in [0, 1] at which the knot balances within `tol`, scanned down in steps
/// of 0.05 and refined by bisection (−1 if none balances):
/// 1 means its ropes could share one tension, as a rope sliding through the knot would.
double tension_evenness(const KnotForces& knot, double friction, double tol);

}  // namespace ropenet
