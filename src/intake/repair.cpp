// Surface checks and repair: keep a good closed surface, reorient a consistently orientable
// one, wrap everything else with CGAL's alpha wrap (DESIGN §3 "Intake").
#include "ropenet/intake/repair.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>

#include "backends/cgal/cgal_backend.h"
#include "ropenet/core/errors.h"
#include "ropenet/core/union_find.h"

namespace ropenet {
namespace {

struct EdgeUse {
  int face;
  bool forward;  // the face runs the edge from the smaller to the larger vertex index
};
using EdgeMap = std::map<std::pair<int, int>, std::vector<EdgeUse>>;

EdgeMap build_edge_map(const CleanSoup& soup) {
  EdgeMap edges;
  for (int f = 0; f < static_cast<int>(soup.triangles.size()); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = soup.triangles[f][k], b = soup.triangles[f][(k + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back({f, a < b});
    }
  return edges;
}

// Vertices whose incident faces split into more than one fan (corners joined through the
// edges at that vertex).
int count_nonmanifold_vertices(const CleanSoup& soup, const EdgeMap& edges) {
  const int nf = static_cast<int>(soup.triangles.size());
  UnionFind corners(3 * nf);
  auto corner_of = [&](int f, int v) {
    for (int k = 0; k < 3; ++k)
      if (soup.triangles[f][k] == v) return 3 * f + k;
    return -1;
  };
  for (const auto& [edge, uses] : edges)
    for (size_t i = 1; i < uses.size(); ++i)
      for (int v : {edge.first, edge.second})
        corners.unite(corner_of(uses[0].face, v), corner_of(uses[i].face, v));
  std::vector<int> first_root(soup.points.size(), -1);
  std::vector<char> bad(soup.points.size(), 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = soup.triangles[f][k], root = corners.find(3 * f + k);
      if (first_root[v] < 0) first_root[v] = root;
      else if (first_root[v] != root) bad[v] = 1;
    }
  return static_cast<int>(std::count(bad.begin(), bad.end(), 1));
}

// Flip bits that make every shared edge run in opposite directions; nullopt if impossible.
std::optional<std::vector<char>> consistent_orientation(const CleanSoup& soup,
                                                        const EdgeMap& edges) {
  const int nf = static_cast<int>(soup.triangles.size());
  std::vector<std::vector<std::pair<int, bool>>> adjacent(nf);  // (face, must differ in flip)
  for (const auto& [edge, uses] : edges) {
    if (uses.size() != 2) continue;
    // Same stored direction: exactly one of the two must flip.
    const bool differ = uses[0].forward == uses[1].forward;
    adjacent[uses[0].face].push_back({uses[1].face, differ});
    adjacent[uses[1].face].push_back({uses[0].face, differ});
  }
  std::vector<char> flip(nf, -1);
  for (int seed = 0; seed < nf; ++seed) {
    if (flip[seed] >= 0) continue;
    flip[seed] = 0;
    std::queue<int> todo;
    todo.push(seed);
    while (!todo.empty()) {
      const int f = todo.front();
      todo.pop();
      for (const auto& [g, differ] : adjacent[f]) {
        const char want = static_cast<char>(flip[f] ^ (differ ? 1 : 0));
        if (flip[g] < 0) {
          flip[g] = want;
          todo.push(g);
        } else if (flip[g] != want) {
          return std::nullopt;
        }
      }
    }
  }
  return flip;
}

TriMesh mesh_from_triangles(const std::vector<Vec3>& points,
                            const std::vector<std::array<int, 3>>& tris) {
  TriMesh mesh;
  mesh.V.resize(static_cast<int>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) mesh.V.row(i) = points[i].transpose();
  mesh.F.resize(static_cast<int>(tris.size()), 3);
  for (size_t f = 0; f < tris.size(); ++f) mesh.F.row(f) << tris[f][0], tris[f][1], tris[f][2];
  return mesh;
}

std::vector<std::array<int, 3>> apply_flips(std::vector<std::array<int, 3>> tris,
                                            const std::vector<char>& flip, bool flip_all) {
  for (size_t f = 0; f < tris.size(); ++f)
    if ((flip[f] != 0) != flip_all) std::swap(tris[f][1], tris[f][2]);
  return tris;
}

double largest_side(const std::vector<Vec3>& points) {
  Box3 box;
  for (const Vec3& p : points) box.extend(p);
  return box.empty() ? 0.0 : box.extent().maxCoeff();
}

// Alpha for the wrap (unit frame): the default, or larger where the envelope of a large-area
// input (counted on both sides, as an open sheet is wrapped) would exceed max_wrap_faces.
double wrap_alpha_unit(const CleanSoup& soup, double side, const RepairOptions& options) {
  double area = 0;
  for (const auto& t : soup.triangles)
    area += 0.5 * (soup.points[t[1]] - soup.points[t[0]]).cross(soup.points[t[2]] - soup.points[t[0]]).norm();
  const double two_sided_unit = 2.0 * area / (side * side);
  const double needed = std::sqrt(1.3 * two_sided_unit / options.max_wrap_faces);
  return std::max(options.alpha_unit, needed);
}

}  // namespace

std::vector<std::string> SurfaceCheck::problems() const {
  std::vector<std::string> out;
  auto add = [&](int n, const std::string& what) {
    if (n > 0) out.push_back(what + " (" + std::to_string(n) + ")");
  };
  add(boundary_edges, "open: boundary edges");
  add(nonmanifold_edges, "non-manifold edges");
  add(nonmanifold_vertices, "non-manifold vertices");
  if (components > 1) out.push_back("several parts (" + std::to_string(components) + ")");
  if (!orientable) out.push_back("not orientable");
  if (self_intersecting) out.push_back("self-intersecting");
  return out;
}

SurfaceCheck check_surface(const CleanSoup& soup) {
  SurfaceCheck check;
  const EdgeMap edges = build_edge_map(soup);
  const int nf = static_cast<int>(soup.triangles.size());
  UnionFind parts(nf);
  for (const auto& [edge, uses] : edges) {
    if (uses.size() == 1) ++check.boundary_edges;
    if (uses.size() > 2) ++check.nonmanifold_edges;
    if (uses.size() == 2 && uses[0].forward == uses[1].forward) ++check.misoriented_edges;
    for (size_t i = 1; i < uses.size(); ++i) parts.unite(uses[0].face, uses[i].face);
  }
  check.components = nf > 0 ? parts.sets() : 0;
  check.nonmanifold_vertices = count_nonmanifold_vertices(soup, edges);
  if (check.nonmanifold_edges == 0) {
    const auto flip = consistent_orientation(soup, edges);
    check.orientable = flip.has_value();
    if (flip && check.closed_manifold() && check.components == 1) {
      const TriMesh oriented = mesh_from_triangles(soup.points, apply_flips(soup.triangles, *flip, false));
      check.signed_volume = mass_properties(oriented).volume;
      check.self_intersecting = cgal::does_self_intersect(oriented);
    }
  }
  return check;
}

RepairResult repair_surface(const RawMesh& raw, const RepairOptions& options) {
  RepairResult result;
  result.soup = clean_soup(raw);
  const CleanSoup& soup = result.soup;
  if (soup.triangles.empty())
    throw InputError(raw.source.empty() ? "input" : raw.source, 0,
                     "no usable faces (every face repeats a vertex)");
  const double side = largest_side(soup.points);
  if (!(side > 0)) throw InputError(raw.source.empty() ? "input" : raw.source, 0, "all vertices lie at one point");

  result.check = check_surface(soup);
  const bool forced = options.forced_alpha_unit.has_value();
  if (result.check.usable() && !forced) {
    const EdgeMap edges = build_edge_map(soup);
    const std::vector<char> flip = *consistent_orientation(soup, edges);
    const bool inward = result.check.signed_volume < 0;
    const bool any_flip = inward || std::any_of(flip.begin(), flip.end(), [](char c) { return c; });
    result.mesh = mesh_from_triangles(soup.points, apply_flips(soup.triangles, flip, inward));
    result.repair = any_flip ? "reoriented" : "none";
    if (any_flip) result.reasons.push_back(inward ? "faces pointed inwards" : "inconsistent face orientation");
    return result;
  }
  result.reasons = forced ? std::vector<std::string>{"--envelope given"} : result.check.problems();
  result.alpha = (forced ? *options.forced_alpha_unit : wrap_alpha_unit(soup, side, options)) * side;
  result.offset = options.offset_unit * side;
  if (forced) result.offset = std::min(result.offset, 0.5 * result.alpha);
  result.mesh = cgal::alpha_wrap(soup.points, soup.triangles, result.alpha, result.offset);
  result.repair = "wrapped";
  if (result.mesh.num_faces() == 0) throw NoNetError("the alpha wrap of the input is empty");
  return result;
}

}  // namespace ropenet
