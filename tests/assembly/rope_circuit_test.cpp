// The rope's circuit: on thousands of random connected 4-regular multigraphs (loops and
// parallel edges included, random rotations) one closed walk through every edge that never
// goes straight (that every written net's circuit passes `ropenet validate` is the corpus tier's).
#include <gtest/gtest.h>

#include <numeric>

#include "report/great_circles.h"
#include "ropenet/assembly/rope_circuit.h"
#include "ropenet/core/rng.h"
#include "ropenet/core/knot_geometry.h"
#include "ropenet/pipeline.h"
#include "ropenet/report/result_io.h"
#include "ropenet/report/validate.h"
#include "support/test_support.h"

namespace ropenet {
namespace {

// A random 4-regular multigraph on n knots: the 4n half-edge slots matched at random.
RopeGraph random_graph(int n, Rng& rng) {
  RopeGraph g;
  for (int k = 0; k < n; ++k) g.nodes.push_back(Vec3(k, 0, 0));
  std::vector<int> slots(4 * n);
  std::iota(slots.begin(), slots.end(), 0);
  for (int i = 4 * n - 1; i > 0; --i) std::swap(slots[i], slots[rng.below(i + 1)]);
  g.rotation.assign(n, {});
  for (int i = 0; i < 4 * n; i += 2) {
    const int a = slots[i], b = slots[i + 1], e = g.num_edges();
    g.edges.push_back({{a / 4, b / 4}, {g.nodes[a / 4], g.nodes[b / 4]}, EdgeKind::kAssistant});
    g.rotation[a / 4][a % 4] = {e, 0};
    g.rotation[b / 4][b % 4] = {e, 1};
  }
  return g;
}

void expect_valid_circuit(const RopeGraph& g, const CircuitResult& c) {
  ASSERT_EQ(c.steps.size(), g.edges.size());
  std::vector<int> used(g.num_edges(), 0);
  for (size_t i = 0; i < c.steps.size(); ++i) {
    const CircuitStep& s = c.steps[i];
    const CircuitStep& next = c.steps[(i + 1) % c.steps.size()];
    ++used[s.edge];
    ASSERT_EQ(s.to, next.from) << "the rope breaks";
    const RopeEdge& e = g.edges[s.edge];
    EXPECT_EQ(s.from, s.forward ? e.ends[0] : e.ends[1]);
    // Arriving and leaving half-edges at the knot are never opposite in the rotation.
    const HalfEdgeRef in{s.edge, s.forward ? 1 : 0}, out{next.edge, next.forward ? 0 : 1};
    const int a = rotation_index(g.rotation[s.to], in), b = rotation_index(g.rotation[s.to], out);
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    EXPECT_NE((a - b + 4) % 4, 2) << "straight through knot " << s.to;
    EXPECT_NE(a, b);
    EXPECT_EQ(c.turns[i] == Turn::kRight, b == (a + 1) % 4);
  }
  for (int u : used) EXPECT_EQ(u, 1);
}

TEST(RopeCircuit, ThousandsOfRandomMultigraphs) {
  Rng rng(2026);
  int tested = 0;
  while (tested < 3000) {
    const int n = 1 + static_cast<int>(rng.below(30));
    const RopeGraph g = random_graph(n, rng);
    if (connected_components(g) != 1) continue;
    const CircuitResult c = rope_circuit(g, static_cast<int>(rng.below(n)));
    expect_valid_circuit(g, c);
    if (::testing::Test::HasFailure()) break;
    ++tested;
  }
  EXPECT_EQ(tested, 3000);
}

TEST(RopeCircuit, OneKnotWithTwoLoops) {
  // The smallest net: one knot, two loop edges; the rotation decides which pairing turns.
  RopeGraph g;
  g.nodes = {Vec3::Zero()};
  g.edges.push_back({{0, 0}, {Vec3::Zero(), Vec3::Zero()}, EdgeKind::kKeyLoop});
  g.edges.push_back({{0, 0}, {Vec3::Zero(), Vec3::Zero()}, EdgeKind::kKeyLoop});
  for (const auto& rot : {std::array<HalfEdgeRef, 4>{HalfEdgeRef{0, 0}, {0, 1}, {1, 0}, {1, 1}},
                          std::array<HalfEdgeRef, 4>{HalfEdgeRef{0, 0}, {1, 0}, {0, 1}, {1, 1}}}) {
    g.rotation = {rot};
    expect_valid_circuit(g, rope_circuit(g));
  }
}

TEST(RopeCircuit, RefusesBrokenGraphs) {
  RopeGraph g = testing::great_circle_result().net.value();
  g.rotation.pop_back();
  EXPECT_THROW(rope_circuit(g), std::invalid_argument);
}

}  // namespace
}  // namespace ropenet
