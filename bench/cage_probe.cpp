// Diagnostic: settles every cage start of a model as a closed geodesic and prints each (settled,
// pull, length, steps, time); with CAGE=1, the cage made of them, shortened between its knots and
// then tightened at one tension, with each knot's residuals, height over the surface and pull.
// `[STARTS=0|1|2] [LIFT=1] [MAXLOOPS=n] [ONLY=start] [CAGE=1] build/bench/cage_probe MESH [max_steps]`
// LIFT: with the loops in vertical planes through the plumb line; MAXLOOPS: at most n in the cage;
// CUTS=1: every segment of the cage as made that cuts the object (how deep, where).
// STARTS: the principal sections, their hulls, or the 13 planes (default).
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "ropenet/core/shortest_rope.h"
#include "ropenet/intake/rope_size.h"
#include "ropenet/loops/key_loops.h"
#include "ropenet/network/cage_net.h"
#include "ropenet/pipeline.h"
#include "ropenet/tighten/tighten.h"
#include "ropenet/tighten/knot_balance.h"

using namespace ropenet;

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  RunOptions o;
  o.stop_after = Stage::kIntake;
  const RunResult r = run_pipeline(load_input(argv[1]), argv[1], o);
  const SurfaceDistance dist(r.intake.surface);
  ClosedGeodesicOptions g;
  g.clearance = rope_clearance_unit(r.intake, o);
  g.spacing = mean_edge_length(r.intake.surface);
  g.reach = kKnotSizeRadii * g.clearance;
  g.tol = 0.25 * TightenOptions{}.residual_tol;
  if (argc > 2) g.max_steps = std::atoi(argv[2]);
  const auto t0 = std::chrono::steady_clock::now();
  const CageStarts which =
      std::getenv("STARTS") ? static_cast<CageStarts>(std::atoi(std::getenv("STARTS"))) : CageStarts::kThirteenPlanes;
  std::vector<Polyline> starts = cage_loop_starts(r.intake.surface, which);
  if (std::getenv("LIFT")) {  // and the loops in vertical planes through the plumb line, as the repair adds
    const std::vector<Polyline> lifting = lifting_loop_starts(r.intake.surface, r.intake.center_of_gravity, r.intake.up, which);
    starts.insert(starts.end(), lifting.begin(), lifting.end());
  }
  std::printf("%zu starts in %.2f s\n", starts.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  const int only = std::getenv("ONLY") ? std::atoi(std::getenv("ONLY")) : -1;
  for (size_t i = 0; i < starts.size(); ++i) {
    if (only >= 0 && static_cast<int>(i) != only) continue;
    const auto t1 = std::chrono::steady_clock::now();
    const ClosedGeodesicResult c = closed_geodesic_near(dist, starts[i], g);
    std::printf("start %2zu: %zu points, %s pull %.4f length %.3f (from %.3f) steps %d, %.2f s\n", i, starts[i].size(),
                c.settled ? "settled" : "not    ", c.max_pull, c.length, polyline_length(starts[i]), c.steps,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
  }
  if (std::getenv("CAGE")) {
    CageOptions co;
    co.geodesic = g;
    co.knot_size = kKnotSizeRadii * g.clearance;
    if (std::getenv("MAXLOOPS")) co.max_loops = std::atoi(std::getenv("MAXLOOPS"));
    const CageResult cage = cage_net(dist, starts, co);
    std::printf("cage: %d knots, loops", cage.graph.num_nodes());
    for (int l : cage.chosen) std::printf(" %d", l);
    std::printf("%s\n", cage.why_not.c_str());
    if (std::getenv("CUTS"))
      for (int e = 0; e < cage.graph.num_edges(); ++e) {
        const Polyline& l = cage.graph.edges[e].polyline;
        for (size_t i = 1; i < l.size(); ++i)
          if (segment_crosses_object(dist, l[i - 1], l[i])) {
            double deepest = 1e9;
            for (int s = 0; s <= 20; ++s) deepest = std::min(deepest, dist.query(l[i - 1] + (l[i] - l[i - 1]) * (s / 20.0)).signed_distance);
            std::printf("  edge %d (loop %d) segment %zu/%zu cuts: length %.4f, deepest %.5f, ends at %.5f %.5f\n", e,
                        cage.edge_loops[e], i, l.size(), (l[i] - l[i - 1]).norm(), deepest, dist.query(l[i - 1]).signed_distance,
                        dist.query(l[i]).signed_distance);
          }
      }
    for (int pass = 0; pass < 2; ++pass) {
      TightenOptions to;
      to.rope_radius = g.clearance;
      to.friction = o.friction;
      to.tension_ratio = 1;
      to.one_tension_steps = 30;
      to.move_knots = pass == 1;
      const auto t1 = std::chrono::steady_clock::now();
      const TightenResult t = tighten_net(r.intake.surface, cage.graph, to);
      std::printf("%s: length %.3f -> %.3f, %.2f s, layout changed %zu, max one-tension %.4f / %.4f\n",
                  pass ? "tightened" : "shortened", t.stats.length_before, t.stats.length_after,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(),
                  t.stats.layout_changed_knots.size(), t.stats.max_one_tension_frictionless,
                  t.stats.max_one_tension_friction_held);
      const auto inc = incident_halfedges(t.graph);
      for (size_t k = 0; k < t.stats.one_tension.size(); ++k) {
        const KnotForces kf = knot_forces(t.graph, inc[k], static_cast<int>(k), dist, 1.001 * g.clearance, g.clearance,
                                          co.knot_size, co.knot_size);
        Vec3 sum = Vec3::Zero();
        for (const Vec3& u : kf.directions) sum += u;
        std::printf("   sd %.5f contact %d body normals %zu sum (%.3f %.3f %.3f) normal (%.3f %.3f %.3f) |sum| %.4f sum.n %.4f\n",
                    dist.query(t.graph.nodes[k]).signed_distance, (int)kf.in_contact, kf.body_normals.size(), sum.x(), sum.y(),
                    sum.z(), kf.normal.x(), kf.normal.y(), kf.normal.z(), sum.norm(), sum.dot(kf.normal));
        std::printf("  knot %zu (loops %d %d): %.4f / %.4f moved %.4f\n", k, cage.knot_loops[k][0], cage.knot_loops[k][1],
                    t.stats.one_tension[k].frictionless, t.stats.one_tension[k].friction_held,
                    (t.graph.nodes[k] - cage.graph.nodes[k]).norm());
      }
    }
  }
  return 0;
}
