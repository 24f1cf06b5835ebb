// The rope net as a graph: knots, edges drawn as polylines, the rotation system at every knot
// (its four half-edges counter-clockwise seen from outside) and, once assembled, the rope's
// circuit through every edge. Paper §3 ("rope net") and §5.3; DESIGN §4 and §6.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "ropenet/core/polyline.h"

namespace ropenet {

enum class EdgeKind { kKeyLoop, kAssistant, kEnding, kReinforcement };

const char* edge_kind_name(EdgeKind kind);
/// Parses "key_loop", "assistant", "ending", "reinforcement"; nullopt otherwise.
std::optional<EdgeKind> parse_edge_kind(const std::string& name);

/// One rope edge between two knots (possibly the same knot: a loop).
struct RopeEdge {
  std::array<int, 2> ends{-1, -1};  ///< knot ids; polyline runs from ends[0] to ends[1]
  Polyline polyline;                ///< ≥ 2 points, first at knot ends[0], last at knot ends[1]
  EdgeKind kind = EdgeKind::kAssistant;
};

/// A half-edge: edge `edge` seen from its end `end` (0 = ends[0], 1 = ends[1]).
struct HalfEdgeRef {
  int edge = -1;
  int end = 0;
  bool operator==(const HalfEdgeRef& o) const { return edge == o.edge && end == o.end; }
  bool operator!=(const HalfEdgeRef& o) const { return !(*this == o); }
};

/// One step of the rope's circuit: along `edge` from knot `from` to knot `to`.
/// `forward` says whether the polyline is walked from ends[0] to ends[1] (needed for loops).
struct CircuitStep {
  int edge = -1;
  int from = -1;
  int to = -1;
  bool forward = true;
};

struct RopeGraph {
  std::vector<Vec3> nodes;                       ///< knot positions
  std::vector<RopeEdge> edges;                   ///< rope edges
  std::vector<std::array<HalfEdgeRef, 4>> rotation;  ///< per knot, CCW seen from outside
  std::vector<CircuitStep> circuit;              ///< the rope, in order, closed; empty if not built

  int num_nodes() const { return static_cast<int>(nodes.size()); }
  int num_edges() const { return static_cast<int>(edges.size()); }
  double total_length() const;
};

/// The half-edges incident to each knot, in edge order (not the rotation).
std::vector<std::vector<HalfEdgeRef>> incident_halfedges(const RopeGraph& graph);
/// Number of connected components of the knot graph (0 for an empty graph).
int connected_components(const RopeGraph& graph);
/// Faces of the embedding the rotation system describes (walks that turn to the next half-edge
/// counter-clockwise at every knot). For a connected net drawn on a closed surface without
/// crossings, V − E + faces is the surface's Euler characteristic; every pair of ropes crossing
/// without a knot lowers it by two. Requires the rotation.
int rotation_faces(const RopeGraph& graph);

}  // namespace ropenet
