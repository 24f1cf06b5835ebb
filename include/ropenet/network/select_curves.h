// From key loops and assistant curves to a rope net (paper §4.3, eqs. 2–9, Figs. 7–14):
// the curve network (nodes at crossings and on the loops), the 0/1 program that picks the
// curves — solved with GLPK and re-solved with cuts until the net is connected, which the
// paper does not guarantee — and the post-processing: degree-2 nodes merged, each ending loop
// closed with one or two extra knots, the rotation at every knot. The result is a connected
// graph whose every knot has degree 4.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ropenet/core/rope_graph.h"
#include "ropenet/loops/key_loops.h"
#include "ropenet/trace/assistant_curves.h"

namespace ropenet {

struct SelectOptions {
  int k1 = 2;                       ///< eq. (7): at least 2·k1 curves reach an ending loop
  int k2 = 3;                       ///< eq. (7): at most 2·k2
  double min_angle = 1.0471975511965976;  ///< eq. (8): θ = π/3
  int max_clusters = 16;            ///< eq. (9): upper bound for the elbow rule
  bool cluster = true;              ///< eq. (9) on/off
  std::uint64_t seed = 1;           ///< k-means seeding
  /// Per MILP solve: branch-and-bound subproblems before the best incumbent is kept. A count,
  /// not a clock, so that a slower machine selects the same net.
  long node_limit = 10000;
  /// The work of all the selection's solves together, in simplex iterations × the program's
  /// size (variables + rows), which an iteration's cost follows (0: no bound but the nodes and
  /// rounds): a program of thousands of curves spends seconds a node, so nodes alone do not
  /// bound it. Once spent, the selection gives no net, and says so (the repair's cage follows).
  double max_simplex_work = 0;
  double time_limit_s = 600;        ///< per MILP solve, a guard against a hang only
  int max_cut_rounds = 30;          ///< connectivity cuts
  /// Solves that may add rows keeping knots two knot sizes apart (knot_rules.h); 0: none are
  /// added. Off in the pipeline: with GLPK each such solve took seconds and the runs that
  /// needed them many (decision 058).
  int max_crowd_rounds = 0;
  int port_stride = 5;              ///< seeds per port where curves meet a loop
  /// Prefer the shortest net instead of the longest (eq. 2 negated): the fewest, shortest
  /// curves the constraints allow, so that more knots are crossings of key loops. The repair
  /// asks for it where the longest net would slide at one tension; tests use it to see the
  /// connectivity cuts at work.
  bool minimize_length = false;
  double rope_radius = 0.005;       ///< unit frame; the digons whose ropes fall together (digons.cpp)
  /// Unit frame: no two knots formed closer than two of these (the knot's size, 6 rope radii).
  double knot_size = 0.03;
  /// No knot formed whose ropes, read over a knot's size, leave an angular gap wider than
  /// π less this: π/6, the 30° a curve must at least leave its loop at (curve_network.cpp), so a
  /// curve the network admits never breaks it at a straight loop. Not relaxed.
  double knot_gap_margin = 0.5235987755982988;
  /// Assistant curves (trace indices) the program may not choose (the selection adds the
  /// curves of knots it cannot form, select_curves.cpp).
  std::vector<int> excluded_curves;
  /// Key loops (indices) left out of the net from the start.
  std::vector<int> excluded_loops;
  /// A net chosen again: how many rungs of the relaxation ladder the net before it needed, and
  /// the key loops it had to leave out. Fewer curves cannot need less, so they stand from the
  /// start and are not tried again.
  int relaxations_done = 0;
  std::vector<int> dropped_loops;
};

struct SelectStats {
  int candidates = 0;      ///< assistant curves in the program (ending-side ones removed)
  int ending_loops = 0;
  int loop_nodes = 0, crossing_nodes = 0, loop_crossings = 0;
  int clusters = 0;        ///< rows of eq. (9)
  int variables = 0, rows = 0;  ///< of the last program solved
  int rounds = 0;          ///< solves (1 + connectivity cuts + relaxations)
  double solve_seconds = 0;    ///< in GLPK, all rounds
  double cluster_seconds = 0;  ///< Fréchet distances, MDS, k-means
  double gap = 0;          ///< relative MIP gap of the last solve (0 = optimal)
  long nodes = 0;          ///< branch-and-bound subproblems, all rounds
  long iterations = 0;     ///< simplex iterations, all rounds
  double simplex_work = 0; ///< Σ iterations × (variables + rows), all rounds (max_simplex_work)
  std::string status;      ///< of the last solve
  std::vector<std::string> relaxations;  ///< what had to be relaxed, in order
  int selected = 0;        ///< curves chosen
  bool shortest = false;   ///< the objective was the shortest net (SelectOptions::minimize_length)
  int shared_cap_paths = 0;  ///< cap paths that run along another for a stretch (crowded caps)
  int paired_caps = 0;       ///< ending loops too narrow for a knot, closed by paired paths
  int loops_left_out = 0;    ///< key loops that could not take part (see relaxations)
  int contracted_digons = 0;  ///< empty two-rope faces whose knots were merged into one
  int dropped_loops = 0;      ///< curves cut by two knots that fell onto themselves, left out
  double length_unit = 0;  ///< rope length before tightening, unit frame
  /// Places where two ropes cross without a knot, from the Euler characteristic of the
  /// rotation's embedding against the surface's ((χ_surface − χ_net) / 2; 0 when the drawing
  /// is the embedding the rotation describes).
  int unknotted_crossings = 0;
  int crowded_knot_rows = 0;   ///< rows keeping knots two knot sizes apart, added as solutions broke them
  int one_sided_pairs = 0;     ///< pairs of curves kept apart: their knot would pull one way
  int one_sided_curves = 0;    ///< curves kept out: they leave a loop almost along it
};

struct SelectResult {
  RopeGraph graph;                 ///< unit frame; rotation filled, circuit empty
  std::vector<int> selected;       ///< indices into the trace result's curves
  std::vector<char> active_loops;  ///< per key loop: part of the net (0: left out)
  int relaxations_done = 0;        ///< rungs of the relaxation ladder this net needed
  SelectStats stats;
};

/// Throws NoNetError (exit 4) with the reason when no connected 4-regular net can be built.
SelectResult select_rope_net(const TriMesh& mesh, const std::vector<KeyLoop>& loops,
                             const TraceResult& curves, const SelectOptions& options = {});

}  // namespace ropenet
