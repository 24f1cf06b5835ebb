#include "ropenet/core/signed_distance.h"

#include <algorithm>
#include <cmath>

#include "ropenet/core/surface_point.h"

namespace ropenet {

SurfaceDistance::SurfaceDistance(const TriMesh& mesh) : tree_(mesh) {
  const int nf = mesh.num_faces();
  const MeshAdjacency adj(mesh);
  face_normal_.resize(nf);
  for (int f = 0; f < nf; ++f) face_normal_[f] = face_normal(mesh, f);
  vertex_normal_.assign(mesh.num_vertices(), Vec3::Zero());
  edge_normal_.resize(nf);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = mesh.corner(f, k), b = mesh.corner(f, (k + 1) % 3), c = mesh.corner(f, (k + 2) % 3);
      const double angle = std::acos(std::clamp((b - a).normalized().dot((c - a).normalized()), -1.0, 1.0));
      vertex_normal_[mesh.F(f, k)] += angle * face_normal_[f];
      const int g = adj.face_across(f, k);
      edge_normal_[f][k] = (face_normal_[f] + (g >= 0 ? face_normal_[g] : face_normal_[f])).normalized();
    }
  for (Vec3& n : vertex_normal_) n.normalize();
}

SurfaceDistance::Query SurfaceDistance::query(const Vec3& p) const {
  const TriangleTree::Closest c = tree_.closest_point(p);
  const TriMesh& m = tree_.mesh();
  Query q;
  q.closest = c.point;
  q.face = c.face;
  // Which feature of the face is nearest: a corner, an edge or the inside.
  const Vec3 b = barycentric(m, c.face, c.point);
  const double eps = 1e-9;
  int zeros = 0, last_zero = -1, nonzero = -1;
  for (int k = 0; k < 3; ++k) {
    if (b[k] < eps) ++zeros, last_zero = k;
    else nonzero = k;
  }
  if (zeros >= 2) q.normal = vertex_normal_[m.F(c.face, nonzero)];
  else if (zeros == 1) q.normal = edge_normal_[c.face][(last_zero + 1) % 3];  // edge opposite that corner
  else q.normal = face_normal_[c.face];
  const double d = std::sqrt(c.squared_distance);
  q.signed_distance = (p - c.point).dot(q.normal) >= 0 ? d : -d;
  return q;
}

Vec3 SurfaceDistance::push_out(const Vec3& p, double clearance) const {
  // Outside but too close: along the direction away from the surface; inside: along the
  // normal. In a concave corner a push away from one face can bring the point nearer another,
  // so it is repeated a few times.
  Vec3 x = p;
  for (int i = 0; i < 8; ++i) {
    const Query q = query(x);
    if (q.signed_distance >= clearance * (1 - 1e-9)) return x;
    const Vec3 away = q.signed_distance > 1e-12 ? Vec3((x - q.closest).normalized()) : q.normal;
    x = q.closest + clearance * away;
  }
  return x;
}

}  // namespace ropenet
