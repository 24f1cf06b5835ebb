// 4-RoSy power field on faces (Knöppel et al. 2013), aligned with the key loops (paper §4.2).
#include "ropenet/field/cross_field.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <complex>
#include <queue>

#include "ropenet/core/errors.h"
#include "ropenet/field/geodesic_distance.h"

namespace ropenet {
namespace {

using Complex = std::complex<double>;

// Orthonormal frame of face f: e1 along its first edge, e2 = n × e1.
struct FaceFrame {
  Vec3 e1, e2, n;
};

std::vector<FaceFrame> face_frames(const TriMesh& mesh) {
  std::vector<FaceFrame> frames(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    FaceFrame& fr = frames[f];
    fr.n = face_normal(mesh, f);
    fr.e1 = (mesh.corner(f, 1) - mesh.corner(f, 0)).normalized();
    fr.e2 = fr.n.cross(fr.e1);
  }
  return frames;
}

double angle_in(const FaceFrame& fr, const Vec3& v) { return std::atan2(v.dot(fr.e2), v.dot(fr.e1)); }

Complex power4(double angle) { return std::polar(1.0, 4 * angle); }

// One mesh edge between faces f and g with the transport ρ_fg = e^{4i(α_f − α_g)} that maps a
// cross in g to the same cross seen in f (angles measured from the shared edge).
struct DualEdge {
  int f, g;
  Complex rho;
};

std::vector<DualEdge> dual_edges(const TriMesh& mesh, const MeshAdjacency& adj,
                                 const std::vector<FaceFrame>& frames) {
  std::vector<DualEdge> edges;
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int g = adj.face_across(f, k);
      if (g <= f) continue;
      const Vec3 e = (mesh.corner(f, (k + 1) % 3) - mesh.corner(f, k)).normalized();
      edges.push_back({f, g, power4(angle_in(frames[f], e) - angle_in(frames[g], e))});
    }
  return edges;
}

// Per face, the key-loop tangent it is held to: faces a loop runs through (or along) are
// fixed; the tangent of each such face is the sum of its loop segments' crosses.
void loop_constraints(const TriMesh& mesh, const MeshAdjacency& adj, const std::vector<KeyLoop>& loops,
                      const std::vector<FaceFrame>& frames, std::vector<Complex>& target,
                      std::vector<char>& fixed) {
  std::vector<const SurfaceCurve*> curves;
  std::vector<std::vector<Vec3>> tangents;
  const double reach = 2.5 * mean_edge_length(mesh);
  for (const KeyLoop& l : loops) {
    curves.push_back(&l.curve);
    tangents.push_back(smoothed_tangents(l.curve, reach));
  }
  const CurveFaceIndex index(mesh, adj, curves);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    Complex sum = 0;
    for (const auto& e : index.in_face(f)) {
      const Vec3 t = tangents[e.curve][e.segment];
      const Vec3 in_plane = t - t.dot(frames[f].n) * frames[f].n;
      if (in_plane.norm() > 0) sum += power4(angle_in(frames[f], in_plane)) * in_plane.norm();
    }
    if (std::abs(sum) > 0) {
      target[f] = sum / std::abs(sum);
      fixed[f] = 1;
    }
  }
}

