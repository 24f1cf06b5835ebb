#include "ropenet/core/mesh.h"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>

namespace ropenet {

Vec3 face_normal_scaled(const TriMesh& mesh, int f) {
  const Vec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
  return (b - a).cross(c - a);
}

Vec3 face_normal(const TriMesh& mesh, int f) {
  const Vec3 n = face_normal_scaled(mesh, f);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

double face_area(const TriMesh& mesh, int f) { return 0.5 * face_normal_scaled(mesh, f).norm(); }

double surface_area(const TriMesh& mesh) {
  double area = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) area += face_area(mesh, f);
  return area;
}

double mean_edge_length(const TriMesh& mesh) {
  if (mesh.num_faces() == 0) return 0;
  double sum = 0;
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) sum += (mesh.corner(f, (k + 1) % 3) - mesh.corner(f, k)).norm();
  return sum / (3.0 * mesh.num_faces());
}

Box3 bounding_box(const TriMesh& mesh) {
  Box3 box;
  for (int v = 0; v < mesh.num_vertices(); ++v) box.extend(mesh.vertex(v));
  return box;
}

MassProperties mass_properties(const TriMesh& mesh) {
  // Shift to the box centre first: far-off origins would cost precision.
  const Vec3 origin = bounding_box(mesh).center();
  double six_volume = 0;
  Vec3 moment = Vec3::Zero();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Vec3 a = mesh.corner(f, 0) - origin, b = mesh.corner(f, 1) - origin,
               c = mesh.corner(f, 2) - origin;
    const double v6 = a.dot(b.cross(c));
    six_volume += v6;
    moment += v6 * (a + b + c);  // tetra centroid (a+b+c)/4 times its volume v6/6
  }
  MassProperties mp;
  mp.volume = six_volume / 6.0;
  mp.centroid = six_volume != 0 ? Vec3(origin + moment / (4.0 * six_volume)) : origin;
  return mp;
}

MeshAdjacency::MeshAdjacency(const TriMesh& mesh) {
  const int nf = mesh.num_faces();
  opposite_.assign(3 * nf, -1);
  vertex_faces_.assign(mesh.num_vertices(), {});
  // Directed edge (from, to) -> half-edge. A repeated directed edge means two faces run the
  // edge the same way (not oriented) or more than two faces share it (not manifold).
  std::unordered_map<long long, int> directed;
  directed.reserve(3 * nf);
  const long long n = mesh.num_vertices();
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const long long a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      if (!directed.emplace(a * n + b, 3 * f + k).second)
        throw std::invalid_argument("mesh is not an oriented 2-manifold (repeated directed edge)");
      vertex_faces_[a].push_back(f);
    }
  }
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const long long a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      const auto it = directed.find(b * n + a);
      if (it != directed.end()) {
        opposite_[3 * f + k] = it->second;
      } else {
        ++boundary_count_;
      }
    }
  }
}

}  // namespace ropenet
