// The key-loop stage: SDF → segmentation → boundary loops → fallback loops (paper §4.1).
#include "ropenet/loops/key_loops.h"

#include <algorithm>
#include <cmath>

#include "loops/detail/loop_builders.h"

namespace ropenet {

int KeyLoopsResult::count(LoopSource source) const {
  return static_cast<int>(std::count_if(loops.begin(), loops.end(),
                                        [&](const KeyLoop& l) { return l.source == source; }));
}

namespace {

// The options with the shortest loop raised to the room two knots need (kLoopKnotRoom knot sizes).
KeyLoopsOptions with_knot_room(KeyLoopsOptions options) {
  options.min_length = std::max(options.min_length, kLoopKnotRoom * options.knot_size);
  return options;
}

}  // namespace

KeyLoopsResult key_loops_from_sdf(const TriMesh& mesh, const SdfResult& sdf,
                                  const KeyLoopsOptions& given) {
  const KeyLoopsOptions options = with_knot_room(given);
  const MeshAdjacency adj(mesh);
  KeyLoopsResult result;
  result.sdf = sdf;
  result.segmentation = segment_from_sdf(mesh, sdf, options.segmentation);
  result.segment_count = result.segmentation.segment_count;
  result.loops = loops_detail::sdf_boundary_loops(mesh, adj, result.segmentation,
                                                  options.min_length, result.boundary_cycles);
  if (options.drop_bump_loops) {
    int dropped = 0;
    loops_detail::drop_bump_loops(mesh, adj, result.loops, dropped);
    if (dropped > 0)
      result.notes.push_back("dropped " + std::to_string(dropped) +
                             " segmentation loop(s) around bumps (nothing for a rope to hold)");
  }
  if (options.planar_sdf_loops) loops_detail::replace_planar_loops(mesh, adj, result.loops);
  if (options.fallback.enabled)
    loops_detail::add_fallback_loops(mesh, adj, options, result.loops, result.notes);
  return result;
}

KeyLoopsResult compute_key_loops(const TriMesh& mesh, const KeyLoopsOptions& options) {
  return key_loops_from_sdf(mesh, compute_sdf(mesh, options.sdf), options);
}

KeyLoopsResult fallback_key_loops(const TriMesh& mesh, const KeyLoopsOptions& options) {
  const MeshAdjacency adj(mesh);
  KeyLoopsResult result;
  loops_detail::add_fallback_loops(mesh, adj, with_knot_room(options), result.loops, result.notes);
  return result;
}

}  // namespace ropenet
