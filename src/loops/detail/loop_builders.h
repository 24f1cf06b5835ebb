// Internal steps of the key-loop stage, one file each: loops from the segmentation
// (sdf_loops.cpp) and fallback loops (fallback_loops.cpp).
#pragma once

#include <string>
#include <vector>

#include "ropenet/loops/key_loops.h"

namespace ropenet::loops_detail {

/// Paper §4.1: boundary cycles of every segment, split where a segment touches itself; a
/// cycle sharing no edge with another is a key loop; of cycles sharing edges the shortest is
/// kept; loops shorter than min_length are dropped. `cycles_found` reports the candidates.
std::vector<KeyLoop> sdf_boundary_loops(const TriMesh& mesh, const MeshAdjacency& adj,
                                        const Segmentation& segmentation, double min_length,
                                        int& cycles_found);

/// A key loop from a closed surface curve: length and the faces on each side.
KeyLoop make_key_loop(const TriMesh& mesh, const MeshAdjacency& adj, SurfaceCurve curve,
                      LoopSource source);

/// Adds fallback loops to `loops` where the rule of docs/design-notes.md asks for them;
/// explains each addition (or failure) in `notes`.
void add_fallback_loops(const TriMesh& mesh, const MeshAdjacency& adj, const KeyLoopsOptions& options,
                        std::vector<KeyLoop>& loops, std::vector<std::string>& notes);

}  // namespace ropenet::loops_detail
