// Contracting empty digon faces of a selected net (src/network/digons.cpp).
#pragma once

#include "ropenet/core/rope_graph.h"
#include "tighten/shortest_rope.h"

namespace ropenet {

/// Digon faces whose two ropes, shortened between their knots at the rope's clearance, come
/// no farther than `together` from each other (and no third rope joins their knots).
int digons_falling_together(const RopeGraph& graph, const SurfaceDistance& distance, const ShortenOptions& options,
                            double together);

/// Merges the two knots of every such digon into one knot of degree four, at the middle of the
/// shorter rope, dropping the two ropes; returns how many were merged.
/// Requires the rotation; keeps the graph connected and 4-regular.
int contract_empty_digons(RopeGraph& graph, const SurfaceDistance& distance, const ShortenOptions& options,
                          double together);

}  // namespace ropenet
