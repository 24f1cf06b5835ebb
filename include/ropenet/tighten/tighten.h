// Tightening (paper §5.1, Algorithm 1): the total rope length is minimised over the knots'
// positions, each edge being the shortest path between its knots that keeps the rope's centre
// line at least its radius outside the object — on the (offset) surface where it wraps,
// straight where it spans a hollow. Instead of the paper's alternation of L-BFGS on the knots
// and heat-method paths through a tetrahedral mesh of the outside, every rope point is relaxed
// together: interior points towards the middle of their neighbours, knots to the geometric
// median of theirs (Weiszfeld), each then pushed back out of the offset surface; coarse to
// fine. No move may carry a segment through the object. It stops on force balance.
//
// Friction (paper Fig. 33d, §7): a taut rope with no friction slides off every bulbous end it
// is draped over (a cap over a ball behind a neck is a maximum of its length, not a minimum),
// and no net holds then. With Coulomb friction μ a rope point in contact stays where the
// sideways pull is at most μ times the pull into the surface; that is also how a real net sits.
// μ = 0 gives the frictionless geodesic net.
#pragma once

#include <string>
#include <vector>

#include "ropenet/core/rope_graph.h"

namespace ropenet {

struct TightenOptions {
  double rope_radius = 0.005;  ///< centre line's clearance from the surface (unit frame)
  double spacing = 0;          ///< rope points this far apart at the finest level; 0 = mean edge
  int levels = 1;              ///< coarse-to-fine levels (spacing doubles per level up)
  double friction = 0.3;       ///< Coulomb μ between rope and object (nylon on stone ≈ 0.3–0.5)
  /// A knot is not a point: it presses on the surface over about its own size, so its
  /// balance is judged with the ropes' directions at this arc length from it (unit frame;
  /// 0 = 6 rope radii, a twisted knot's size).
  double knot_size = 0;
  double residual_tol = 0.02;  ///< force-balance residual at a knot (see knot_residual)
  double move_tol = 1e-6;      ///< a level is done when no point moves more than this
  int max_sweeps = 1500;       ///< per level
  bool move_knots = true;      ///< false: only the edges between fixed knots are shortened
  int threads = 0;             ///< reserved; the relaxation is sequential (Gauss–Seidel)
};

struct TightenStats {
  double length_before = 0;   ///< unit frame, the initial net lifted to the rope's clearance
  double length_after = 0;
  int sweeps = 0;             ///< over all levels
  int rejected_moves = 0;     ///< moves refused because a segment would cross the object
  double max_residual = 0;    ///< largest knot residual at the end
  double mean_residual = 0;
  double max_bend_off_surface = 0;  ///< largest 1 − cos(turn) at a point not in contact
  double friction = 0;        ///< as used
  double knot_size = 0;       ///< as used (unit frame)
  // Figures of the result (paper §6.2), filled by the pipeline (tighten/net_metrics.h).
  double tightness_max = 0;    ///< eq. (14)
  double tightness_min = 0;    ///< the loosest sampled edge
  double tightness_mean = 0;
  int tightness_edges = 0;     ///< edges sampled (midpoint on the surface)
  double tightness_step = 0;   ///< |p − q| used (unit frame)
  double max_penetration = 0;  ///< deepest centre-line point inside the object (unit frame)
  bool converged = false;     ///< every knot under residual_tol
  bool layout_kept = true;    ///< every knot's rotation still the counter-clockwise order
};

struct TightenResult {
  RopeGraph graph;  ///< same knots, edges and rotation; new positions and polylines
  TightenStats stats;
};

TightenResult tighten_net(const TriMesh& mesh, const RopeGraph& net, const TightenOptions& options = {});

/// Residual of a point's force balance with unit tension in each rope: f = Σ unit directions
/// to its neighbours. Off the surface the residual is |f|; touching it (within `contact`) the
/// surface takes a push f_n into it and friction up to μ|f_n| sideways, so the residual is
/// max(0, |f_t| − μ|f_n|) (|f| if f pulls away from the surface).
double balance_residual(const Vec3& f, const Vec3& normal, bool in_contact, double friction);

/// A knot's residual: balance_residual of Σ of its ropes' unit directions read at arc length
/// `reach` (the knot's size). `incident` = incident_halfedges(graph)[knot].
double knot_residual(const RopeGraph& graph, const std::vector<HalfEdgeRef>& incident, int knot,
                     const class SurfaceDistance& distance, double contact, double friction, double reach);

}  // namespace ropenet
