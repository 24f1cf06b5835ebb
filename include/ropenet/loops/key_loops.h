// Key loops (paper §4.1): closed curves at the places a rope must hold — necks, forks,
// branches — from the boundaries of an SDF segmentation; plus loops of our own where the
// segmentation leaves the object free (primitives, handles, large uncut parts), which the
// paper cannot do (its Fig. 33a). The rule is in docs/method/loops.md.
#pragma once

#include <string>
#include <vector>

#include "ropenet/loops/key_loop.h"

namespace ropenet {

struct KeyLoopsResult {
  std::vector<KeyLoop> loops;
  int segment_count = 0;          ///< segments of the SDF segmentation
  int boundary_cycles = 0;        ///< segment-boundary cycles before selection
  std::vector<std::string> notes; ///< why fallback loops were added, or could not be
  SdfResult sdf;                  ///< kept so a new clustering does not recompute it
  Segmentation segmentation;
  int count(LoopSource source) const;
};

/// SDF, segmentation, loop extraction and fallback loops.
KeyLoopsResult compute_key_loops(const TriMesh& mesh, const KeyLoopsOptions& options = {});

/// The fallback rules alone, as for an object the segmentation gives no loop: cross-sections
/// around the principal axes (at waists, else through the centroid), then the loops the other
/// rules add (docs/method/loops.md). The repair makes a net around these where the key loops
/// gave none.
KeyLoopsResult fallback_key_loops(const TriMesh& mesh, const KeyLoopsOptions& options = {});
/// The convex hull, in its plane, of each of the three cross-sections through the centroid
/// normal to the principal axes (closed: first point repeated last): a rope's start round the
/// whole object in that plane, across its hollows (the cage's loops, network/cage_net.h).
std::vector<Polyline> principal_section_hulls(const TriMesh& mesh);
/// The same from an SDF already computed (only the clustering or the loop rules change).
KeyLoopsResult key_loops_from_sdf(const TriMesh& mesh, const SdfResult& sdf,
                                  const KeyLoopsOptions& options = {});

}  // namespace ropenet
