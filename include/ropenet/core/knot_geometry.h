// Geometry at a knot: the direction each rope edge leaves in, the surface normal there, and the
// rotation system read off the geometry (four half-edges counter-clockwise seen from outside).
#pragma once

#include <array>
#include <optional>

#include "ropenet/core/aabb_tree.h"
#include "ropenet/core/rope_graph.h"

namespace ropenet {

/// Point of the polyline at arc length `s` from its start (clamped to the end).
Vec3 point_at_arc_length(const Polyline& line, double s);

/// Unit direction in which half-edge h leaves its knot, measured to the polyline point at arc
/// length `reach` (or the far end if the edge is shorter). Zero if degenerate.
Vec3 halfedge_direction(const RopeGraph& graph, HalfEdgeRef h, double reach);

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

/// True if `a` and `b` hold the same cyclic order (a rotation of one another).
bool same_cyclic_order(const std::array<HalfEdgeRef, 4>& a, const std::array<HalfEdgeRef, 4>& b);

/// Position (0..3) of h in rot, or −1.
int rotation_index(const std::array<HalfEdgeRef, 4>& rot, HalfEdgeRef h);

}  // namespace ropenet
