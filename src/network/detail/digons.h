// Contracting empty digon faces of a selected net, and dropping loops that fall onto themselves
// (src/network/digons.cpp).
#pragma once

#include "ropenet/core/rope_graph.h"
#include "ropenet/core/shortest_rope.h"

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

/// Closed curves of the net cut by just two knots whose two ropes, shortened between the knots,
/// come no farther than `together` from each other (a loop round the inside of a tunnel falls
/// onto the chord across it: nothing holds it there). Each such loop is dropped: its two ropes
/// go and each of its knots becomes a plain stretch of the curve that crossed it (V − 2, E − 4).
/// Returns how many were dropped. Requires the rotation; keeps the graph connected and 4-regular.
int drop_loops_falling_together(RopeGraph& graph, const SurfaceDistance& distance, const ShortenOptions& options,
                                double together);

}  // namespace ropenet
