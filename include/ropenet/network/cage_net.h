// A net of closed loops alone, knotted where they cross: the cage (docs/decisions/051). Each
// loop is first settled as a closed geodesic near its start (core/closed_geodesic.h); every
// crossing of two loops is a knot of degree 4 through which both ropes pass straight, so the
// net balances at one tension wherever its loops are straight.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ropenet/core/closed_geodesic.h"
#include "ropenet/core/rope_graph.h"
#include "ropenet/core/signed_distance.h"

namespace ropenet {

struct CageOptions {
  ClosedGeodesicOptions geodesic;  ///< how each loop is settled (clearance, spacing, reach)
  double knot_size = 0.03;         ///< no two knots closer than two of these (unit frame)
  /// A loop enters only if its largest pull, once settled, is at most this (of the tension).
  /// None is kept out by default: the edges between knots are shortened again when the cage is
  /// tightened, so only a loop's bend at its knots counts, and a loop that stalls with a pull
  /// where no knot will be (a sharp edge crossed aslant) may still make a cage that holds.
  double admit_pull = INFINITY;
  /// At most this many loops (the repair asks three of the 13 planes' starts: like a parcel's
  /// ribbons, each pair crossing twice; the principal planes' sections may give more, a torus's
  /// four tube loops and two equators).
  int max_loops = std::numeric_limits<int>::max();
  /// Starts (indices) whose loops may not enter: a loop left out of a cage that did not hold.
  std::vector<int> left_out;
  /// Whether a bridle can take a set of loops (given as a net, each loop one closed edge); where
  /// set, a cage it accepts is chosen over any it does not (decision 054).
  std::function<bool(const RopeGraph& loops)> offers_slings;
};

struct CageResult {
  RopeGraph graph;                   ///< rotation filled, circuit empty; empty if no net
  std::vector<ClosedGeodesicResult> loops;  ///< each loop as settled
  int loops_in_net = 0;              ///< loops in the cage (the others are left out)
  std::vector<int> chosen;           ///< the loops in the cage (indices of the starts), ascending
  std::vector<std::array<int, 2>> knot_loops;  ///< per knot of `graph`, the two loops crossing there
  std::vector<int> edge_loops;       ///< per edge of `graph`, the loop it is an arc of
  bool offers_slings = false;        ///< CageOptions::offers_slings accepts the cage
  std::string why_not;               ///< why there is no net, if there is none
};

/// The cage around `starts` (closed polylines near the surface): each settled as a closed
/// geodesic (the first `settled.size()` are taken as settled already: a cage made again from the
/// same starts); of those not left out and straight to `admit_pull` that do not cross themselves, the cage is grown
/// from each as a seed in turn (straightest first): a loop joins if it crosses a loop already in
/// it and fits (its crossings two knot sizes from every other crossing, no touch away from
/// them), up to `max_loops`; of the grown sets, one whose loops cross at two places or more
/// wins over one that does not, then one `offers_slings` (where set) accepts over one it does
/// not, then the most loops (ties: the straighter seed); knots at its crossings. No net (`why_not`) if fewer than two loops are straight enough or no two of them
/// cross cleanly at two places.
CageResult cage_net(const SurfaceDistance& distance, const std::vector<Polyline>& starts, const CageOptions& options,
                    const std::vector<ClosedGeodesicResult>& settled = {});

/// A loop's strand at a knot: the loop, and the cosine of the angle between its two ropes there
/// (−1: straight through; above 0: it turns back).
struct StrandAtKnot {
  int loop = -1;
  double cos_between = -1;
};

/// Of the loops crossing at `knot` (`edge_loops`: each edge's loop), the one whose strand bends
/// more there, its ropes' directions read at `reach` along each. At one tension a knot balances
/// only where both strands pass straight through it (decision 051), so the more bent one is what
/// keeps it from balancing. loop −1 if the knot is not a crossing of two loops.
StrandAtKnot more_bent_strand_at(const RopeGraph& net, int knot, const std::vector<int>& edge_loops, double reach);

/// Two edges of `net` whose ropes come within `radius` of each other farther than `knot_size`
/// from their knots (two ropes crossing without a knot), or none. A cage is checked with it once
/// tightened: its edges are shortened one by one, and nothing else keeps one from sliding
/// across another.
/// Also two edges between the same two knots that lie on each other all along (every point of
/// each within a rope's diameter of the other: two crossings of a pair of loops drawn together as
/// the cage is tightened, its digon collapsed into one path that two ropes cannot share).
std::optional<std::pair<int, int>> ropes_meeting_away_from_knots(const RopeGraph& net, double radius, double knot_size);

/// Whether edges `a` and `b` join the same two knots and lie on each other all along (every
/// point of each within 2 × `radius` of the other).
bool ropes_lie_on_each_other(const RopeEdge& a, const RopeEdge& b, double radius);

}  // namespace ropenet
