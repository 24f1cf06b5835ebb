// Cutting a surface along closed curves: the pieces and their shape.
#include "ropenet/core/face_regions.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "ropenet/core/union_find.h"

namespace ropenet {
namespace {

// Where a curve point sits in face f: at corner k (0..2), on edge k (3..5: edge k−3 from
// corner k−3 to the next), or inside (−1).
int locate_in_face(const TriMesh& mesh, int f, const Vec3& p) {
  double scale = 0;
  for (int k = 0; k < 3; ++k) scale = std::max(scale, (mesh.corner(f, (k + 1) % 3) - mesh.corner(f, k)).norm());
  const double tol = 1e-9 * std::max(scale, 1e-300);
  for (int k = 0; k < 3; ++k)
    if ((mesh.corner(f, k) - p).norm() <= tol) return k;
  for (int k = 0; k < 3; ++k)
    if (std::sqrt(squared_distance_to_segment(p, mesh.corner(f, k), mesh.corner(f, (k + 1) % 3))) <= tol)
      return 3 + k;
  return -1;
}

}  // namespace

std::unordered_set<long long> cut_edges(const TriMesh& mesh,
                                        const std::vector<const SurfaceCurve*>& curves) {
  std::unordered_set<long long> cut;
  const int nv = mesh.num_vertices();
  auto cut_local_edge = [&](int f, int k) {
    cut.insert(edge_key(mesh.F(f, k), mesh.F(f, (k + 1) % 3), nv));
  };
  for (const SurfaceCurve* curve : curves) {
    for (int s = 0; s < curve->num_segments(); ++s) {
      const int f = curve->faces[s];
      const int a = locate_in_face(mesh, f, curve->points[s]);
      const int b = locate_in_face(mesh, f, curve->points[s + 1]);
      if (a >= 3) cut_local_edge(f, a - 3);
      if (b >= 3) cut_local_edge(f, b - 3);
      if (a >= 0 && a < 3 && b >= 0 && b < 3 && a != b) {
        // Along an edge: the edge from corner a to corner b (in either direction).
        cut_local_edge(f, (b == (a + 1) % 3) ? a : b);
      } else if ((a >= 0 && a < 3) != (b >= 0 && b < 3) && std::max(a, b) >= 3) {
        // From a corner to the opposite edge: the face is split; also cut one edge at the
        // corner so the face joins only one side.
        const int corner = (a < 3) ? a : b;
        cut_local_edge(f, corner);
      }
    }
  }
  return cut;
}

FaceRegions face_regions(const TriMesh& mesh, const MeshAdjacency& adj,
                         const std::unordered_set<long long>& cut) {
  const int nf = mesh.num_faces(), nv = mesh.num_vertices();
  UnionFind sets(nf);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int g = adj.face_across(f, k);
      if (g > f && !cut.count(edge_key(mesh.F(f, k), mesh.F(f, (k + 1) % 3), nv))) sets.unite(f, g);
    }
  FaceRegions r;
  r.label.assign(nf, -1);
  std::vector<int> id_of_root(nf, -1);
  for (int f = 0; f < nf; ++f) {
    const int root = sets.find(f);
    if (id_of_root[root] < 0) id_of_root[root] = r.count++;
    r.label[f] = id_of_root[root];
  }
  return r;
}

std::vector<std::vector<int>> boundary_cycles(const TriMesh& mesh, const MeshAdjacency& adj,
                                              const std::vector<int>& label, int which,
                                              const std::unordered_set<long long>& cut) {
  const int nh = 3 * mesh.num_faces(), nv = mesh.num_vertices();
  auto inside = [&](int h) { return h >= 0 && label[h / 3] == which; };
  auto is_cut = [&](int h) {
    return !cut.empty() && cut.count(edge_key(mesh.F(h / 3, h % 3), mesh.F(h / 3, (h % 3 + 1) % 3), nv));
  };
  auto is_boundary = [&](int h) { return inside(h) && (!inside(adj.opposite(h)) || is_cut(h)); };
  std::vector<char> used(nh, 0);
  std::vector<std::vector<int>> cycles;
  for (int start = 0; start < nh; ++start) {
    if (used[start] || !is_boundary(start)) continue;
    std::vector<int> cycle;
    int h = start;
    while (!used[h]) {
      used[h] = 1;
      cycle.push_back(h);
      // Next boundary half-edge leaving the head of h: turn around that vertex inside the set.
      int n = MeshAdjacency::next(h);
      for (int guard = 0; !is_boundary(n) && guard < 1000; ++guard) n = MeshAdjacency::next(adj.opposite(n));
      if (!is_boundary(n)) break;  // not a manifold neighbourhood; give up on this cycle
      h = n;
    }
    if (h == start) cycles.push_back(std::move(cycle));
  }
  return cycles;
}

