// Reinforcement loops (paper §5.2, "loop-reinforcement processing", Fig. 19): when no hoisting
// plan keeps every rope under its limit, closed field-aligned loops through the overloaded
// edges become key loops, and the net is generated again around them.
#pragma once

#include <string>
#include <vector>

#include "ropenet/field/cross_field.h"
#include "ropenet/loops/key_loops.h"

namespace ropenet {

struct ReinforcementOptions {
  /// Campen et al. 2012's balance of length against alignment: a loop costs
  /// c_α = Σ |e| sqrt(cos²θ + α² sin²θ), θ between the step and the field (paper: α = 30).
  double alpha = 30;
  double min_length = 0.2;  ///< unit frame: shorter closed loops are not worth a rope
  double max_length = 4.0;  ///< unit frame: the search gives up beyond this cost / length
  /// A loop with more than max_shared of its length within along_distance of a key loop runs
  /// along it: it would add nothing.
  double along_distance = 0.03;
  double max_shared = 0.3;
};

struct ReinforcementLoops {
  std::vector<KeyLoop> loops;      ///< to add to the key loops (source kReinforcement)
  std::vector<std::string> notes;  ///< what was found, or why a point got no loop
};

/// For each point (on or near the surface), the loop of least c_α through the mesh vertex
/// nearest it, in each of the field's two line directions there, along mesh edges, always
/// moving forward along the field (so it cannot fold back on itself). Kept: simple loops of at
/// least min_length that do not run along a loop of `existing`; of new loops that cross each
/// other, the shorter (paper §5.2). Unlike the paper, a loop may cross key loops: ours already
/// do (the principal cross-sections of docs/method/loops.md), and the paper's rule leaves no
/// loop at all on such objects (every field line crosses one of them). Deterministic.
ReinforcementLoops reinforcement_loops(const TriMesh& mesh, const CrossField& field,
                                       const std::vector<KeyLoop>& existing, const std::vector<Vec3>& through,
                                       const ReinforcementOptions& options = {});

/// c_α of a closed curve on `mesh` against `field` (each segment's angle to the nearest field
/// line in its face), for tests and reports.
double loop_alignment_cost(const TriMesh& mesh, const CrossField& field, const SurfaceCurve& curve, double alpha);

}  // namespace ropenet
