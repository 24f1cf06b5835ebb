// Caps of ending loops (paper Fig. 14): where the knot of a one-knot cap is tied.
#include <gtest/gtest.h>

#include <algorithm>

#include "network/detail/ending_caps.h"
#include "ropenet/core/knot_geometry.h"
#include "ropenet/intake/shapes.h"
#include "ropenet/loops/key_loops.h"

namespace ropenet {
namespace {

// The cube [-0.5, 0.5]² × [0, 1] with a loop round it at `height`, and the four points where
// the loop crosses the planes x = 0 and y = 0, in the loop's order.
struct CubeEnd {
  TriMesh mesh = make_shape("cube");
  MeshAdjacency adj{mesh};
  TriangleTree tree{mesh};
  std::vector<KeyLoop> loops;
  std::vector<Vec3> nodes;

  CubeEnd(double height, const std::vector<Vec3>& at) {
    const auto sections = plane_sections(mesh, adj, Vec3::UnitZ(), height);
    loops.push_back(make_key_loop(mesh, adj, sections.at(0), LoopSource::kFallback));
    const Polyline& line = loops[0].curve.points;
    std::vector<std::pair<size_t, Vec3>> found;  // (polyline index, node)
    for (Vec3 p : at) {
      p.z() = height;
      size_t nearest = 0;
      for (size_t i = 1; i < line.size(); ++i)
        if ((line[i] - p).norm() < (line[nearest] - p).norm()) nearest = i;
      found.push_back({nearest, p});
    }
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [i, p] : found) nodes.push_back(p);
  }
};

// Four ropes to nodes spread unevenly round a square end: the knot is tied where their pulls
// along the top cancel, not at the deepest point (the centre), where they pull it 1.05 of a
// rope's tension towards the crowded side (measured with the deepest-vertex rule).
TEST(EndingCaps, TheKnotOfAOneKnotCapSitsWhereItsRopesBalance) {
  const CubeEnd end(0.8, {{0.5, 0, 0}, {0, 0.5, 0}, {-0.5, 0.3, 0}, {-0.2, -0.5, 0}});
  const network_detail::Cap cap = network_detail::build_cap(end.mesh, end.adj, end.tree, end.loops, 0, +1, end.nodes);
  ASSERT_EQ(cap.knots.size(), 1u);
  ASSERT_EQ(cap.paths.size(), 4u);
  const Vec3 knot = cap.knots[0];
  EXPECT_NEAR(knot.z(), 1.0, 1e-9) << "on the top face";
  Vec3 pull = Vec3::Zero();
  for (const auto& path : cap.paths) {
    const Polyline& line = path.polyline;  // from its node to the knot
    pull += (point_at_arc_length(reversed(line), 0.15) - knot).normalized();
  }
  pull.z() = 0;  // along the top face
  EXPECT_LT(pull.norm(), 0.3) << "knot at (" << knot.x() << ", " << knot.y() << ")";
}

}  // namespace
}  // namespace ropenet
