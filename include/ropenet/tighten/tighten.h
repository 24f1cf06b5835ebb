// Tightening (paper §5.1, Algorithm 1). Each edge is shortened between its knots, its centre
// line kept at least the rope's radius outside the object — on the (offset) surface where it
// wraps, straight where it spans a hollow — until friction holds each point (½ μ, the share the
// verdict allows a knot: decision 064), by projected Newton steps on a
// block-tridiagonal system (core/shortest_rope) instead of the paper's heat-method paths
// through a tetrahedral mesh. Optionally (joint_steps) the whole net is then shortened at once,
// rope points and knots together (joint_settle.h), until friction holds its knots at one
// tension. Knots out of balance then move by Newton-sized steps with back-tracking, their
// edges shortened again; no step may carry a point or a segment through
// the object, let knots pass into each other, or change the order of the ropes at a knot.
// It stops on force balance, not on a step count.
//
// Balance (docs/method/tighten.md): the paper's condition — the four unit tangents
// sum to a push the surface can take, one tension through the knot — has no stable solution
// on convex parts (a net over a ball or a cap slides off as its length goes down), so a tied
// net is asked for instead: each rope at a knot may carry its own tension, none below
// `tension_ratio` of the largest (ratio 1 is the paper's condition, and the figures report it
// too). Knots have Coulomb friction μ with the object over their own size; a rope point has
// it where it presses on the object, so an edge is a shortest path only where friction does
// not hold it short of one (in the air and on flat parts it is straight).
#pragma once

#include <string>
#include <vector>

#include "ropenet/core/rope_graph.h"
#include "ropenet/tighten/knot_balance.h"

