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
/// Which starts the cage is tried from (docs/decisions/051).
enum class CageStarts {
  kPrincipalSections,  ///< the cross-sections through the centroid normal to the principal axes
  kPrincipalHulls,     ///< the convex hull of each in its plane: round the whole object, across its hollows
  /// Through the centroid normal to the principal axes, to the diagonals of their planes and to
  /// those of their cube (13 planes, for where the inertia is round and the axes arbitrary):
  /// each section where it is one closed curve, and its hull where that is not the same loop.
  kThirteenPlanes,
};
/// The cage's starts (closed polylines, first point repeated last): the planes are through the
/// surface's centroid, their normals from its principal axes. (Through the centre of gravity
/// instead, the sections settled into cages that held less often; a loop beside the plumb line
/// still gives slings a pair, the object hanging a little tilted.)
std::vector<Polyline> cage_loop_starts(const TriMesh& mesh, CageStarts which);
/// Lifting loops for the cage (decision 054): the same kinds of start in four vertical planes
/// through the plumb line (through `center_of_gravity` along `up`), normal to the surface's
/// horizontal principal axes and their diagonals (where its horizontal spread is round, to the
/// direction its faces most face). A loop in such a plane runs over the top of the object on
/// both sides of the plumb line, where a two-leg bridle's slings reach it.
std::vector<Polyline> lifting_loop_starts(const TriMesh& mesh, const Vec3& center_of_gravity, const Vec3& up,
                                          CageStarts which);
/// The same from an SDF already computed (only the clustering or the loop rules change).
KeyLoopsResult key_loops_from_sdf(const TriMesh& mesh, const SdfResult& sdf,
                                  const KeyLoopsOptions& options = {});

}  // namespace ropenet
