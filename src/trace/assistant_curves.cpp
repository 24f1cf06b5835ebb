// Field-guided tracing of assistant curves (paper §4.2, after Pietroni et al. 2016): an exact
// walk over the faces in barycentric coordinates. In a face the curve runs straight along the
// cross direction closest to its heading; through an edge its heading is unfolded into the
// next face; through a vertex it leaves along the straightest continuation (half the total
// angle around the vertex, Polthier & Schmies 1998), then takes the closest cross direction
// of the face it enters. A curve moving along an edge is a run of vertex-to-vertex steps.
#include "ropenet/trace/assistant_curves.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "ropenet/core/parallel.h"
#include "ropenet/core/surface_point.h"

namespace ropenet {
namespace {

constexpr double kZero = 1e-12;  // barycentric coordinates this small are on the boundary

// Barycentric change along a direction (the linear part of barycentric()).
Vec3 bary_direction(const TriMesh& mesh, int f, const Vec3& d) {
  const Vec3 a = mesh.corner(f, 0), v0 = mesh.corner(f, 1) - a, v1 = mesh.corner(f, 2) - a;
  const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1);
  const double d20 = d.dot(v0), d21 = d.dot(v1);
  const double den = d00 * d11 - d01 * d01;
  const double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
  return Vec3(-v - w, v, w);
}

Vec3 point_of(const TriMesh& mesh, int f, const Vec3& b) {
  return b[0] * mesh.corner(f, 0) + b[1] * mesh.corner(f, 1) + b[2] * mesh.corner(f, 2);
}

Vec3 clean_bary(Vec3 b) {
  for (int k = 0; k < 3; ++k)
    if (b[k] < kZero) b[k] = 0;
  return b / b.sum();
}

class Walker {
 public:
  Walker(const TriMesh& mesh, const std::vector<KeyLoop>& loops, const CrossField& field,
         const TraceOptions& options)
      : mesh_(mesh), adj_(mesh), loops_(loops), field_(field), opt_(options),
        index_(mesh, adj_, curves_of(loops)), singular_(mesh.num_vertices(), 0) {
    for (const KeyLoop& l : loops) arcs_.push_back(arc_lengths(l.curve));
    for (const Singularity& s : field.singularities) singular_[s.vertex] = 1;
    radius_ = options.singularity_radius * mean_edge_length(mesh);
    scale_ = bounding_box(mesh).diagonal();
  }

  const MeshAdjacency& adjacency() const { return adj_; }
  const std::vector<double>& arc(int loop) const { return arcs_[loop]; }

  Streamline trace(int face, const Vec3& point, const Vec3& direction, int ignore_loop) const;

 private:
  static std::vector<const SurfaceCurve*> curves_of(const std::vector<KeyLoop>& loops) {
    std::vector<const SurfaceCurve*> out;
    for (const KeyLoop& l : loops) out.push_back(&l.curve);
    return out;
  }

  struct Exit {
    double t = INFINITY;
    Vec3 bary;
    int zeros = 0;   // 1: through an edge, 2: through a vertex
    int corner = -1; // edge: the corner opposite the edge; vertex: the corner reached
  };
  Exit exit_face(int f, const Vec3& bary, const Vec3& d) const;

  // Earliest crossing of [p, q] (in face f) with a key loop at parameter > s_min.
  bool loop_hit(int f, const Vec3& p, const Vec3& q, double s_min, double& s, LoopContact& hit) const;
  bool near_singularity(int f, const Vec3& p, const Vec3& q) const;

  // The cross direction of face g closest to `heading` that moves off edge-corner `from`.
  Vec3 enter_direction(int g, const Vec3& heading, int opposite_corner) const;
  // Through corner c of face f along d: the next face and direction; false if stuck.
  bool through_vertex(int f, int c, const Vec3& d, int& g, int& corner, Vec3& dir) const;

