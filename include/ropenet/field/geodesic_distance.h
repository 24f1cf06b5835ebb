// Geodesic distance on the surface from a set of curves (the key loops), by the heat method
// (Crane et al. 2013, CGAL's implementation). Sources are the corners of the faces the curves
// pass through, so the distance is exact to within one edge of the curves.
#pragma once

#include <vector>

#include "ropenet/core/mesh.h"
#include "ropenet/core/surface_curve.h"

namespace ropenet {

struct GeodesicDistance {
  std::vector<double> vertex;  ///< per vertex (mesh units)
  std::vector<double> face;    ///< per face: mean of its corners
};

GeodesicDistance geodesic_distance_from_curves(const TriMesh& mesh,
                                               const std::vector<const SurfaceCurve*>& curves);

}  // namespace ropenet
