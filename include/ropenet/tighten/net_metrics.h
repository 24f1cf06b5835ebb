// Figures of merit of a tightened net (paper §6.2): tightness (eq. 14) and penetration.
#pragma once

#include "ropenet/core/rope_graph.h"
#include "ropenet/core/signed_distance.h"

namespace ropenet {

struct TightnessOptions {
  double step = 0.02;        ///< |p − q|: how far the edge's midpoint is pushed sideways (unit frame)
  double clearance = 0.005;  ///< the rope's radius: paths keep their centre line this far out
  double spacing = 0.01;     ///< rope points this far apart in the perturbed paths
  double contact = 0.006;    ///< a midpoint at most this far from the surface lies on it
};

struct Tightness {
  double max = 0;           ///< eq. (14): the largest rate over the sampled edges
  double min = 0;           ///< the loosest sampled edge (what a rigger worries about)
  double mean = 0;
  int sampled_edges = 0;    ///< edges whose midpoint lies on the surface (eq. 14 needs p ∈ M)
};

/// Paper eq. (14) with the sampling of §6.2: p is the midpoint (by arc length) of each edge
/// that lies on the surface, q = p moved by `step` along the surface, orthogonal to the edge,
/// to either side; the q-based net replaces that edge by the shortest collision-free ropes
/// knot → q → knot (our edge shortener, frictionless), and the rate is
/// (‖R_q‖ − ‖R‖) / ‖p − q‖. Positive: pushing the rope aside lengthens it, so it holds.
Tightness net_tightness(const SurfaceDistance& distance, const RopeGraph& net, const TightnessOptions& options);

/// Deepest point of any rope's centre line inside the object (0 if none), sampled every
/// `spacing` along the polylines (unit frame).
double max_penetration(const SurfaceDistance& distance, const RopeGraph& net, double spacing = 0.002);

}  // namespace ropenet