// Soft targets: every face takes the cross of the nearest constrained face, carried over the
// face graph by parallel transport (a Dijkstra front from the loops).
std::vector<Complex> nearest_loop_cross(const TriMesh& mesh, const MeshAdjacency& adj,
                                        const std::vector<DualEdge>& edges,
                                        const std::vector<Complex>& target,
                                        const std::vector<char>& fixed) {
  const int nf = mesh.num_faces();
  // (neighbour, factor that carries this face's cross into the neighbour's frame)
  std::vector<std::vector<std::pair<int, Complex>>> around(nf);
  for (const DualEdge& e : edges) {
    around[e.f].push_back({e.g, std::conj(e.rho)});  // ρ_gf = conj(ρ_fg)
    around[e.g].push_back({e.f, e.rho});
  }
  std::vector<Vec3> centre(nf);
  for (int f = 0; f < nf; ++f) centre[f] = (mesh.corner(f, 0) + mesh.corner(f, 1) + mesh.corner(f, 2)) / 3.0;
  std::vector<double> dist(nf, INFINITY);
  std::vector<Complex> cross(nf, 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> todo;
  for (int f = 0; f < nf; ++f)
    if (fixed[f]) {
      dist[f] = 0;
      cross[f] = target[f];
      todo.push({0, f});
    }
  while (!todo.empty()) {
    const auto [d, f] = todo.top();
    todo.pop();
    if (d > dist[f]) continue;
    for (const auto& [g, carry] : around[f]) {
      const double nd = d + (centre[g] - centre[f]).norm();
      if (nd < dist[g] || (nd == dist[g] && f < g)) {
        dist[g] = nd;
        cross[g] = carry * cross[f];  // f's cross seen in g
        todo.push({nd, g});
      }
    }
  }
  (void)adj;
  return cross;
}

// Solves the power field with `fixed` faces held; real 2×2 blocks for each complex entry.
std::vector<Complex> solve_power_field(int nf, const std::vector<DualEdge>& edges,
                                       const std::vector<double>& edge_weight,
                                       const std::vector<double>& align_weight,
                                       const std::vector<Complex>& align_target,
                                       const std::vector<Complex>& target,
                                       const std::vector<char>& fixed) {
  std::vector<int> unknown(nf, -1);
  int n = 0;
  for (int f = 0; f < nf; ++f)
    if (!fixed[f]) unknown[f] = n++;
  std::vector<Complex> z(nf);
  for (int f = 0; f < nf; ++f) z[f] = fixed[f] ? target[f] : Complex(0);
  if (n == 0) return z;

  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * n);
  auto add_entry = [&](int i, int j, Complex a) {  // A_ij += a
    trip.emplace_back(2 * i, 2 * j, a.real());
    trip.emplace_back(2 * i, 2 * j + 1, -a.imag());
    trip.emplace_back(2 * i + 1, 2 * j, a.imag());
    trip.emplace_back(2 * i + 1, 2 * j + 1, a.real());
  };
  auto add_rhs = [&](int i, Complex b) {
    rhs[2 * i] += b.real();
    rhs[2 * i + 1] += b.imag();
  };
  for (size_t e = 0; e < edges.size(); ++e) {
    const auto& [f, g, rho] = edges[e];
    const double w = edge_weight[e];
    const int uf = unknown[f], ug = unknown[g];
    // w |z_f − ρ z_g|²: A_ff += w, A_gg += w, A_fg −= wρ, A_gf −= w ρ̄.
    if (uf >= 0) add_entry(uf, uf, w);
    if (ug >= 0) add_entry(ug, ug, w);
    if (uf >= 0 && ug >= 0) {
      add_entry(uf, ug, -w * rho);
      add_entry(ug, uf, -w * std::conj(rho));
    } else if (uf >= 0) {
      add_rhs(uf, w * rho * z[g]);
    } else if (ug >= 0) {
      add_rhs(ug, w * std::conj(rho) * z[f]);
    }
  }
  for (int f = 0; f < nf; ++f)
    if (unknown[f] >= 0 && align_weight[f] > 0) {
      add_entry(unknown[f], unknown[f], align_weight[f]);
      add_rhs(unknown[f], align_weight[f] * align_target[f]);
    }
  Eigen::SparseMatrix<double> A(2 * n, 2 * n);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success) {
    // A part of the surface that no key loop reaches and whose connection has no holonomy (a
    // separate shell of a model in several parts, say) leaves the system singular: any
    // parallel field costs nothing there. A tie to zero, a billionth of the heaviest weight,
    // makes it definite without moving the other parts' solution; the smoothing below then
    // gives such a part a smooth field of its own.
    double heaviest = 1e-12;
    for (double w : edge_weight) heaviest = std::max(heaviest, w);
    for (double w : align_weight) heaviest = std::max(heaviest, w);
    for (int i = 0; i < 2 * n; ++i) trip.emplace_back(i, i, 1e-9 * heaviest);
    A.setFromTriplets(trip.begin(), trip.end());
    solver.compute(A);
  }
  if (solver.info() != Eigen::Success) throw NoNetError("cross field: the system cannot be solved on this surface");
  const Eigen::VectorXd x = solver.solve(rhs);
  for (int f = 0; f < nf; ++f)
    if (unknown[f] >= 0) z[f] = Complex(x[2 * unknown[f]], x[2 * unknown[f] + 1]);
  return z;
}

