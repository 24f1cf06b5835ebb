// Internal steps of the key-loop stage, one file each: loops from the segmentation
// (sdf_loops.cpp) and fallback loops (fallback_loops.cpp).
#pragma once

#include <string>
#include <vector>

#include "ropenet/loops/key_loop.h"

namespace ropenet::loops_detail {

/// Paper §4.1: boundary cycles of every segment, split where a segment touches itself; a
/// cycle sharing no edge with another is a key loop; of cycles sharing edges the shortest is
/// kept; loops shorter than min_length are dropped. `cycles_found` reports the candidates.
std::vector<KeyLoop> sdf_boundary_loops(const TriMesh& mesh, const MeshAdjacency& adj,
                                        const Segmentation& segmentation, double min_length,
                                        int& cycles_found);

/// Drops segmentation loops around bumps: loops that cut off less than 35% of the surface and
/// whose piece stands out of the loop's plane by less than half the loop's diameter (a patch
/// on a convex part is no place a rope can hold). Loops around handles are kept.
void drop_bump_loops(const TriMesh& mesh, const MeshAdjacency& adj, std::vector<KeyLoop>& loops,
                     int& dropped);

/// Replaces near-planar segmentation loops (which zig-zag along mesh edges) by the plane
/// section through them, when it follows the loop closely and crosses no other loop.
void replace_planar_loops(const TriMesh& mesh, const MeshAdjacency& adj, std::vector<KeyLoop>& loops);

/// The convex hull of closed curves in the plane through `origin` with normal `normal`, as a
/// closed polyline of their points (a rope round all of them, across the gaps between them);
/// empty if it has fewer than three corners.
Polyline hull_in_plane(const std::vector<SurfaceCurve>& curves, const Vec3& origin, const Vec3& normal);

/// Adds fallback loops to `loops` where the rule of docs/method/loops.md asks for them;
/// explains each addition (or failure) in `notes`.
void add_fallback_loops(const TriMesh& mesh, const MeshAdjacency& adj, const KeyLoopsOptions& options,
                        std::vector<KeyLoop>& loops, std::vector<std::string>& notes);

}  // namespace ropenet::loops_detail
