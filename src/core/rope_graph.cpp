#include "ropenet/core/rope_graph.h"

#include "ropenet/core/union_find.h"

namespace ropenet {

const char* edge_kind_name(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::kKeyLoop: return "key_loop";
    case EdgeKind::kAssistant: return "assistant";
    case EdgeKind::kEnding: return "ending";
    case EdgeKind::kReinforcement: return "reinforcement";
  }
  return "assistant";
}

std::optional<EdgeKind> parse_edge_kind(const std::string& name) {
  for (EdgeKind k : {EdgeKind::kKeyLoop, EdgeKind::kAssistant, EdgeKind::kEnding,
                     EdgeKind::kReinforcement})
    if (name == edge_kind_name(k)) return k;
  return std::nullopt;
}

double RopeGraph::total_length() const {
  double len = 0;
  for (const RopeEdge& e : edges) len += polyline_length(e.polyline);
  return len;
}

std::vector<std::vector<HalfEdgeRef>> incident_halfedges(const RopeGraph& graph) {
  std::vector<std::vector<HalfEdgeRef>> incident(graph.nodes.size());
  for (int e = 0; e < graph.num_edges(); ++e)
    for (int end = 0; end < 2; ++end) {
      const int node = graph.edges[e].ends[end];
      if (node >= 0 && node < graph.num_nodes()) incident[node].push_back({e, end});
    }
  return incident;
}

int rotation_faces(const RopeGraph& graph) {
  // Position of each half-edge in its knot's rotation.
  std::vector<std::array<int, 2>> slot(graph.edges.size(), {-1, -1});
  for (int k = 0; k < static_cast<int>(graph.rotation.size()); ++k)
    for (int i = 0; i < 4; ++i) slot[graph.rotation[k][i].edge][graph.rotation[k][i].end] = i;
  std::vector<std::array<char, 2>> walked(graph.edges.size(), {0, 0});
  int faces = 0;
  for (int e = 0; e < graph.num_edges(); ++e)
    for (int end = 0; end < 2; ++end) {
      if (walked[e][end]) continue;
      ++faces;
      HalfEdgeRef h{e, end};
      while (!walked[h.edge][h.end]) {
        walked[h.edge][h.end] = 1;
        // Along the edge to its other knot, then on to the next half-edge there.
        const int far_end = 1 - h.end, knot = graph.edges[h.edge].ends[far_end];
        h = graph.rotation[knot][(slot[h.edge][far_end] + 1) % 4];
      }
    }
  return faces;
}

int connected_components(const RopeGraph& graph) {
  UnionFind sets(graph.num_nodes());
  for (const RopeEdge& e : graph.edges) {
    const int a = e.ends[0], b = e.ends[1];
    if (a >= 0 && b >= 0 && a < graph.num_nodes() && b < graph.num_nodes()) sets.unite(a, b);
  }
  return sets.sets();
}

}  // namespace ropenet
