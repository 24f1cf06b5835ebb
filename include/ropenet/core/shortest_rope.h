// The shortest rope between two fixed ends that keeps its clearance from the object (the inner
// problem of paper §5.1: each edge is the shortest collision-free path between its knots). In
// core because three stages use it: tightening, the network's digons, the hoist's statics.
#pragma once

#include "ropenet/core/polyline.h"
#include "ropenet/core/signed_distance.h"

namespace ropenet {

struct ShortenOptions {
  double clearance = 0.005;   ///< the rope's radius: centre line at least this far outside
  double spacing = 0.01;      ///< target distance between rope points
  /// Coulomb friction between rope and object: a point in contact stays while its sideways
  /// pull is at most μ times its pull into the surface (κ_g ≤ μ κ_n); 0 = frictionless,
  /// the rope then becomes the shortest path.
  double friction = 0;
  int max_iterations = 200;
  double move_tol = 1e-6;     ///< converged when no point moves more than this
};

struct ShortenReport {
  int iterations = 0;
  bool converged = false;
  bool blocked = false;  ///< a step would have crossed the object at every trial size
};

/// Outward unit normal of the offset surface at p, from p's nearest surface point `q`.
Vec3 offset_normal(const SurfaceDistance::Query& q, const Vec3& p);

/// p put on the offset surface at `clearance`, along the normal of its nearest surface point.
Vec3 onto_offset(const SurfaceDistance& distance, const Vec3& p, double clearance);

/// Whether segment [a, b] meets the object (exact segment query, stopped at the first triangle).
bool segment_crosses_object(const SurfaceDistance& distance, const Vec3& a, const Vec3& b);

/// Whether segment [a, b] passes through the object: it cuts it and cannot be bent round on one
/// side (its middle pushed out to `clearance`, a few levels deep), as a chord across a sharp
/// edge can; one that enters and leaves by faces looking nearly opposite ways cannot.
bool segment_passes_through(const SurfaceDistance& distance, const Vec3& a, const Vec3& b, double clearance);

/// `line` with every chord that cuts an edge or corner of the object bent round it (points
/// inserted, pushed out to `clearance`); chords that pass through are left as they are.
Polyline bent_round_corners(const SurfaceDistance& distance, const Polyline& line, double clearance);

/// Points of `line` (ends included) resampled every ~`spacing`, pushed out to `clearance`.
Polyline resample_rope(const SurfaceDistance& distance, const Polyline& line, double spacing, double clearance);

/// Two ropes leaving the same point (a[0] = b[0]) that cross: exchanges their parts from that
/// point to the first place, beyond arc length `skip` on both, where they come within `touch`
/// of each other (joined there by a short segment, if `distance` says it misses the object).
/// The total length is unchanged up to that segment. False, and nothing changed, if they
/// never meet.
bool exchange_up_to_meeting(const SurfaceDistance* distance, Polyline& a, Polyline& b, double skip, double touch);

/// 1 − cos of the turn at interior point i of `line` where it is in mid-air (farther out than
/// `contact`); 0 on the surface or where a neighbouring point coincides.
double bend_in_air(const SurfaceDistance& distance, double contact, const Polyline& line, size_t i);

/// Straightens the points of `line` that bend by more than `tol` in mid-air, which the
/// shortener's minimum does not have but its last touches leave: the points beside a chord
/// bent round an edge, and a rope's two parts joined where it was uncrossed. Each such point
/// goes onto the chord of its neighbours, or failing that onto the offset surface, where the
/// new segments keep the clearance; repeated over its neighbours. Returns the points moved.
int straighten_in_air(const SurfaceDistance& distance, Polyline& line, double clearance, double contact, double tol);

/// Shortens `line` with its two end points fixed. Minimises the discrete Dirichlet energy
/// Σ |p_{i+1} − p_i|², whose constrained minimisers are the evenly spaced shortest paths,
/// by projected Newton steps: points in contact move in their tangent plane and are put back
/// on the offset surface, free points move in space; the (block-tridiagonal) system is solved
/// exactly, so a long edge straightens in a few steps instead of the O(n²) sweeps of a
/// point-by-point relaxation. A step that would carry a point or a segment through the object
/// is halved until it does not. `line` is first resampled to the spacing.
ShortenReport shorten_between_fixed_ends(const SurfaceDistance& distance, Polyline& line, const ShortenOptions& options);

}  // namespace ropenet
