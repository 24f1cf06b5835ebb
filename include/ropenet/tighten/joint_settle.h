// Tightening as one optimisation (paper §5.1, eq. 10): every rope point and every knot of the
// net moved together to shorten the whole net, the rope's clearance kept as a constraint. A
// length minimum with the knots free is the net balanced at one tension (eq. 11): the
// gradient of the length at a knot is the sum of its four ropes' unit directions.
#pragma once

#include <functional>

#include "ropenet/core/rope_graph.h"
#include "ropenet/core/signed_distance.h"

namespace ropenet {

struct JointSettleOptions {
  double clearance = 0.005;  ///< the rope's centre line at least this far outside (unit frame)
  double spacing = 0.01;     ///< rope points about this far apart
  /// An edge may not shrink below this (two knots do not pass into each other: the knot size).
  double min_edge = 0;
  int max_iterations = 100;  ///< Newton steps of the whole net (the work budget)
  long long max_work = 0;    ///< and surface queries (core/work_meter.h); 0: steps alone
  double move_tol = 1e-6;    ///< converged when no point moves more than this
  /// Coulomb friction on the rope points in contact: one whose sideways pull is at most this
  /// times its pull into the surface stays for the step. 0: the ropes are frictionless.
  double rope_friction = 0;
};

struct JointSettleReport {
  int iterations = 0;   ///< Newton steps taken (kept or not)
  int kept = 0;         ///< steps kept
  int pinned = 0;       ///< points held still for a step because they crossed or disturbed a layout
  bool converged = false;  ///< the last step moved no point more than move_tol, or `settled` held
  bool work_ended = false; ///< max_work was spent first
};

/// Moves every rope point and knot of `net` at once by projected Newton steps on the net's
/// length (an iteratively reweighted Dirichlet energy: each edge's weight makes its rope points'
/// spacing carry unit tension, so its minimum is the shortest net, evenly sampled). Points in
/// contact slide in the offset surface's tangent plane; a step is kept only if it lowers the
/// energy, carries no point or segment through the object, shrinks no edge below `min_edge`
/// and leaves `layout_ok(k)` true at every knot. Points that break one of these are held still
/// and the step solved again. A knot that `knot_holds` (friction keeps it where its ropes pull)
/// stays for the step: the net slides as a net pulled tight does, until friction holds it; so
/// does a rope point in contact that `rope_friction` holds. Stops when `settled()` holds, no
/// point moves, or the budget ends.
JointSettleReport settle_net_jointly(const SurfaceDistance& distance, RopeGraph& net, const JointSettleOptions& options,
                                     const std::function<bool(int knot)>& layout_ok,
                                     const std::function<bool(int knot)>& knot_holds,
                                     const std::function<bool()>& settled);

}  // namespace ropenet
