// The rope's circuit (paper §5.3): one closed walk through every edge exactly once that turns
// left or right at every knot and never goes straight through, so each knot can be twisted
// tight. The paper adapts Fleury's algorithm; this is simpler and always succeeds:
//   pair the four half-edges at every knot into two neighbouring pairs (never opposite ones);
//   the pairs make the rope a set of closed loops; at every knot where two different loops
//   meet, switch to the other neighbouring pairing, which joins those two loops into one.
// Why it ends with one loop: switching at a knot where two distinct loops pass (one through
// each pair) reconnects their four ends into a single loop — the other neighbouring pairing
// sends each loop into the other — and loops are only ever joined, never split. Because the
// graph is connected, while two loops remain some knot has one of each, and a single pass over
// the knots (loops tracked with union–find) switches at every such knot it meets: linear time.
#pragma once

#include <vector>

#include "ropenet/core/rope_graph.h"

namespace ropenet {

enum class Turn { kLeft, kRight };

struct CircuitResult {
  std::vector<CircuitStep> steps;  ///< the rope, in order, closed
  std::vector<Turn> turns;         ///< turns[i]: at the knot step i arrives at
  int start_knot = -1;
  int switches = 0;                ///< pairings switched to join loops
};

/// Requires every knot to have degree 4, a rotation, and the graph connected. `start_knot`
/// −1 picks knot 0. Throws std::invalid_argument otherwise.
CircuitResult rope_circuit(const RopeGraph& graph, int start_knot = -1);

/// The knot a rigger reaches first: the highest along `up` (ties: the lowest id).
int highest_knot(const RopeGraph& graph, const Vec3& up);

}  // namespace ropenet
