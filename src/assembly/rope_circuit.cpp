#include "ropenet/assembly/rope_circuit.h"

#include <stdexcept>

#include "ropenet/core/union_find.h"

namespace ropenet {
namespace {

// Half-edge slots: slot 4·knot + position in the knot's rotation.
struct Slots {
  std::vector<int> other_end;  // slot at the other end of the same edge
  std::vector<HalfEdgeRef> half;
};

Slots slots_of(const RopeGraph& g) {
  const int n = g.num_nodes();
  Slots s;
  s.other_end.assign(4 * n, -1);
  s.half.resize(4 * n);
  std::vector<std::array<int, 2>> slot_of_edge(g.num_edges(), {-1, -1});
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < 4; ++i) {
      const HalfEdgeRef h = g.rotation[k][i];
      if (h.edge < 0 || h.edge >= g.num_edges() || g.edges[h.edge].ends[h.end] != k)
        throw std::invalid_argument("rope_circuit: rotation does not match the edges");
      if (slot_of_edge[h.edge][h.end] >= 0) throw std::invalid_argument("rope_circuit: half-edge listed twice");
      slot_of_edge[h.edge][h.end] = 4 * k + i;
      s.half[4 * k + i] = h;
    }
  for (int e = 0; e < g.num_edges(); ++e) {
    if (slot_of_edge[e][0] < 0 || slot_of_edge[e][1] < 0)
      throw std::invalid_argument("rope_circuit: an edge is missing from the rotation");
    s.other_end[slot_of_edge[e][0]] = slot_of_edge[e][1];
    s.other_end[slot_of_edge[e][1]] = slot_of_edge[e][0];
  }
  return s;
}

}  // namespace

int highest_knot(const RopeGraph& graph, const Vec3& up) {
  int best = -1;
  for (int k = 0; k < graph.num_nodes(); ++k)
    if (best < 0 || graph.nodes[k].dot(up) > graph.nodes[best].dot(up)) best = k;
  return best;
}

CircuitResult rope_circuit(const RopeGraph& g, int start_knot) {
  const int n = g.num_nodes();
  if (n == 0) throw std::invalid_argument("rope_circuit: no knot");
  if (static_cast<int>(g.rotation.size()) != n) throw std::invalid_argument("rope_circuit: no rotation");
  if (connected_components(g) != 1) throw std::invalid_argument("rope_circuit: the net is not connected");
  const Slots s = slots_of(g);

  // pairing[k] = 0: (0,1)(2,3); 1: (1,2)(3,0). Never (0,2) or (1,3): those go straight.
  std::vector<int> pairing(n, 0);
  auto partner = [&](int slot) {
    const int k = slot / 4, i = slot % 4;
    if (pairing[k] == 0) return 4 * k + (i ^ 1);
    return 4 * k + (i == 0 ? 3 : i == 3 ? 0 : i == 1 ? 2 : 1);
  };
  // Loops of the rope: slots joined along edges and through pairs.
  UnionFind loops(4 * n);
  for (int slot = 0; slot < 4 * n; ++slot) {
    loops.unite(slot, s.other_end[slot]);
    loops.unite(slot, partner(slot));
  }
  CircuitResult result;
  for (int k = 0; k < n; ++k) {
    // The two pairs at k lie on different loops: switch, which joins them.
    if (loops.find(4 * k) != loops.find(4 * k + 2)) {
      pairing[k] = 1 - pairing[k];
      loops.unite(4 * k, 4 * k + 2);
      ++result.switches;
    }
  }
  if (loops.sets() != 1) throw std::logic_error("rope_circuit: loops left after the pass");

  // Walk the rope from the start knot's first slot.
  result.start_knot = start_knot >= 0 ? start_knot : 0;
  const int first = 4 * result.start_knot;
  int slot = first;
  do {
    const HalfEdgeRef h = s.half[slot];
    const RopeEdge& e = g.edges[h.edge];
    const int arrive = s.other_end[slot];
    result.steps.push_back({h.edge, e.ends[h.end], e.ends[1 - h.end], h.end == 0});
    const int leave = partner(arrive);
    // Arriving on position i, leaving on i + 1 (counter-clockwise seen from outside) is a
    // right turn; on i − 1 a left turn.
    result.turns.push_back((leave % 4) == (arrive % 4 + 1) % 4 ? Turn::kRight : Turn::kLeft);
    slot = leave;
  } while (slot != first && result.steps.size() <= g.edges.size());
  if (result.steps.size() != g.edges.size()) throw std::logic_error("rope_circuit: the walk missed edges");
  return result;
}

}  // namespace ropenet
