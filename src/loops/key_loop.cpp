// One key loop and the geometry that makes loops (key_loop.h).
#include "ropenet/loops/key_loop.h"

#include <algorithm>
#include <cmath>

#include "ropenet/core/face_regions.h"

namespace ropenet {

const char* loop_source_name(LoopSource source) {
  switch (source) {
    case LoopSource::kSdf: return "sdf";
    case LoopSource::kFallback: return "fallback";
    case LoopSource::kReinforcement: return "reinforcement";
  }
  return "sdf";
}

KeyLoop make_key_loop(const TriMesh& mesh, const MeshAdjacency& adj, SurfaceCurve curve,
                      LoopSource source) {
  KeyLoop loop;
  loop.source = source;
  loop.length = curve.length();
  for (int s = 0; s < curve.num_segments(); ++s) {
    const int f = curve.faces[s];
    const Vec3 p = curve.points[s], t = curve.points[s + 1] - p;
    const Vec3 left = face_normal(mesh, f).cross(t);
    const double tol = 1e-9 * t.norm() * std::max(t.norm(), 1e-300);
    auto side = [&](int corner) {
      const double d = (mesh.corner(f, corner) - p).dot(left);
      return d > tol ? 1 : (d < -tol ? -1 : 0);
    };
    for (int k = 0; k < 3; ++k) {
      const int a = side(k), b = side((k + 1) % 3), across = adj.face_across(f, k);
      if (across < 0) continue;
      if (a == 0 && b == 0) {  // the segment runs along this edge: f is on its left
        loop.left_faces.push_back(f);
        loop.right_faces.push_back(across);
      } else if (a >= 0 && b >= 0 && a + b > 0) {
        loop.left_faces.push_back(across);
      } else if (a <= 0 && b <= 0 && a + b < 0) {
        loop.right_faces.push_back(across);
      }
    }
  }
  for (auto* faces : {&loop.left_faces, &loop.right_faces}) {
    std::sort(faces->begin(), faces->end());
    faces->erase(std::unique(faces->begin(), faces->end()), faces->end());
  }
  loop.curve = std::move(curve);
  return loop;
}

std::vector<SurfaceCurve> plane_sections(const TriMesh& mesh, const MeshAdjacency& adj,
                                         const Vec3& normal, double offset) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  // Signed heights; a vertex exactly on the plane would make the section touch a corner, so
  // the plane is nudged (deterministically) until none is.
  std::vector<double> d(nv);
  const double scale = bounding_box(mesh).diagonal();
  for (int attempt = 0; attempt < 20; ++attempt) {
    bool touching = false;
    for (int v = 0; v < nv; ++v) {
      d[v] = normal.dot(mesh.vertex(v)) - offset;
      if (std::abs(d[v]) < 1e-12 * scale) touching = true;
    }
    if (!touching) break;
    offset += 1e-9 * scale * (attempt + 1);
  }
  auto crossed = [&](int f, int k) {
    return (d[mesh.F(f, k)] > 0) != (d[mesh.F(f, (k + 1) % 3)] > 0);
  };
  auto point_on = [&](int f, int k) {
    const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
    const double t = d[a] / (d[a] - d[b]);
    return Vec3(mesh.vertex(a) + t * (mesh.vertex(b) - mesh.vertex(a)));
  };
  std::vector<char> visited(nf, 0);
  std::vector<SurfaceCurve> sections;
  for (int start = 0; start < nf; ++start) {
    if (visited[start]) continue;
    int edges[2], count = 0;
    for (int k = 0; k < 3; ++k)
      if (crossed(start, k)) edges[count++] = k;
    if (count != 2) continue;
    // Leave through the edge that keeps the positive side on the left.
    int f = start, exit = edges[1];
    {
      const Vec3 p = point_on(f, edges[0]), q = point_on(f, edges[1]);
      int positive = 0;
      for (int k = 0; k < 3; ++k)
        if (d[mesh.F(f, k)] > 0) positive = k;
      if (face_normal(mesh, f).cross(q - p).dot(mesh.corner(f, positive) - p) < 0) exit = edges[0];
    }
    SurfaceCurve curve;
    curve.closed = true;
    int entry = exit == edges[1] ? edges[0] : edges[1];
    curve.points.push_back(point_on(f, entry));
    while (!visited[f]) {
      visited[f] = 1;
      curve.points.push_back(point_on(f, exit));
      curve.faces.push_back(f);
      const int h = adj.opposite(3 * f + exit);
      if (h < 0) break;
      f = h / 3;
      entry = h % 3;
      exit = -1;
      for (int k = 0; k < 3; ++k)
        if (k != entry && crossed(f, k)) exit = k;
      if (exit < 0) break;
    }
    if (f == start && curve.num_segments() >= 3) {
      curve.points.back() = curve.points.front();  // exactly closed
      sections.push_back(std::move(curve));
    }
  }
  return sections;
}

int pieces_after_cutting(const TriMesh& mesh, const std::vector<const SurfaceCurve*>& curves) {
  const MeshAdjacency adj(mesh);
  return face_regions(mesh, adj, cut_edges(mesh, curves)).count;
}

}  // namespace ropenet
