// Closing an ending loop (paper §4.3, Fig. 14): the 2k loop nodes that took a curve from the
// open side are joined over the ending side — k = 1: one path between the two; k ≥ 2: k − 1
// extra knots in a chain, the first and last joined to three nodes each, the others to two —
// by shortest paths on the surface that share no vertex, so every node and knot has degree 4.
#pragma once

#include <vector>

#include "ropenet/core/aabb_tree.h"
#include "ropenet/core/errors.h"
#include "ropenet/core/polyline.h"
#include "ropenet/loops/key_loops.h"

namespace ropenet::network_detail {

struct CapPath {
  int from_node = -1;   ///< index into the cap's nodes, or −1 for a knot-to-knot link
  int from_knot = -1;   ///< for links: the first knot
  int to_knot = -1;     ///< the knot it ends at (−1: the path ends at node `to_node`)
  int to_node = -1;
  Polyline polyline;    ///< from its start to its end
};

struct Cap {
  std::vector<Vec3> knots;  ///< the extra knots (mesh vertices of the ending side)
  std::vector<CapPath> paths;
  int shared_paths = 0;     ///< paths that had to run along an earlier one (crowded cap)
  bool paired = false;      ///< no room for a knot: nodes joined in neighbouring pairs
};

/// A cap that cannot be built; names its loop so the selection can leave that loop out.
class CapError : public NoNetError {
 public:
  CapError(int loop, const std::string& message) : NoNetError(message), loop_(loop) {}
  int loop() const { return loop_; }

 private:
  int loop_;
};

/// Builds the cap of `loop` on its side `side` for nodes at `points` (in order along the loop).
/// Where the side is too narrow for a four-way knot, the nodes are joined in neighbouring
/// pairs instead. Throws NoNetError when the ending side gives no room even for that.
Cap build_cap(const TriMesh& mesh, const MeshAdjacency& adj, const TriangleTree& tree,
              const std::vector<KeyLoop>& loops, int loop, int side, const std::vector<Vec3>& points);

}  // namespace ropenet::network_detail
