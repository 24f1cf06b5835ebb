// A closed rope pulled tight at one tension, settled where it is straight: a closed geodesic of
// the space outside the object (on the surface at the rope's clearance, straight in the air where
// it spans a hollow). A net of such loops crossing at knots balances at one tension by
// construction — four equal pulls cancel only where both ropes pass straight through (paper
// eq. 11; docs/decisions/051-cage-of-closed-geodesics.md). On convex parts a closed geodesic is a
// saddle of the length, not a minimum, so it is found as a root of the balance, not by shortening.
#pragma once

#include "ropenet/core/polyline.h"
#include "ropenet/core/signed_distance.h"

namespace ropenet {

struct ClosedGeodesicOptions {
  double clearance = 0.005;  ///< the rope's centre line keeps this from the object (unit frame)
  double spacing = 0.01;     ///< distance between rope points (unit frame)
  /// Arc length over which straightness is judged (the knot's size: what a knot on the loop
  /// would read).
  double reach = 0.03;
  double tol = 0.005;        ///< settled when no point's pull, read over `reach`, exceeds this (of the tension)
  int max_steps = 60;        ///< Levenberg–Marquardt steps (each: one Jacobian, a few trial solves)
};

struct ClosedGeodesicResult {
  Polyline loop;             ///< closed: the first point repeated last
  bool settled = false;      ///< max_pull ≤ tol
  double max_pull = 0;       ///< largest one-tension pull at a point, read over `reach` (of the tension)
  double length = 0;
  int steps = 0;             ///< steps kept
};

/// The closed geodesic nearest `start` (a closed polyline, first point repeated last or not),
/// by Levenberg–Marquardt on every rope point's balance at one tension: the two unit pulls of its
/// segments, less what the surface pushes back where the rope presses on it, and even spacing
/// along the rope. A step is kept only if no segment crosses the object.
ClosedGeodesicResult closed_geodesic_near(const SurfaceDistance& distance, const Polyline& start,
                                          const ClosedGeodesicOptions& options);

/// The largest one-tension pull at a point of a closed loop (first point repeated last), each
/// read with the rope's directions at `reach` either side, less the surface's push: any
/// non-negative mix of the normals at the rope points within `reach` that press on it (within
/// `contact` of the object).
double max_loop_pull(const SurfaceDistance& distance, const Polyline& loop, double reach, double contact);

}  // namespace ropenet