void principal_axes(const TriMesh& mesh, const std::vector<int>& faces, Vec3& centroid,
                    Eigen::Matrix3d& axes, Vec3* spreads) {
  double area = 0;
  centroid.setZero();
  for (int f : faces) {
    const double a = face_area(mesh, f);
    centroid += a * (mesh.corner(f, 0) + mesh.corner(f, 1) + mesh.corner(f, 2)) / 3.0;
    area += a;
  }
  if (area > 0) centroid /= area;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int f : faces) {
    const double a = face_area(mesh, f);
    for (int k = 0; k < 3; ++k) {
      const Vec3 d = mesh.corner(f, k) - centroid;
      cov += (a / 3.0) * d * d.transpose();
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  // Eigen sorts ascending; we want the largest spread first, and a fixed sign per axis so the
  // result does not depend on the solver's choice.
  for (int i = 0; i < 3; ++i) {
    Vec3 v = eig.eigenvectors().col(2 - i);
    int big = 0;
    v.cwiseAbs().maxCoeff(&big);
    if (v[big] < 0) v = -v;
    axes.col(i) = v;
    if (spreads) (*spreads)[i] = eig.eigenvalues()[2 - i];
  }
}

RegionShape region_shape(const TriMesh& mesh, const MeshAdjacency& adj,
                         const std::vector<int>& label, int which,
                         const std::unordered_set<long long>& cut) {
  const int nv = mesh.num_vertices();
  auto is_cut = [&](int f, int k) {
    return cut.count(edge_key(mesh.F(f, k), mesh.F(f, (k + 1) % 3), nv)) > 0;
  };
  RegionShape shape;
  std::vector<int> faces;
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (label[f] == which) faces.push_back(f);
  const double total = surface_area(mesh);
  for (int f : faces) shape.area += face_area(mesh, f);
  shape.area_fraction = total > 0 ? shape.area / total : 0;
  principal_axes(mesh, faces, shape.centroid, shape.axes);

  // Euler characteristic with pinched vertices split into their fans: V' − E + F.
  int boundary_halfedges = 0;
  for (int f : faces)
    for (int k = 0; k < 3; ++k) {
      const int o = adj.opposite(3 * f + k);
      if (o < 0 || label[o / 3] != which || is_cut(f, k)) ++boundary_halfedges;
    }
  const long long edges = (3LL * static_cast<long long>(faces.size()) + boundary_halfedges) / 2;
  long long fans = 0;
  std::vector<int> local;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    local.clear();
    for (int f : adj.vertex_faces(v))
      if (label[f] == which) local.push_back(f);
    if (local.empty()) continue;
    UnionFind sets(static_cast<int>(local.size()));
    for (size_t i = 0; i < local.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const int g = adj.face_across(local[i], k);
        // Only edges at v join fans around v.
        if (mesh.F(local[i], k) != v && mesh.F(local[i], (k + 1) % 3) != v) continue;
        if (is_cut(local[i], k)) continue;
        const auto it = std::find(local.begin(), local.end(), g);
        if (it != local.end()) sets.unite(static_cast<int>(i), static_cast<int>(it - local.begin()));
      }
    fans += sets.sets();
  }
  const long long chi = fans - edges + static_cast<long long>(faces.size());
  shape.borders = static_cast<int>(boundary_cycles(mesh, adj, label, which, cut).size());
  shape.genus = static_cast<int>((2 - chi - shape.borders) / 2);
  return shape;
}

}  // namespace ropenet
