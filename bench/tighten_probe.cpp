// Diagnostic: runs the pipeline to selection, tightens, prints each knot's residual and state.
// `build/bench/tighten_probe MESH [max_rounds] [friction]`
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/pipeline.h"
#include "tighten/shortest_rope.h"

using namespace ropenet;

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  RunOptions o;
  o.stop_after = Stage::kSelect;
  const RawMesh raw = load_input(argv[1]);
  RunResult r = run_pipeline(raw, argv[1], o);
  TightenOptions to;
  to.rope_radius = rope_radius_unit(r.intake, o);
  if (argc > 2) to.max_rounds = std::atoi(argv[2]);
  if (argc > 3) to.friction = std::atof(argv[3]);
  if (argc > 4) to.tension_ratio = std::atof(argv[4]);
  TightenResult t = tighten_net(r.intake.surface, *r.net, to);
  const SurfaceDistance dist(r.intake.surface);
  const auto inc = incident_halfedges(t.graph);
  std::printf("uncrossed %d len %.4f -> %.4f rounds %d moves %d rejected %d blocked %d maxres %.4f eqres %.3f even %.2f/%.2f layout %d touching %d knot_size %.4f\n", t.stats.uncrossed_knots, t.stats.length_before,
              t.stats.length_after, t.stats.rounds, t.stats.knot_moves, t.stats.rejected_moves, t.stats.blocked_edges, t.stats.max_residual, t.stats.max_equal_tension_residual, t.stats.min_evenness, t.stats.mean_evenness, t.stats.layout_kept, t.stats.touching_edges, t.stats.knot_size);
  // Ropes passing through one another: points of two edges nearer than the rope's radius,
  // away from the knots (a knot's size) — crossings the shortener made or kept.
  {
    int crossings = 0;
    const double r = to.rope_radius, ks = t.stats.knot_size;
    for (int a = 0; a < t.graph.num_edges(); ++a)
      for (int b = a + 1; b < t.graph.num_edges(); ++b) {
        const auto& A = t.graph.edges[a];
        const auto& B = t.graph.edges[b];
        bool found = false;
        for (size_t i = 1; i + 1 < A.polyline.size() && !found; ++i) {
          const Vec3& p = A.polyline[i];
          bool near_knot = false;
          for (int end : {A.ends[0], A.ends[1], B.ends[0], B.ends[1]}) near_knot |= (p - t.graph.nodes[end]).norm() < ks;
          if (near_knot) continue;
          for (size_t j = 1; j + 1 < B.polyline.size() && !found; ++j)
            if ((p - B.polyline[j]).norm() < r) {
              found = true;
              std::printf("ropes e%d (%d-%d) and e%d (%d-%d) meet at (%.3f %.3f %.3f)\n", a, A.ends[0], A.ends[1], b, B.ends[0], B.ends[1], p.x(), p.y(), p.z());
            }
        }
        crossings += found;
      }
    std::printf("rope pairs meeting away from knots: %d\n", crossings);
  }
  for (int k = 0; k < t.graph.num_nodes(); ++k) {
    const KnotForces kf = knot_forces(t.graph, inc[k], k, dist, to.rope_radius + 1e-3, t.stats.knot_size, t.stats.min_edge_length);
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
        std::printf(" e%d.%d %.0f->%.0f", h.edge, h.end, std::atan2(u0.dot(y), u0.dot(x)) * 180 / M_PI,
                    std::atan2(u.dot(y), u.dot(x)) * 180 / M_PI);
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
      // Where each pair of its ropes comes nearest, beyond the knot's size: crossed ropes that
      // meet again can be exchanged; ropes that never meet slid across something.
      for (size_t a = 0; a < inc[k].size(); ++a)
        for (size_t b = a + 1; b < inc[k].size(); ++b) {
          const auto& ea = t.graph.edges[inc[k][a].edge].polyline;
          const auto& eb = t.graph.edges[inc[k][b].edge].polyline;
          const Polyline pa = inc[k][a].end == 0 ? ea : reversed(ea), pb = inc[k][b].end == 0 ? eb : reversed(eb);
          double best = 1e9, at_a = 0, at_b = 0, sa = 0;
          for (size_t i = 1; i < pa.size(); ++i) {
            sa += (pa[i] - pa[i - 1]).norm();
            double sb = 0;
            for (size_t j = 1; j < pb.size(); ++j) {
              sb += (pb[j] - pb[j - 1]).norm();
              if (sa < t.stats.knot_size && sb < t.stats.knot_size) continue;
              const double d = (pa[i] - pb[j]).norm();
              if (d < best) best = d, at_a = sa, at_b = sb;
            }
          }
          std::printf("      e%d-e%d nearest %.4f at s=%.3f/%.3f\n", inc[k][a].edge, inc[k][b].edge, best, at_a, at_b);
        }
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