// Nonlinear smoothing of the unit field (Instant Meshes' orientation smoothing, which the paper
// uses): each free face takes the normalised weighted mean of its neighbours' crosses carried
// into its frame (plus its soft target). The linear solve is a good start but lets |z| sag far
// from the loops, and where it sags the argument is noise; a few sweeps of this remove those
// spurious singularity pairs. Jacobi sweeps with the face's own value kept, so the order of
// faces does not matter (deterministic whatever the threads).
void smooth_unit_field(std::vector<Complex>& z, const std::vector<DualEdge>& edges,
                       const std::vector<double>& edge_weight, const std::vector<double>& align_weight,
                       const std::vector<Complex>& align_target, const std::vector<char>& fixed,
                       int sweeps) {
  const int nf = static_cast<int>(z.size());
  for (Complex& c : z) c = std::abs(c) > 0 ? c / std::abs(c) : Complex(1, 0);
  std::vector<Complex> sum(nf);
  for (int s = 0; s < sweeps; ++s) {
    for (int f = 0; f < nf; ++f) sum[f] = z[f] + align_weight[f] * align_target[f];
    for (size_t e = 0; e < edges.size(); ++e) {
      const auto& [f, g, rho] = edges[e];
      sum[f] += edge_weight[e] * rho * z[g];
      sum[g] += edge_weight[e] * std::conj(rho) * z[f];
    }
    for (int f = 0; f < nf; ++f)
      if (!fixed[f] && std::abs(sum[f]) > 0) z[f] = sum[f] / std::abs(sum[f]);
  }
}

// The representative direction of z = e^{4iθ}: angle arg(z)/4 in the face frame.
Vec3 direction_of(const FaceFrame& fr, Complex z) {
  const double theta = std::arg(z) / 4;
  return std::cos(theta) * fr.e1 + std::sin(theta) * fr.e2;
}

double wrap_quarter(double a) {  // into [−π/4, π/4)
  const double q = M_PI / 2;
  a = std::fmod(a + q / 2, q);
  if (a < 0) a += q;
  return a - q / 2;
}

}  // namespace

Vec3 CrossField::closest_direction(int f, const Vec3& heading) const {
  const Vec3 d = direction[f], e = normal[f].cross(d);
  const double a = heading.dot(d), b = heading.dot(e);
  if (std::abs(a) >= std::abs(b)) return a >= 0 ? d : Vec3(-d);
  return b >= 0 ? e : Vec3(-e);
}

double cross_field_energy(const TriMesh& mesh, const std::vector<Vec3>& direction) {
  const MeshAdjacency adj(mesh);
  const auto frames = face_frames(mesh);
  const auto edges = dual_edges(mesh, adj, frames);
  double sum = 0;
  for (const DualEdge& e : edges) {
    const Complex zf = power4(angle_in(frames[e.f], direction[e.f]));
    const Complex zg = power4(angle_in(frames[e.g], direction[e.g]));
    sum += std::norm(zf - e.rho * zg);
  }
  return edges.empty() ? 0 : sum / edges.size();
}

