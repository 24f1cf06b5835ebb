// Rules every knot the selection may form must meet (issue [2/5] item 1), as rows of the 0/1
// program over the candidate curves: no two knots closer than two knot sizes, and no knot
// whose four ropes leave an angular gap of π less the margin or more (then no positive
// tensions balance it on a frictionless surface). Private to the network stage.
#pragma once

#include <utility>
#include <vector>

#include "network/detail/curve_network.h"
#include "ropenet/core/aabb_tree.h"
#include "ropenet/core/mesh.h"

namespace ropenet::network_detail {

/// Σ coefficient · x_candidate ≤ upper.
struct CandidateRow {
  std::vector<std::pair<int, double>> terms;
  double upper = 0;
};

/// Rows that keep knots two knot sizes apart, for the pairs of nodes the choice `chosen` (per
/// candidate) forms closer than `2 · knot_size` (straight, in the unit frame) with nothing of
/// the object between them (the segment between the knots' bodies, half a knot size out along
/// the surface normal, clear of it: two knots on either side of a thin leg do not touch): each
/// row says not both, and the choice breaks it. Added to the program as they are found, as the
/// connectivity cuts are (every pair of the network's nodes would be millions of rows where
/// curves cross densely). A node is formed as a knot when its curves are chosen: a crossing
/// when both of its curves are (x_a + x_b − 1 ≥ 1), a loop node when a curve ends there (on a
/// loop with two open sides the curves of one side count, eq. 5 making the other side's
/// equal; on an ending loop those of its open side), a loop crossing always (two of those
/// close together are not rows: nothing in the program forms them).
std::vector<CandidateRow> crowded_knot_rows(const CurveNetwork& net, const std::vector<char>& chosen, double knot_size,
                                           const TriangleTree& tree);

/// Candidates that would form a knot whose four ropes, read over `reach` from it and seen along
/// the surface normal, leave a gap wider than π − margin (no positive tensions balance it on a
/// frictionless surface).
struct OneSidedKnots {
  /// Curves that do so alone: at a loop node, one leaving within the margin of the loop's
  /// direction there, either way (the gap on its own side is then over π − margin whatever the
  /// fourth rope does). Kept out of the program: a bound, not a row.
  std::vector<int> curves;
  /// Pairs (a, b) that do so together: two curves crossing at less than the margin, and the two
  /// curves through a node of a kinked loop.
  std::vector<std::pair<int, int>> pairs;
};
/// Ending-loop nodes are judged for their curves alone here, and once their caps are laid in
/// full (GraphBuilder): the cap's rope is not known before.
OneSidedKnots one_sided_knots(const TriangleTree& tree, const std::vector<KeyLoop>& loops, const CurveNetwork& net,
                              double reach, double margin);

}  // namespace ropenet::network_detail
