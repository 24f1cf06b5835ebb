#include "ropenet/field/geodesic_distance.h"

#include <algorithm>

#include "backends/cgal/cgal_backend.h"

namespace ropenet {

GeodesicDistance geodesic_distance_from_curves(const TriMesh& mesh,
                                               const std::vector<const SurfaceCurve*>& curves) {
  std::vector<int> sources;
  for (const SurfaceCurve* c : curves)
    for (int f : c->faces)
      for (int k = 0; k < 3; ++k) sources.push_back(mesh.F(f, k));
  std::sort(sources.begin(), sources.end());
  sources.erase(std::unique(sources.begin(), sources.end()), sources.end());
  GeodesicDistance d;
  d.vertex = cgal::geodesic_distances(mesh, sources);
  d.face.resize(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f)
    d.face[f] = (d.vertex[mesh.F(f, 0)] + d.vertex[mesh.F(f, 1)] + d.vertex[mesh.F(f, 2)]) / 3.0;
  return d;
}

}  // namespace ropenet