  const TriMesh& mesh_;
  MeshAdjacency adj_;
  const std::vector<KeyLoop>& loops_;
  const CrossField& field_;
  const TraceOptions& opt_;
  CurveFaceIndex index_;
  std::vector<char> singular_;
  std::vector<std::vector<double>> arcs_;
  double radius_ = 0, scale_ = 1;
};

Walker::Exit Walker::exit_face(int f, const Vec3& bary, const Vec3& d) const {
  const Vec3 delta = bary_direction(mesh_, f, d);
  Exit ex;
  for (int k = 0; k < 3; ++k)
    if (delta[k] < -1e-14) ex.t = std::min(ex.t, bary[k] / -delta[k]);
  if (!std::isfinite(ex.t)) return ex;
  ex.bary = bary + ex.t * delta;
  for (int k = 0; k < 3; ++k)
    if (ex.bary[k] <= 1e-10) {
      ex.bary[k] = 0;
      ++ex.zeros;
    }
  ex.bary = clean_bary(ex.bary);
  for (int k = 0; k < 3; ++k) {
    if (ex.zeros == 1 && ex.bary[k] == 0) ex.corner = k;
    if (ex.zeros == 2 && ex.bary[k] > 0) ex.corner = k;
  }
  return ex;
}

bool Walker::loop_hit(int f, const Vec3& p, const Vec3& q, double s_min, double& s,
                      LoopContact& hit) const {
  bool found = false;
  s = INFINITY;
  const double tol = 1e-10 * scale_;
  for (const auto& e : index_.in_face(f)) {
    const SurfaceCurve& c = loops_[e.curve].curve;
    const Vec3 a = c.points[e.segment], b = c.points[e.segment + 1];
    const SegmentApproach ap = segment_approach(p, q, a, b);
    if (ap.distance > tol || ap.s <= s_min || ap.s >= s) continue;
    s = ap.s;
    found = true;
    const Vec3 heading = q - p;
    const Vec3 left = face_normal(mesh_, f).cross(b - a);
    const double len = arcs_[e.curve][e.segment + 1] - arcs_[e.curve][e.segment];
    // Moving towards the loop's right means coming from its left.
    hit = {e.curve, heading.dot(left) < 0 ? +1 : -1, arcs_[e.curve][e.segment] + ap.t * len,
           e.segment, ap.t};
  }
  return found;
}

bool Walker::near_singularity(int f, const Vec3& p, const Vec3& q) const {
  for (int k = 0; k < 3; ++k) {
    const int v = mesh_.F(f, k);
    if (singular_[v] && squared_distance_to_segment(mesh_.vertex(v), p, q) < radius_ * radius_) return true;
  }
  return false;
}

Vec3 Walker::enter_direction(int g, const Vec3& heading, int opposite_corner) const {
  const Vec3 d = field_.direction[g], e = field_.normal[g].cross(d);
  std::array<Vec3, 4> options = {d, e, Vec3(-d), Vec3(-e)};
  std::sort(options.begin(), options.end(),
            [&](const Vec3& x, const Vec3& y) { return x.dot(heading) > y.dot(heading); });
  for (const Vec3& o : options)
    if (bary_direction(mesh_, g, o)[opposite_corner] > 1e-12 && o.dot(heading) > 0) return o;
  return heading;  // the field runs along the edge here: keep going straight
}

bool Walker::through_vertex(int f, int c, const Vec3& d, int& g, int& corner, Vec3& dir) const {
  // The faces around the vertex counter-clockwise from f, each with its first edge direction
  // (vertex → next corner), its corner angle and normal.
  struct Wedge {
    int face, corner;
    Vec3 first, normal;
    double angle, start;
  };
  std::vector<Wedge> ring;
  const int v = mesh_.F(f, c);
  int h = 3 * f + c;
  double total = 0;
  for (int guard = 0; guard < 64; ++guard) {
    const int face = h / 3, k = h % 3;
    const Vec3 a = mesh_.vertex(v);
    const Vec3 u = (mesh_.corner(face, (k + 1) % 3) - a).normalized();
    const Vec3 w = (mesh_.corner(face, (k + 2) % 3) - a).normalized();
    const double angle = std::acos(std::clamp(u.dot(w), -1.0, 1.0));
    ring.push_back({face, k, u, face_normal(mesh_, face), angle, total});
    total += angle;
    const int o = adj_.opposite(MeshAdjacency::prev(h));
    if (o < 0) return false;
    h = o;
    if (h / 3 == f) break;
  }
  auto angle_in = [](const Wedge& w, const Vec3& x) {
    return std::atan2(w.normal.dot(w.first.cross(x)), w.first.dot(x));
  };
  auto direction_at = [&](double phi, int& i) {
    phi = std::fmod(phi, total);
    if (phi < 0) phi += total;
    i = 0;
    while (i + 1 < static_cast<int>(ring.size()) && phi >= ring[i + 1].start) ++i;
    const Wedge& w = ring[i];
    const double local = phi - w.start;
    return Vec3(std::cos(local) * w.first + std::sin(local) * w.normal.cross(w.first));
  };
  // Straightest continuation: half the total angle from where the curve came from.
  const double back = std::clamp(angle_in(ring[0], -d), 0.0, ring[0].angle);
  int i = 0;
  Vec3 heading = direction_at(back + 0.5 * total, i);
  for (int attempt = 0; attempt < 4; ++attempt) {
    const Wedge& w = ring[i];
    const Vec3 cand = field_.closest_direction(w.face, heading);
    const double local = angle_in(w, cand);
    if (local >= -1e-12 && local <= w.angle + 1e-12) {
      g = w.face;
      corner = w.corner;
      dir = cand;
      return true;
    }
    heading = direction_at(w.start + local, i);  // the wedge that direction points into
  }
  return false;
}

Streamline Walker::trace(int face, const Vec3& point, const Vec3& direction, int ignore_loop) const {
  Streamline out;
  SurfaceCurve& curve = out.curve;
  curve.points.push_back(point);
  int f = face;
  Vec3 bary = clean_bary(barycentric(mesh_, f, point));
  const Vec3 n0 = field_.normal[f];
  Vec3 d = (direction - direction.dot(n0) * n0).normalized();
  std::unordered_map<int, std::vector<int>> own;  // face → this curve's segments in it
  double length = 0;
  for (int step = 0; step < opt_.max_faces; ++step) {
    const Exit ex = exit_face(f, bary, d);
    if (!std::isfinite(ex.t) || ex.corner < 0) {
      out.outcome = "stuck";
      return out;
    }
    const Vec3 p = curve.points.back(), q = point_of(mesh_, f, ex.bary);
    if ((q - p).norm() > 1e-15 * scale_) {
      double s = 0;
      LoopContact hit;
      // At the very start the curve sits on its own loop: that touch does not count.
      const double s_min = step == 0 ? 1e-9 : -1.0;
      if (loop_hit(f, p, q, s_min, s, hit) && !(step == 0 && hit.loop == ignore_loop && s < 1e-6)) {
        curve.points.push_back(p + s * (q - p));
        curve.faces.push_back(f);
        out.hit = hit;
        out.outcome = "loop";
        return out;
      }
      if (near_singularity(f, p, q)) {
        out.outcome = "singularity";
        return out;
      }
      const int previous = curve.num_segments() - 1;
      for (int seg : own[f]) {
        if (seg == previous) continue;
        if (segment_approach(curve.points[seg], curve.points[seg + 1], p, q).distance < 1e-10 * scale_) {
          out.outcome = "self_crossing";
          return out;
        }
      }
      own[f].push_back(curve.num_segments());
      curve.points.push_back(q);
      curve.faces.push_back(f);
      length += (q - p).norm();
      if (length > opt_.max_length) {
        out.outcome = "too_long";
        return out;
      }
    }
    if (ex.zeros == 1) {
      // Through the edge opposite ex.corner: half-edge (corner+1)%3 of f.
      const int he = (ex.corner + 1) % 3;
      const int o = adj_.opposite(3 * f + he);
      if (o < 0) {
        out.outcome = "stuck";
        return out;
      }
      const int g = o / 3, gk = o % 3;  // in g the edge runs F(g,gk) → F(g,gk+1) = b → a
      const Vec3 a = mesh_.corner(f, he), b = mesh_.corner(f, (he + 1) % 3);
      const Vec3 along = (b - a).normalized();
      const double x = d.dot(along), y = d.dot(field_.normal[f].cross(along));
      const Vec3 heading = x * along + y * field_.normal[g].cross(along);
      Vec3 nb = Vec3::Zero();
      nb[gk] = ex.bary[(he + 1) % 3];   // b
      nb[(gk + 1) % 3] = ex.bary[he];   // a
      const int opposite = (gk + 2) % 3;
      f = g;
      bary = clean_bary(nb);
      d = enter_direction(g, heading.normalized(), opposite);
    } else {
      int g = -1, corner = -1;
      Vec3 dir;
      if (!through_vertex(f, ex.corner, d, g, corner, dir)) {
        out.outcome = "stuck";
        return out;
      }
      f = g;
      bary = Vec3::Zero();
      bary[corner] = 1;
      d = dir;
    }
  }
  out.outcome = "too_long";
  return out;
}

// Seeds every `spacing` along a loop, away from segment ends so no seed sits on a vertex.
std::vector<double> seed_arcs(double length, double spacing) {
  const int n = std::max(4, static_cast<int>(std::floor(length / spacing)));
  std::vector<double> arcs(n);
  for (int i = 0; i < n; ++i) arcs[i] = (i + 0.5) * length / n;
  return arcs;
}

}  // namespace

