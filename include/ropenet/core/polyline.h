// Polylines: ordered 3D points, open or closed (a closed one repeats its first point last).
#pragma once

#include <vector>

#include "ropenet/core/mesh.h"

namespace ropenet {

using Polyline = std::vector<Vec3>;

double polyline_length(const Polyline& line);
/// True if the polyline has ≥ 2 points and its last point equals its first within `tol`.
bool polyline_closed(const Polyline& line, double tol = 1e-12);
/// Squared distance from p to segment [a, b].
double squared_distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b);
/// Squared distance from p to the polyline (to its nearest segment).
double squared_distance_to_polyline(const Vec3& p, const Polyline& line);
/// Points along the polyline so that no gap exceeds `spacing`; keeps every original point.
Polyline densify(const Polyline& line, double spacing);
/// The polyline reversed.
Polyline reversed(const Polyline& line);

}  // namespace ropenet
