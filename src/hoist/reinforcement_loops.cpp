// Reinforcement loops (paper §5.2, Fig. 19): least-c_α closed loops along the cross field.
//
// The search runs on the mesh's edges lifted to the field's four directions: a state is a
// vertex and the field direction the loop is heading along there (d, n×d, −d, −n×d). From a
// state the loop may step along any edge that goes forward (positive along the heading), at
// the cost |e|·sqrt(cos²θ + α² sin²θ) (Campen et al. 2012, the measure the paper minimises),
// and arrives heading along the field direction at the far vertex closest to the one it had
// (the field's own matching across the edge). Because every step goes forward, the cheapest
// way back to the starting state is a loop that runs once round along the field — it cannot
// fold back, so it is never trivial — and Dijkstra's algorithm finds it exactly.
#include "ropenet/hoist/reinforcement_loops.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>
#include <optional>
#include <set>


namespace ropenet {
namespace {

// The field at a vertex: its tangent plane and the four directions, read from the incident
// face of least index (deterministic), projected into the vertex's plane.
struct VertexField {
  Vec3 normal = Vec3::UnitZ();
  std::array<Vec3, 4> direction;
};

std::vector<VertexField> vertex_fields(const TriMesh& mesh, const MeshAdjacency& adj, const CrossField& field) {
  std::vector<VertexField> out(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const std::vector<int>& faces = adj.vertex_faces(v);
    if (faces.empty()) continue;
    Vec3 n = Vec3::Zero();
    for (int f : faces) n += face_normal_scaled(mesh, f);
    if (n.norm() == 0) continue;
    n.normalize();
    const int f0 = *std::min_element(faces.begin(), faces.end());
    Vec3 d = field.direction[f0] - field.direction[f0].dot(n) * n;
    if (d.norm() < 1e-12) continue;
    d.normalize();
    const Vec3 e = n.cross(d);
    out[v] = {n, {d, e, -d, -e}};
  }
  return out;
}

// Neighbours of every vertex (sorted, for a deterministic order).
std::vector<std::vector<int>> vertex_neighbours(const TriMesh& mesh, const MeshAdjacency& adj) {
  std::vector<std::vector<int>> nb(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    std::set<int> s;
    for (int f : adj.vertex_faces(v))
      for (int k = 0; k < 3; ++k)
        if (mesh.F(f, k) != v) s.insert(mesh.F(f, k));
    nb[v].assign(s.begin(), s.end());
  }
  return nb;
}

// The face on the left of the directed edge v → w (the one whose boundary runs v → w).
int left_face(const TriMesh& mesh, const MeshAdjacency& adj, int v, int w) {
  for (int f : adj.vertex_faces(v))
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) == v && mesh.F(f, (k + 1) % 3) == w) return f;
  return -1;
}

double alpha_cost(const Vec3& step, const Vec3& heading, double alpha) {
  const double len = step.norm();
  if (len == 0) return 0;
  const double c = std::clamp(step.dot(heading) / len, -1.0, 1.0);
  return len * std::sqrt(c * c + alpha * alpha * (1 - c * c));
}

class LoopSearch {
 public:
  LoopSearch(const TriMesh& mesh, const MeshAdjacency& adj, const CrossField& field, const ReinforcementOptions& opt)
      : mesh_(mesh), adj_(adj), opt_(opt), fields_(vertex_fields(mesh, adj, field)), neighbours_(vertex_neighbours(mesh, adj)) {}

  // Loops keep off the field's singularities and their neighbours: there the field turns by
  // a quarter, and a loop could turn with it (from a ring into a meridian) at no cost.
  void avoid_singularities(const CrossField& field) {
    avoid_.assign(mesh_.num_vertices(), false);
    for (const Singularity& s : field.singularities) {
      if (s.vertex < 0) continue;
      avoid_[s.vertex] = true;
      for (int w : neighbours_[s.vertex]) avoid_[w] = true;
    }
  }

  // The vertex nearest p that a loop may pass (no loop could close at an avoided one: every
  // step into it is refused).
  int nearest_vertex(const Vec3& p) const {
    int best = -1;
    for (int v = 0; v < mesh_.num_vertices(); ++v)
      if (!avoided(v) && (best < 0 || (mesh_.vertex(v) - p).squaredNorm() < (mesh_.vertex(best) - p).squaredNorm()))
        best = v;
    return std::max(best, 0);
  }