Streamline trace_streamline(const TriMesh& mesh, const std::vector<KeyLoop>& loops,
                            const CrossField& field, int face, const Vec3& point,
                            const Vec3& direction, int ignore_loop, const TraceOptions& options) {
  const Walker walker(mesh, loops, field, options);
  return walker.trace(face, point, direction, ignore_loop);
}

TraceResult trace_assistant_curves(const TriMesh& mesh, const std::vector<KeyLoop>& loops,
                                   const CrossField& field, const TraceOptions& options) {
  const Walker walker(mesh, loops, field, options);
  const double edge = mean_edge_length(mesh);
  // The paper spaces seeds by the mean edge length; half that gives the program more curves to
  // pair at ports (chains through loops), which thin parts with few survivors need.
  const double spacing = options.seed_spacing > 0 ? options.seed_spacing : 0.5 * edge;
  TraceResult result;

  struct Seed {
    int loop, index, segment;
    double arc, param;
    Vec3 point, tangent;
  };
  std::vector<Seed> seeds;
  for (int l = 0; l < static_cast<int>(loops.size()); ++l) {
    const SurfaceCurve& c = loops[l].curve;
    const std::vector<double>& arc = walker.arc(l);
    const std::vector<Vec3> tangents = smoothed_tangents(c, 2.5 * edge);
    result.seed_arcs.push_back(seed_arcs(arc.back(), spacing));
    for (int i = 0; i < static_cast<int>(result.seed_arcs[l].size()); ++i) {
      const double s = result.seed_arcs[l][i];
      auto [seg, t] = segment_at_arc(c, arc, s);
      t = std::clamp(t, 1e-6, 1 - 1e-6);
      seeds.push_back({l, i, seg, s, t, c.points[seg] + t * (c.points[seg + 1] - c.points[seg]),
                       tangents[seg].normalized()});
    }
  }
  result.stats.seeds = static_cast<int>(seeds.size());

  // Two curves per seed; each slot filled by one thread, so the order is fixed.
  std::vector<std::array<Streamline, 2>> traced(seeds.size());
  parallel_for(static_cast<int>(seeds.size()), options.threads, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const Seed& s = seeds[i];
      const SurfaceCurve& c = loops[s.loop].curve;
      const int f = c.faces[s.segment];
      // A segment along a mesh edge has its right side in the face across that edge.
      int right_face = f;
      for (int k = 0; k < 3; ++k) {
        const Vec3 a = mesh.corner(f, k), b = mesh.corner(f, (k + 1) % 3);
        if (std::sqrt(squared_distance_to_segment(c.points[s.segment], a, b)) < 1e-12 &&
            std::sqrt(squared_distance_to_segment(c.points[s.segment + 1], a, b)) < 1e-12)
          right_face = walker.adjacency().face_across(f, k);
      }
      for (int side = 0; side < 2; ++side) {
        const int start = side == 0 ? f : right_face;
        const Vec3 left = field.normal[start].cross(s.tangent);
        traced[i][side] = walker.trace(start, s.point, side == 0 ? left : Vec3(-left), s.loop);
      }
    }
  });

  for (size_t i = 0; i < seeds.size(); ++i)
    for (int side = 0; side < 2; ++side) {
      Streamline& sl = traced[i][side];
      ++result.stats.traced;
      if (sl.outcome == "loop" && sl.curve.length() > 1e-9) {
        AssistantCurve ac;
        ac.length = sl.curve.length();
        ac.curve = std::move(sl.curve);
        ac.from = {seeds[i].loop, side == 0 ? +1 : -1, seeds[i].arc, seeds[i].segment, seeds[i].param};
        ac.to = sl.hit;
        ac.seed = seeds[i].index;
        result.curves.push_back(std::move(ac));
        ++result.stats.kept;
      } else if (sl.outcome == "self_crossing") {
        ++result.stats.self_crossing;
      } else if (sl.outcome == "singularity") {
        ++result.stats.singularity;
      } else if (sl.outcome == "stuck" || sl.outcome == "loop") {
        ++result.stats.stuck;
      } else {
        ++result.stats.no_loop;
      }
    }
  return result;
}

}  // namespace ropenet
