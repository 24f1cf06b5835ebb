// The curve network before selection (paper §4.3, Fig. 8): nodes where assistant curves cross
// each other and where they meet key loops (snapped to the nearest seed there, so a chain can
// pass through a loop), and where loops cross each other. Private to the network stage.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ropenet/loops/key_loops.h"
#include "ropenet/trace/assistant_curves.h"

namespace ropenet::network_detail {

enum class NodeKind { kCurveCrossing, kLoopNode, kLoopCrossing };

struct Node {
  NodeKind kind = NodeKind::kLoopNode;
  Vec3 position = Vec3::Zero();
  std::array<int, 2> loop{-1, -1};    ///< loop node: (loop, −1); loop crossing: both loops
  std::array<double, 2> arc{0, 0};    ///< arc position on those loops
  int port = -1;                      ///< loop node: port index on its loop
};

/// A candidate assistant curve in the network.
struct Candidate {
  int trace_index = -1;     ///< into TraceResult::curves
  Polyline polyline;        ///< the traced curve, its end moved onto the snapped seed
  std::vector<double> arc;  ///< cumulative arc length of `polyline`
  int start_node = -1, end_node = -1;
  int start_side = 0, end_side = 0;  ///< sides of their loops the curve lies on at each end
  int start_loop = -1, end_loop = -1;
  double length = 0;
  /// A chord joining it to a port cuts once across that port's loop (a bend of the loop beside
  /// the port), so the rope leaves the knot on the wrong side of the loop for a short way. Kept
  /// out of the program unless nothing else is feasible.
  bool wrong_side_chord = false;
};

/// A crossing between two candidates, at arc positions along each.
struct Crossing {
  int node = -1;
  std::array<int, 2> curve{-1, -1};
  std::array<double, 2> at{0, 0};
  double angle = 0;  ///< in [0, π/2]
};

struct CurveNetwork {
  std::vector<Node> nodes;
  std::vector<Candidate> candidates;
  std::vector<Crossing> crossings;
  std::vector<int> ending_side;  ///< per loop: 0, or the side (+1/−1) whose curves all return
  std::vector<std::vector<Vec3>> port_points;  ///< per loop, per port
  std::vector<std::vector<double>> port_arcs;  ///< per loop, per port: arc position
  std::vector<double> loop_lengths;            ///< per loop
  std::vector<char> active;                    ///< per loop: part of the net
};

/// Builds the network; curves on an ending side are left out (eq. 6 reconnects them as caps).
/// Curve ends meet their loop at "ports", one every `port_stride` seeds: a chain passes through
/// a loop when a curve from each side uses the same port; with a port per seed a single
/// dropped curve would break every chain through that seed.
/// Loops with active[l] == 0 are left out, with every curve that touches them.
CurveNetwork build_curve_network(const TriMesh& mesh, const std::vector<KeyLoop>& loops,
                                 const TraceResult& trace, int port_stride,
                                 const std::vector<char>& active);

/// Clusters of similar curves (eq. 9): per loop side, the candidates touching it at either
/// end, oriented away from it, clustered by shape into at most `max_clusters` (k-means seeded
/// from `seed`, SelectOptions' two fields); groups of two or more.
std::vector<std::vector<int>> similar_curve_groups(const CurveNetwork& net, int max_clusters, std::uint64_t seed);

}  // namespace ropenet::network_detail
