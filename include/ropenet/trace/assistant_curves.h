// Assistant curves (paper §4.2): from seeds along every key loop, spaced by the mean edge
// length, two curves — one into each side — leave perpendicular to the loop and then follow,
// face by face, the cross direction closest to their heading, until they reach a key loop.
// The walk is exact on the mesh (face + barycentric coordinates) with explicit handling of
// edges and vertices; it never leaves the surface. Curves that reach no loop within a length
// bound, cross themselves, or run into a singularity of the field are dropped.
#pragma once

#include <string>
#include <vector>

#include "ropenet/core/surface_curve.h"
#include "ropenet/field/cross_field.h"
#include "ropenet/loops/key_loops.h"

namespace ropenet {

struct TraceOptions {
  double seed_spacing = 0;         ///< along the loops, unit frame; 0 = half the mean edge length
  double max_length = 3.0;         ///< longer curves reach no loop (unit frame; object size 1)
  double singularity_radius = 0.25; ///< × mean edge length: closer to a singularity is "into it"
  int max_faces = 200000;          ///< faces one curve may cross before it is given up
  int threads = 0;                 ///< 0 = all cores; the curves do not depend on it
};

/// Where a curve touches a key loop.
struct LoopContact {
  int loop = -1;
  int side = 0;      ///< +1: the loop's left side (outward normal × tangent), −1: its right
  double arc = 0;    ///< arc-length position along the loop (unit frame)
  int segment = -1;  ///< loop segment, and parameter in [0, 1] along it
  double param = 0;
};

struct AssistantCurve {
  SurfaceCurve curve;  ///< open, from the seed to the arrival point
  LoopContact from;    ///< the seed: loop, the side the curve leaves into, position
  LoopContact to;      ///< the arrival: loop, the side it arrives from, position
  int seed = -1;       ///< seed index on the start loop
  double length = 0;
};

struct TraceStats {
  int seeds = 0;
  int traced = 0;
  int kept = 0;
  int no_loop = 0;       ///< too long, or gave up
  int self_crossing = 0;
  int singularity = 0;
  int stuck = 0;         ///< no way on at a vertex (degenerate)
};

struct TraceResult {
  std::vector<AssistantCurve> curves;
  std::vector<std::vector<double>> seed_arcs;  ///< per loop: arc positions of its seeds
  TraceStats stats;
};

TraceResult trace_assistant_curves(const TriMesh& mesh, const std::vector<KeyLoop>& loops,
                                   const CrossField& field, const TraceOptions& options = {});

/// One streamline, for tests and tools: from `point` in face `face`, leaving along `direction`
/// (in the face's plane), following the field until it meets one of `loops` (ignoring
/// `ignore_loop` at the very start). `outcome` is "loop", "too_long", "self_crossing",
/// "singularity" or "stuck".
struct Streamline {
  SurfaceCurve curve;
  LoopContact hit;
  std::string outcome;
};
Streamline trace_streamline(const TriMesh& mesh, const std::vector<KeyLoop>& loops,
                            const CrossField& field, int face, const Vec3& point,
                            const Vec3& direction, int ignore_loop = -1,
                            const TraceOptions& options = {});

}  // namespace ropenet
