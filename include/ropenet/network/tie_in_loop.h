// Tying a reinforcement loop into a net as it stands: a rigger's extra rope, knotted wherever
// it crosses a rope of the net, the rest of the net left where it is. The paper instead adds the
// loop to the key loops and makes the whole net again (§5.2), and a net made again does not
// always tighten (docs/decisions/039-tie-in-loop.md).
#pragma once

#include <optional>
#include <string>

#include "ropenet/core/rope_graph.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/core/surface_curve.h"

namespace ropenet {

struct TieInOptions {
  double clearance = 0.005;  ///< the rope's centre line from the surface (unit frame)
  /// No new knot closer than this (arc length) to a knot or to another new knot along a rope
  /// or along the loop: the knots would be one bunch (the knot size).
  double min_gap = 0.03;
  /// A crossing seen along the surface normal where the rope is farther than this from the
  /// loop (spanning a hollow above it) cannot be tied: the loop would pass under the rope
  /// without a knot.
  double max_rise = 0.02;
};

struct TieInResult {
  std::optional<RopeGraph> net;  ///< the net with the loop tied in, or none
  int crossings = 0;
  std::string why_not;  ///< when there is no net: the reason
};

/// `net` (with its rotation) with the closed `loop` on the surface tied in: every place where
/// the loop crosses a rope, seen along the surface normal there, becomes a knot of four ropes —
/// the rope's two parts and the loop's — ordered counter-clockwise by their directions; the
/// loop's pieces between those knots are new edges (kind kReinforcement), lifted to the
/// clearance. Old knots keep their ids and positions, and their rotations name the parts of
/// their split edges. The circuit is cleared. None if the loop crosses no rope (the net would
/// come apart), a crossing cannot be tied (max_rise), or two knots would be closer than min_gap.
TieInResult tie_in_loop(const SurfaceDistance& distance, const RopeGraph& net, const SurfaceCurve& loop,
                        const TieInOptions& options);

}  // namespace ropenet