std::vector<double> vertex_indices(const TriMesh& mesh, const std::vector<Vec3>& direction) {
  const MeshAdjacency adj(mesh);
  const auto frames = face_frames(mesh);
  std::vector<double> index(mesh.num_vertices(), 0);
  std::vector<char> done(mesh.num_vertices(), 0);
  for (int f0 = 0; f0 < mesh.num_faces(); ++f0)
    for (int k0 = 0; k0 < 3; ++k0) {
      const int v = mesh.F(f0, k0);
      if (done[v]) continue;
      done[v] = 1;
      // Counter-clockwise around v: from the half-edge v→b of face f to the face across the
      // half-edge c→v (prev), through the shared edge v→c.
      double turning = 0, angles = 0;
      int h = 3 * f0 + k0;  // leaves v
      for (int guard = 0; guard < 64; ++guard) {
        const int f = h / 3;
        const int p = MeshAdjacency::prev(h);  // c → v
        const Vec3 vb = mesh.corner(f, (h % 3 + 1) % 3) - mesh.vertex(v);
        const Vec3 vc = mesh.corner(f, (h % 3 + 2) % 3) - mesh.vertex(v);
        angles += std::acos(std::clamp(vb.normalized().dot(vc.normalized()), -1.0, 1.0));
        const int o = adj.opposite(p);
        if (o < 0) break;
        const int g = o / 3;
        const Vec3 e = vc.normalized();
        const double carried = angle_in(frames[f], direction[f]) - angle_in(frames[f], e) + angle_in(frames[g], e);
        turning += wrap_quarter(angle_in(frames[g], direction[g]) - carried);
        h = o;  // o runs v → c in g, i.e. leaves v
        if (h / 3 == f0) break;
      }
      const double defect = 2 * M_PI - angles;
      index[v] = std::round((turning + defect) / (M_PI / 2)) / 4.0;
    }
  return index;
}

CrossField compute_cross_field(const TriMesh& mesh, const std::vector<KeyLoop>& loops,
                               const CrossFieldOptions& options) {
  const MeshAdjacency adj(mesh);
  const int nf = mesh.num_faces();
  const auto frames = face_frames(mesh);
  const auto edges = dual_edges(mesh, adj, frames);

  CrossField field;
  std::vector<Complex> target(nf, 0);
  field.constrained.assign(nf, 0);
  loop_constraints(mesh, adj, loops, frames, target, field.constrained);
  if (std::none_of(field.constrained.begin(), field.constrained.end(), [](char c) { return c; }))
    throw std::invalid_argument("cross field: no key loop to align with");

  std::vector<const SurfaceCurve*> curves;
  for (const KeyLoop& l : loops) curves.push_back(&l.curve);
  field.distance = geodesic_distance_from_curves(mesh, curves).face;

  // Paper §4.2: w = exp(−d²/2) (unit frame) on the smoothing; plus a pull towards the nearest
  // loop's cross that fades within `falloff`.
  std::vector<double> edge_weight(edges.size(), 1.0);
  if (options.edge_weights)
    for (size_t e = 0; e < edges.size(); ++e) {
      const double d = 0.5 * (field.distance[edges[e].f] + field.distance[edges[e].g]);
      edge_weight[e] = std::exp(-0.5 * d * d);
    }
  std::vector<double> align_weight(nf, 0.0);
  const std::vector<Complex> align_target = nearest_loop_cross(mesh, adj, edges, target, field.constrained);
  for (int f = 0; f < nf; ++f) {
    const double d = field.distance[f] / options.falloff;
    align_weight[f] = options.alignment * std::exp(-0.5 * d * d);
  }
  std::vector<Complex> z =
      solve_power_field(nf, edges, edge_weight, align_weight, align_target, target, field.constrained);
  smooth_unit_field(z, edges, edge_weight, align_weight, align_target, field.constrained,
                    options.smoothing_sweeps);

  field.direction.resize(nf);
  field.normal.resize(nf);
  for (int f = 0; f < nf; ++f) {
    field.direction[f] = direction_of(frames[f], z[f]);
    field.normal[f] = frames[f].n;
  }
  field.energy = cross_field_energy(mesh, field.direction);
  const std::vector<double> index = vertex_indices(mesh, field.direction);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (index[v] != 0) field.singularities.push_back({v, mesh.vertex(v), index[v]});
  return field;
}

}  // namespace ropenet
