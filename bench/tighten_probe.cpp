// Diagnostic: runs the pipeline to selection, tightens, prints each knot's residual and state.
// `build/bench/tighten_probe MESH [max_rounds] [friction]`
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/shortest_rope.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/pipeline.h"

using namespace ropenet;

// The point of segment [a, b] nearest to segment [c, d] (sampled finely enough for a probe).
static Vec3 segment_closest_pair(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 u = b - a, v = d - c, w = a - c;
  const double A = u.dot(u), B = u.dot(v), C = v.dot(v), D = u.dot(w), E = v.dot(w), den = A * C - B * B;
  double s = den > 1e-18 ? std::clamp((B * E - C * D) / den, 0.0, 1.0) : 0.0;
  double t = C > 0 ? std::clamp((B * s + E) / C, 0.0, 1.0) : 0.0;
  s = A > 0 ? std::clamp((B * t - D) / A, 0.0, 1.0) : 0.0;
  return a + s * u;
}

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  RunOptions o;
  o.stop_after = Stage::kSelect;
  const RawMesh raw = load_input(argv[1]);
  RunResult r = run_pipeline(raw, argv[1], o);
  TightenOptions to;
  to.rope_radius = rope_clearance_unit(r.intake, o);
  if (argc > 2) to.max_rounds = std::atoi(argv[2]);
  if (argc > 3) to.friction = std::atof(argv[3]);
  if (argc > 4) to.tension_ratio = std::atof(argv[4]);
  TightenResult t = tighten_net(r.intake.surface, *r.net, to);
  const SurfaceDistance dist(r.intake.surface);
  const auto inc = incident_halfedges(t.graph);
  std::printf("restored %d uncrossed %d len %.4f -> %.4f rounds %d moves %d rejected %d blocked %d maxres %.4f eqres %.3f even %.2f/%.2f layout %d touching %d knot_size %.4f\n", t.stats.restored_knots, t.stats.uncrossed_knots, t.stats.length_before,
              t.stats.length_after, t.stats.rounds, t.stats.knot_moves, t.stats.rejected_moves, t.stats.blocked_edges, t.stats.max_residual, t.stats.max_one_tension_friction_held, t.stats.min_evenness, t.stats.mean_evenness, t.stats.layout_kept, t.stats.touching_edges, t.stats.knot_size);
  // Ropes passing through one another: segments of two edges nearer than the rope's radius,
  // away from the knots (a knot's size) — crossings the shortener made or kept — in the net
  // as selected and as tightened.
  const auto crossings = [&](const RopeGraph& g, const char* label) {
    int count = 0;
    const double rad = to.rope_radius, ks = t.stats.knot_size;
    const auto near_knot = [&](const Vec3& p, const RopeEdge& A, const RopeEdge& B) {
      for (int end : {A.ends[0], A.ends[1], B.ends[0], B.ends[1]})
        if ((p - g.nodes[end]).norm() < ks) return true;
      return false;
    };
    for (int a = 0; a < g.num_edges(); ++a)
      for (int b = a + 1; b < g.num_edges(); ++b) {
        const RopeEdge &A = g.edges[a], &B = g.edges[b];
        bool found = false;
        for (size_t i = 1; i < A.polyline.size() && !found; ++i)
          for (size_t j = 1; j < B.polyline.size() && !found; ++j) {
            const Vec3 p = segment_closest_pair(A.polyline[i - 1], A.polyline[i], B.polyline[j - 1], B.polyline[j]);
            const Vec3 q = segment_closest_pair(B.polyline[j - 1], B.polyline[j], A.polyline[i - 1], A.polyline[i]);
            if ((p - q).norm() >= rad || near_knot(p, A, B)) continue;
            found = true;
            std::printf("%s: ropes e%d (%d-%d) and e%d (%d-%d) meet at (%.3f %.3f %.3f)\n", label, a, A.ends[0], A.ends[1], b,
                        B.ends[0], B.ends[1], p.x(), p.y(), p.z());
          }
        count += found;
      }
    std::printf("%s: rope pairs meeting away from knots: %d\n", label, count);
  };
  crossings(*r.net, "selected");
  crossings(t.graph, "tightened");
  for (int k = 0; k < t.graph.num_nodes(); ++k) {
    const KnotForces kf = knot_forces(t.graph, inc[k], k, dist, to.rope_radius + 1e-3, to.rope_radius, t.stats.knot_size, t.stats.min_edge_length);
    const double res = tied_balance(kf, to.friction, to.tension_ratio).residual;
    const auto q = dist.query(t.graph.nodes[k]);
    // The stage's own rule: touching knots are judged as one bunch.
    const double touch = kTouchBand * t.stats.min_edge_length;
    const auto normal_at = [&dist](const Vec3& p) { return offset_normal(dist.query(p), p); };
    const bool kept = layout_allowed(t.graph, k, touch, normal_at, to.layout_reach, kBundleAngle);
    const std::vector<int> bunch = knot_bunch(t.graph, k, touch);
    const Vec3 moved = t.graph.nodes[k] - r.net->nodes[k];
    std::printf("knot %3d res %.3f d %.4f moved %.4f layout %d  edges:", k, res, q.signed_distance, moved.norm(), kept);
    for (const auto& h : inc[k]) std::printf(" %d(%.3f)", h.edge, polyline_length(t.graph.edges[h.edge].polyline));
    if (bunch.size() > 1) {
      std::printf("  bunch:");
      for (int b : bunch) std::printf(" k%d", b);
      std::printf(" merged:");
      for (const HalfEdgeRef& h : bunch_rotation(t.graph, bunch, touch)) std::printf(" e%d.%d", h.edge, h.end);
    }
    if (!kept) {
      const Vec3 n = kf.normal, x = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized(), y = n.cross(x);
      std::printf("    file order:");
      for (const HalfEdgeRef& h : r.net->rotation[k]) {
        const Vec3 u0 = halfedge_direction(*r.net, h, 0.01), u = halfedge_direction(t.graph, h, 0.01);
        std::printf(" e%d.%d %.0f->%.0f(n %.2f)", h.edge, h.end, std::atan2(u0.dot(y), u0.dot(x)) * 180 / M_PI,
                    std::atan2(u.dot(y), u.dot(x)) * 180 / M_PI, u.dot(n));
      }
      std::printf("\n      at (%.3f %.3f %.3f) frame units, normal (%.2f %.2f %.2f)", t.graph.nodes[k].x(), t.graph.nodes[k].y(), t.graph.nodes[k].z(), n.x(), n.y(), n.z());
      for (const HalfEdgeRef& h : r.net->rotation[k]) {
        const int o = t.graph.edges[h.edge].ends[1 - h.end];
        std::printf(" k%d(%.3f %.3f %.3f)", o, t.graph.nodes[o].x(), t.graph.nodes[o].y(), t.graph.nodes[o].z());
      }
      std::printf("\n      directions at reach 0.01/0.03/0.1/0.3, far knot:");
      for (const HalfEdgeRef& h : r.net->rotation[k]) {
        std::printf("  e%d", h.edge);
        for (double reach : {0.01, 0.03, 0.1, 0.3}) {
          const Vec3 u = halfedge_direction(t.graph, h, reach);
          std::printf(" %.0f", std::atan2(u.dot(y), u.dot(x)) * 180 / M_PI);
        }
        std::printf(" ->k%d", t.graph.edges[h.edge].ends[1 - h.end]);
      }
      std::printf("\n");
      // Where each pair of its ropes comes nearest, beyond the knot's size, in the selected and
      // the tightened net: crossed ropes that meet again can be exchanged; ropes that never
      // meet slid across something. "crossing": the second rope passes from one side of the
      // first to the other there (seen from outside), "touching": it comes back.
      const auto nearest = [&](const RopeGraph& g, const char* label) {
        for (size_t a = 0; a < inc[k].size(); ++a)
          for (size_t b = a + 1; b < inc[k].size(); ++b) {
            const auto& ea = g.edges[inc[k][a].edge].polyline;
            const auto& eb = g.edges[inc[k][b].edge].polyline;
            const Polyline pa = inc[k][a].end == 0 ? ea : reversed(ea), pb = inc[k][b].end == 0 ? eb : reversed(eb);
            double best = 1e9, at_a = 0, at_b = 0, sa = 0;
            size_t bi = 1, bj = 1;
            for (size_t i = 1; i < pa.size(); ++i) {
              double sb = 0;
              for (size_t j = 1; j < pb.size(); ++j) {
                if (sa >= t.stats.knot_size || sb >= t.stats.knot_size) {
                  const Vec3 p = segment_closest_pair(pa[i - 1], pa[i], pb[j - 1], pb[j]);
                  const Vec3 q = segment_closest_pair(pb[j - 1], pb[j], pa[i - 1], pa[i]);
                  const double d = (p - q).norm();
                  if (d < best) best = d, at_a = sa, at_b = sb, bi = i, bj = j;
                }
                sb += (pb[j] - pb[j - 1]).norm();
              }
              sa += (pa[i] - pa[i - 1]).norm();
            }
            const Vec3 o = pa[bi - 1], ta = pa[bi] - pa[bi - 1], nn = dist.query(o).normal;
            const auto side = [&](const Vec3& q) { return (ta.cross(q - o)).dot(nn); };
            const double before = side(pb[bj >= 4 ? bj - 4 : 0]), after = side(pb[std::min(pb.size() - 1, bj + 3)]);
            std::printf("      %s e%d-e%d nearest %.4f at s=%.3f/%.3f %s\n", label, inc[k][a].edge, inc[k][b].edge, best, at_a,
                        at_b, best > 2 * to.rope_radius ? "" : before * after < 0 ? "crossing" : "touching");
          }
      };
      nearest(*r.net, "selected");
      nearest(t.graph, "tightened");
    }
    if (res > 0.02) {
      const Vec3 n = kf.normal, x = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized(), y = n.cross(x);
      std::printf("    contact %d angles:", kf.in_contact);
      for (const Vec3& u : kf.directions)
        std::printf(" %.0f(%.2f)", std::atan2(u.dot(y), u.dot(x)) * 180 / M_PI, u.dot(n));
      std::printf("  tensions:");
      for (double t : tied_balance(kf, to.friction, to.tension_ratio).tensions) std::printf(" %.2f", t);
      std::printf("\n");
    }
    std::printf("\n");
  }
}
