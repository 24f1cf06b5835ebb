// Geometry at a knot: the direction each rope edge leaves in, the surface normal there, and the
// rotation system read off the geometry (four half-edges counter-clockwise seen from outside).
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "ropenet/core/aabb_tree.h"
#include "ropenet/core/rope_graph.h"

namespace ropenet {

/// Point of the polyline at arc length `s` from its start (clamped to the end).
Vec3 point_at_arc_length(const Polyline& line, double s);

/// Unit direction in which half-edge h leaves its knot, measured to the polyline point at arc
/// length `reach` (or the far end if the edge is shorter). Zero if degenerate.
Vec3 halfedge_direction(const RopeGraph& graph, HalfEdgeRef h, double reach);

/// The widest angle between neighbouring directions around `normal` once projected onto its
/// plane, in [0, 2π]: above π all of them pull into one half-plane, and no positive tensions
/// balance them there (issue: a knot must leave no angular gap of π or more). 2π where fewer
/// than two directions have a tangential part.
double largest_angular_gap(const std::vector<Vec3>& directions, const Vec3& normal);

/// Outward direction at p: the face normal of the nearest surface point when p is within
/// `on_surface` of it, else the unit vector from that point to p (p outside) or to it (inside).
Vec3 outward_normal(const TriangleTree& tree, const Vec3& p, double on_surface);

/// The knot's half-edges ordered counter-clockwise about `normal`, starting with the first
/// incident half-edge (edge order). nullopt if the knot does not have 4 half-edges or two
/// directions are within `min_angle` radians of each other once projected (order ambiguous).
std::optional<std::array<HalfEdgeRef, 4>> rotation_from_geometry(
    const RopeGraph& graph, int node, const Vec3& normal, double reach, double min_angle = 1e-3);

/// True if the geometry allows `rotation` as the counter-clockwise order about `normal`: the
/// directions, taken in that order, turn once round, where ropes leaving within `tie_angle`
/// of each other (lying side by side) may be taken in either order.
bool geometry_allows_rotation(const RopeGraph& graph, int node, const Vec3& normal, double reach,
                              const std::array<HalfEdgeRef, 4>& rotation, double tie_angle);

/// Knots joined by an edge no longer than `touch_length` lie against each other: one bunched
/// knot. The bunch of `node`: the knots reached from it over such edges (loops excluded), in
/// breadth-first order from `node` along the file rotation (deterministic).
std::vector<int> knot_bunch(const RopeGraph& graph, int node, double touch_length);

/// The rotation of `node`'s bunch contracted to one knot: the file rotations merged across a
/// spanning tree of its touching edges (at each contracted edge the far knot's half-edges,
/// from the one after it round to the one before it, take its place), without the half-edges
/// of the bunch's other touching edges (ropes inside the bunch). For a single knot, its
/// rotation.
std::vector<HalfEdgeRef> bunch_rotation(const RopeGraph& graph, const std::vector<int>& bunch, double touch_length);

/// The layout rule of the tightened net (docs/method/tighten.md, "Layout"): a knot
/// that touches no other knot must allow its rotation (geometry_allows_rotation, with the
/// normal at its position); the knots of a bunch are judged as one, by the bunch's contracted
/// rotation against the directions of its outer ropes seen from the bunch's centre (each read
/// where the rope is `reach` beyond the farthest knot of the bunch from the centre), in the
/// tangent plane of the normal at the centre; a rope between two of its knots that never gets
/// that far from the centre is inside the bunch and skipped. `normal_at(p)`: the outward
/// normal at p.
bool layout_allowed(const RopeGraph& graph, int node, double touch_length,
                    const std::function<Vec3(const Vec3&)>& normal_at, double reach, double tie_angle);

/// True if `a` and `b` hold the same cyclic order (a rotation of one another).
bool same_cyclic_order(const std::array<HalfEdgeRef, 4>& a, const std::array<HalfEdgeRef, 4>& b);

/// Position (0..3) of h in rot, or −1.
int rotation_index(const std::array<HalfEdgeRef, 4>& rot, HalfEdgeRef h);

}  // namespace ropenet
