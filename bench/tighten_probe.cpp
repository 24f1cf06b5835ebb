// Diagnostic: runs the pipeline to selection, tightens, prints each knot's residual and state.
// `build/bench/tighten_probe MESH [max_rounds] [friction]`
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/pipeline.h"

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
  std::printf("uncrossed %d len %.4f -> %.4f rounds %d moves %d rejected %d blocked %d maxres %.4f eqres %.3f even %.2f/%.2f layout %d touching %d\n", t.stats.uncrossed_knots, t.stats.length_before,
              t.stats.length_after, t.stats.rounds, t.stats.knot_moves, t.stats.rejected_moves, t.stats.blocked_edges, t.stats.max_residual, t.stats.max_equal_tension_residual, t.stats.min_evenness, t.stats.mean_evenness, t.stats.layout_kept, t.stats.touching_edges);
  for (int k = 0; k < t.graph.num_nodes(); ++k) {
    const KnotForces kf = knot_forces(t.graph, inc[k], k, dist, to.rope_radius + 1e-3, t.stats.knot_size, t.stats.min_edge_length);
    const double res = tied_balance(kf, to.friction, to.tension_ratio).residual;
    const auto q = dist.query(t.graph.nodes[k]);
    const bool kept = geometry_allows_rotation(t.graph, k, q.normal, 0.01, r.net->rotation[k], kBundleAngle);
    const Vec3 moved = t.graph.nodes[k] - r.net->nodes[k];
    std::printf("knot %3d res %.3f d %.4f moved %.4f layout %d  edges:", k, res, q.signed_distance, moved.norm(), kept);
    for (const auto& h : inc[k]) std::printf(" %d(%.3f)", h.edge, polyline_length(t.graph.edges[h.edge].polyline));
    if (!kept) {
      const Vec3 n = kf.normal, x = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized(), y = n.cross(x);
      std::printf("    file order:");
      for (const HalfEdgeRef& h : r.net->rotation[k]) {
        const Vec3 u0 = halfedge_direction(*r.net, h, 0.01), u = halfedge_direction(t.graph, h, 0.01);
        std::printf(" e%d.%d %.0f->%.0f", h.edge, h.end, std::atan2(u0.dot(y), u0.dot(x)) * 180 / M_PI,
                    std::atan2(u.dot(y), u.dot(x)) * 180 / M_PI);
      }
      std::printf("\n");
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