  // The vertices of the least-c_α loop from vertex v heading along direction k, or empty.
  std::vector<int> loop_from(int v, int k) const {
    const int source = 4 * v + k;
    const double limit = opt_.max_length * opt_.alpha;
    std::vector<double> dist(4 * mesh_.num_vertices(), INFINITY);
    std::vector<int> pred(dist.size(), -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    dist[source] = 0;
    queue.push({0, source});
    double best = INFINITY;
    int closing = -1;  // the state whose step back to the source closes the best loop
    while (!queue.empty()) {
      const auto [d, u] = queue.top();
      queue.pop();
      if (d > dist[u]) continue;
      if (d >= best || d > limit) break;
      const int uv = u / 4;
      const Vec3& heading = fields_[uv].direction[u % 4];
      const Vec3& n = fields_[uv].normal;
      for (int w : neighbours_[uv]) {
        if (!avoid_.empty() && avoid_[w]) continue;
        Vec3 step = mesh_.vertex(w) - mesh_.vertex(uv);
        const Vec3 along = step - step.dot(n) * n;
        if (along.dot(heading) <= 0) continue;  // forward only
        const double cost = d + alpha_cost(along, heading, opt_.alpha);
        const int to = 4 * w + arriving_direction(w, heading);
        if (to == source) {
          if (cost < best) best = cost, closing = u;
          continue;
        }
        if (cost < dist[to]) {
          dist[to] = cost;
          pred[to] = u;
          queue.push({cost, to});
        }
      }
    }
    std::vector<int> vertices;
    if (closing < 0) return vertices;
    for (int s = closing; s != -1; s = pred[s]) vertices.push_back(s / 4);
    std::reverse(vertices.begin(), vertices.end());  // source first
    return vertices;
  }

  SurfaceCurve curve_of(const std::vector<int>& vertices) const {
    SurfaceCurve c;
    c.closed = true;
    for (size_t i = 0; i < vertices.size(); ++i) {
      const int v = vertices[i], w = vertices[(i + 1) % vertices.size()];
      c.points.push_back(mesh_.vertex(v));
      c.faces.push_back(left_face(mesh_, adj_, v, w));
    }
    c.points.push_back(mesh_.vertex(vertices.front()));
    return c;
  }

 private:
  // The field direction at w closest to the heading carried over the edge.
  int arriving_direction(int w, const Vec3& heading) const {
    int best = 0;
    for (int j = 1; j < 4; ++j)
      if (fields_[w].direction[j].dot(heading) > fields_[w].direction[best].dot(heading)) best = j;
    return best;
  }

  const TriMesh& mesh_;
  const MeshAdjacency& adj_;
  const ReinforcementOptions& opt_;
  const std::vector<VertexField> fields_;
  const std::vector<std::vector<int>> neighbours_;
  std::vector<bool> avoid_;

  bool avoided(int v) const { return !avoid_.empty() && avoid_[v]; }
};

// The share of the curve's length that lies within `distance` of one of the loops.
double share_along(const SurfaceCurve& curve, const std::vector<KeyLoop>& loops, double distance) {
  double near = 0;
  for (int s = 0; s < curve.num_segments(); ++s) {
    const Vec3 mid = 0.5 * (curve.points[s] + curve.points[s + 1]);
    bool close = false;
    for (const KeyLoop& l : loops)
      for (size_t i = 1; i < l.curve.points.size() && !close; ++i)
        close = segment_approach(mid, mid, l.curve.points[i - 1], l.curve.points[i]).distance < distance;
    if (close) near += (curve.points[s + 1] - curve.points[s]).norm();
  }
  return near / std::max(curve.length(), 1e-300);
}

bool has_repeated_vertex(std::vector<int> vertices) {
  std::sort(vertices.begin(), vertices.end());
  return std::adjacent_find(vertices.begin(), vertices.end()) != vertices.end();
}

}  // namespace

double loop_alignment_cost(const TriMesh& mesh, const CrossField& field, const SurfaceCurve& curve, double alpha) {
  double cost = 0;
  for (int s = 0; s < curve.num_segments(); ++s) {
    const Vec3 t = curve.points[s + 1] - curve.points[s];
    cost += alpha_cost(t, field.closest_direction(curve.faces[s], t), alpha);
  }
  return cost;
}

ReinforcementLoops reinforcement_loops(const TriMesh& mesh, const CrossField& field,
                                       const std::vector<KeyLoop>& existing, const std::vector<Vec3>& through,
                                       const ReinforcementOptions& options) {
  ReinforcementLoops result;
  const MeshAdjacency adj(mesh);
  LoopSearch search(mesh, adj, field, options);
  search.avoid_singularities(field);

  std::vector<KeyLoop> candidates;
  for (size_t i = 0; i < through.size(); ++i) {
    const int v = search.nearest_vertex(through[i]);
    std::string why;
    std::optional<SurfaceCurve> best;
    double best_cost = INFINITY;
    // Directions 0 and 1 are the field's two lines; 2 and 3 only run them the other way.
    for (int k = 0; k < 2; ++k) {
      const std::vector<int> vertices = search.loop_from(v, k);
      const std::string line = "line " + std::to_string(k) + ": ";
      if (vertices.size() < 3) {
        why += line + "no loop within the search; ";
        continue;
      }
      if (has_repeated_vertex(vertices)) {
        why += line + "crosses itself; ";
        continue;
      }
      const SurfaceCurve curve = search.curve_of(vertices);
      if (curve.length() < options.min_length) {
        why += line + "too short (" + std::to_string(curve.length()).substr(0, 5) + "); ";
        continue;
      }
      if (share_along(curve, existing, options.along_distance) > options.max_shared) {
        why += line + "runs along a key loop; ";
        continue;
      }
      const double cost = loop_alignment_cost(mesh, field, curve, options.alpha);
      if (cost < best_cost) best_cost = cost, best = curve;
    }
    // The two lines' loops meet at the point: of the two, the better aligned (least c_α).
    if (best) candidates.push_back(make_key_loop(mesh, adj, *best, LoopSource::kReinforcement));
    if (!why.empty()) result.notes.push_back("reinforcement, point " + std::to_string(i) + ": " + why.substr(0, why.size() - 2));
  }
  // Of loops that cross (or repeat) each other, the shorter (paper §5.2).
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const KeyLoop& a, const KeyLoop& b) { return a.length < b.length; });
  for (KeyLoop& c : candidates) {
    bool crosses = false;
    for (const KeyLoop& kept : result.loops)
      if (!curve_crossings(mesh, adj, c.curve, kept.curve).empty()) crosses = true;
    if (!crosses) result.loops.push_back(std::move(c));
  }
  result.notes.push_back("reinforcement: " + std::to_string(result.loops.size()) + " loop(s) from " +
                         std::to_string(through.size()) + " point(s)");
  return result;
}

}  // namespace ropenet
