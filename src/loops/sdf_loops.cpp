// Key loops from the boundaries of the SDF segmentation (paper §4.1).
#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "loops/detail/loop_builders.h"
#include "ropenet/core/face_regions.h"
#include "ropenet/core/union_find.h"

namespace ropenet::loops_detail {
namespace {

int tail(const TriMesh& mesh, int h) { return mesh.F(h / 3, h % 3); }
int head(const TriMesh& mesh, int h) { return mesh.F(h / 3, (h % 3 + 1) % 3); }

// A cycle of half-edges that passes a vertex twice is split there into two cycles (a segment
// touching itself, or three or more segments meeting), until every cycle is simple.
std::vector<std::vector<int>> split_at_repeated_vertices(const TriMesh& mesh,
                                                         std::vector<int> cycle) {
  std::vector<std::vector<int>> done;
  std::vector<std::vector<int>> todo = {std::move(cycle)};
  while (!todo.empty()) {
    std::vector<int> c = std::move(todo.back());
    todo.pop_back();
    std::unordered_map<int, int> first_at;  // vertex -> index of the half-edge leaving it
    bool split = false;
    for (int i = 0; i < static_cast<int>(c.size()) && !split; ++i) {
      const auto [it, fresh] = first_at.emplace(tail(mesh, c[i]), i);
      if (fresh) continue;
      // c[it->second .. i) is a closed sub-cycle; the rest is another.
      std::vector<int> inner(c.begin() + it->second, c.begin() + i);
      std::vector<int> outer(c.begin(), c.begin() + it->second);
      outer.insert(outer.end(), c.begin() + i, c.end());
      todo.push_back(std::move(inner));
      if (!outer.empty()) todo.push_back(std::move(outer));
      split = true;
    }
    if (!split) done.push_back(std::move(c));
  }
  return done;
}

SurfaceCurve curve_of_cycle(const TriMesh& mesh, const std::vector<int>& cycle) {
  SurfaceCurve curve;
  curve.closed = true;
  for (int h : cycle) {
    curve.points.push_back(mesh.vertex(tail(mesh, h)));
    curve.faces.push_back(h / 3);  // the segment's own face is on its left
  }
  curve.points.push_back(mesh.vertex(head(mesh, cycle.back())));
  return curve;
}

}  // namespace

std::vector<KeyLoop> sdf_boundary_loops(const TriMesh& mesh, const MeshAdjacency& adj,
                                        const Segmentation& segmentation, double min_length,
                                        int& cycles_found) {
  std::vector<std::vector<int>> cycles;
  for (int s = 0; s < segmentation.segment_count; ++s)
    for (auto& c : boundary_cycles(mesh, adj, segmentation.face_segment, s))
      for (auto& simple : split_at_repeated_vertices(mesh, std::move(c))) cycles.push_back(std::move(simple));
  cycles_found = static_cast<int>(cycles.size());

  // Cycles sharing an (undirected) edge form one group; the shortest of a group is kept.
  const int n = static_cast<int>(cycles.size()), nv = mesh.num_vertices();
  UnionFind groups(n);
  std::unordered_map<long long, int> owner;
  std::vector<double> length(n, 0);
  for (int i = 0; i < n; ++i)
    for (int h : cycles[i]) {
      length[i] += (mesh.vertex(head(mesh, h)) - mesh.vertex(tail(mesh, h))).norm();
      const auto [it, fresh] = owner.emplace(edge_key(tail(mesh, h), head(mesh, h), nv), i);
      if (!fresh) groups.unite(i, it->second);
    }
  std::map<int, int> best_of_group;  // ordered: the output order does not depend on hashing
  for (int i = 0; i < n; ++i) {
    const int g = groups.find(i);
    const auto it = best_of_group.find(g);
    if (it == best_of_group.end() || length[i] < length[it->second]) best_of_group[g] = i;
  }
  std::vector<int> kept;
  for (const auto& [g, i] : best_of_group)
    if (length[i] >= min_length) kept.push_back(i);
  std::sort(kept.begin(), kept.end());
  std::vector<KeyLoop> loops;
  for (int i : kept) loops.push_back(make_key_loop(mesh, adj, curve_of_cycle(mesh, cycles[i]), LoopSource::kSdf));
  return loops;
}

void drop_bump_loops(const TriMesh& mesh, const MeshAdjacency& adj, std::vector<KeyLoop>& loops,
                     int& dropped) {
  dropped = 0;
  const double total = surface_area(mesh);
  std::vector<KeyLoop> kept;
  for (KeyLoop& loop : loops) {
    const FaceRegions parts = face_regions(mesh, adj, cut_edges(mesh, {&loop.curve}));
    bool keep = parts.count != 2;  // around a handle (or a cut we cannot judge): keep
    if (!keep) {
      double area[2] = {0, 0};
      for (int f = 0; f < mesh.num_faces(); ++f) area[parts.label[f]] += face_area(mesh, f);
      const int small = area[0] <= area[1] ? 0 : 1;
      // How far the small piece stands out of the loop's mean plane.
      Vec3 centre = Vec3::Zero(), normal = Vec3::Zero();
      const auto& pts = loop.curve.points;
      for (size_t i = 0; i + 1 < pts.size(); ++i) centre += pts[i];
      centre /= double(pts.size() - 1);
      for (size_t i = 0; i + 1 < pts.size(); ++i) normal += (pts[i] - centre).cross(pts[i + 1] - centre);
      normal.normalize();
      double reach = 0;
      for (int f = 0; f < mesh.num_faces(); ++f)
        if (parts.label[f] == small)
          for (int k = 0; k < 3; ++k) reach = std::max(reach, std::abs((mesh.corner(f, k) - centre).dot(normal)));
      keep = area[small] >= 0.35 * total || reach >= 0.5 * loop.length / M_PI;
    }
    if (keep) kept.push_back(std::move(loop));
    else ++dropped;
  }
  loops = std::move(kept);
}

}  // namespace ropenet::loops_detail