namespace ropenet {

struct TightenOptions {
  double rope_radius = 0.005;  ///< centre line's clearance from the surface (unit frame)
  double spacing = 0;          ///< rope points this far apart; 0 = the mesh's mean edge length
  double friction = 0.3;       ///< Coulomb μ between rope and object (nylon on stone ≈ 0.3–0.5)
  /// A knot is not a point: it presses on the surface over about its own size, so its
  /// balance is judged with the ropes' directions at this arc length from it (unit frame;
  /// 0 = 6 rope radii, a twisted knot's size).
  double knot_size = 0;
  /// Two knots cannot come closer than their size: an edge no longer than this is two knots
  /// touching, which push each other apart (unit frame; 0 = the knot size). Without it a net
  /// whose ropes can shorten by sliding knots together (a closed run of curves that is not a
  /// geodesic, as assistant curves often are) collapses to zero-length edges.
  double min_edge_length = 0;
  /// Tied net: each rope at a knot may carry its own tension, down to this fraction of the
  /// largest (1: one tension, the paper's balance of a rope sliding through its knots). A
  /// quarter: no rope is near slack, and every net whose knots are not one-sided can hold.
  double tension_ratio = 0.25;
  double residual_tol = 0.02;  ///< force-balance residual at a knot (tied_balance, units of tension)
  int max_rounds = 200;        ///< rounds of knot moves (each knot once per round)
  bool move_knots = true;      ///< false: only the edges between fixed knots are shortened
  /// Levenberg–Marquardt steps that settle the knots at one tension after the rounds (0: none).
  int one_tension_steps = 0;
  /// Newton steps of the whole net at once (joint_settle.h) before the knot moves (0: none).
  int joint_steps = 0;
  /// Surface queries (core/work_meter.h) this tightening may make; once spent, no more whole-net
  /// steps, rounds of knot moves or settling begin, and the net is judged as it stands. The
  /// repair's tries get what is left of its work budget. 0: no bound but the step counts.
  long long max_work = 0;
  /// Arc length at which the order of the ropes round a knot is read (the validator's).
  double layout_reach = 0.01;
};

struct TightenStats {
  double length_before = 0;   ///< unit frame, the initial net lifted to the rope's clearance
  double length_after = 0;
  int rounds = 0;             ///< rounds of knot moves
  int knot_moves = 0;         ///< accepted knot moves
  int settle_steps = 0;       ///< kept steps of the settling at one tension
  int joint_steps = 0;        ///< kept Newton steps of the whole net (joint_settle.h)
  bool joint_converged = false;  ///< the whole-net steps ended settled or at a minimum
  bool work_ended = false;       ///< max_work was spent before the net settled
  int rejected_moves = 0;     ///< knot moves refused (no decrease, crossing, or layout change)
  int uncrossed_knots = 0;    ///< knots whose ropes came out crossed and were exchanged back
  int restored_knots = 0;      ///< knots whose ropes left their order and were moved till they kept it
  int blocked_edges = 0;      ///< edge shortenings stopped because every step crossed the object
  double max_residual = 0;    ///< largest knot residual at the end (tied, at tension_ratio)
  /// One tension (paper eq. 11), the rule a tight net is judged by (knot_balance.h): per knot,
  /// the residuals at one tension without friction and held by kOneTensionFrictionShare × μ.
  std::vector<OneTensionBalance> one_tension;
  double max_one_tension_frictionless = 0;
  double max_one_tension_friction_held = 0;
  int sliding_knots = 0;       ///< knots whose friction-held residual at one tension is over residual_tol
  bool holds_at_one_tension = false;  ///< none slides
  double min_evenness = 0;    ///< smallest tension_evenness over the knots (1: one tension)
  double mean_evenness = 0;
  double tension_ratio = 0;   ///< as used
  double mean_residual = 0;
  double max_bend_off_surface = 0;  ///< largest 1 − cos(turn) at a point not in contact
  int straightened_points = 0;  ///< points left bending in mid-air, straightened at the end
  int bent_points = 0;        ///< points not in contact that turn by more than kStraightTol
  double friction = 0;        ///< as used
  double residual_tol = 0;    ///< as used
  double knot_size = 0;       ///< as used (unit frame)
  double min_edge_length = 0; ///< as used (unit frame)
  int touching_edges = 0;     ///< edges whose knots touch (length ≤ kTouchBand × min_edge_length)
  /// Edges shorter than a knot (knot_size): two knots closer than one is wide, which nobody can
  /// tie as drawn (DESIGN §6). A net with any is not written.
  int short_edges = 0;
  // Figures of the result (paper §6.2), filled by the pipeline (tighten/net_metrics.h).
  double tightness_max = 0;    ///< eq. (14)
  double tightness_min = 0;    ///< the loosest sampled edge
  double tightness_mean = 0;
  int tightness_edges = 0;     ///< edges sampled (midpoint on the surface)
  double tightness_step = 0;   ///< |p − q| used (unit frame)
  double max_penetration = 0;  ///< deepest centre-line point inside the object (unit frame)
  bool converged = false;     ///< every knot under residual_tol
  bool layout_kept = true;    ///< every knot's rotation still the counter-clockwise order
  std::vector<int> layout_changed_knots;  ///< knots whose rotation is not the order, in index order
  /// Knots whose layout changed or whose residual is over the tolerance, in index order; where
  /// there are none, both knots of every edge that bends in mid-air or is shorter than a knot.
  std::vector<int> unsettled_knots;
};

struct TightenResult {
  RopeGraph graph;  ///< same knots, edges and rotation; new positions and polylines
  TightenStats stats;
};

TightenResult tighten_net(const TriMesh& mesh, const RopeGraph& net, const TightenOptions& options = {});

/// Ropes leaving a knot within this angle (radians) lie side by side: either order is theirs.
constexpr double kBundleAngle = 0.05;

/// An edge at most this many times min_edge_length long counts as two knots touching.
constexpr double kTouchBand = 1.25;

/// An edge is shorter than a knot where its length is under knot_size × (1 − this): the share
/// allows for the rounding of lengths written to the file.
constexpr double kShortEdgeTol = 1e-3;

/// A rope point in mid-air is straight if its turn, 1 − cos, is at most this (validate's
/// default straight_tol): a rope in the air has nothing to bend it.
constexpr double kStraightTol = 0.02;

/// A knot's size, in rope radii: a twisted knot is about six radii across.
constexpr double kKnotSizeRadii = 6;

/// DESIGN §6: no rope point of a written net lies deeper inside the object than this (unit
/// frame; `validate`'s `penetration_tol_unit`).
constexpr double kMaxPenetration = 1e-3;

/// A knot is two strands thick where a rope is one: its centre bears on the surface up to
/// this many rope radii farther out than a rope's centre line does.
constexpr double kKnotThicknessRadii = 1;

/// The forces at a knot: its ropes' unit directions read at arc length `reach` (its size),
/// the directions of the knots it touches (edges no longer than kTouchBand × `min_edge`), and
/// its contact with the surface (its centre within `contact` + kKnotThicknessRadii × `rope_radius`,
/// its body where its ropes come within `contact`). `incident` = incident_halfedges(graph)[knot].
KnotForces knot_forces(const RopeGraph& graph, const std::vector<HalfEdgeRef>& incident, int knot,
                       const class SurfaceDistance& distance, double contact, double rope_radius, double reach,
                       double min_edge);

}  // namespace ropenet
