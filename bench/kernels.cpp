// Google Benchmark: the hot kernels of tightening and hoist planning on the built-in sphere's net
// (DESIGN §7; SDF rays and tracing are in sdf_rays.cpp and field_trace.cpp): one edge made the
// shortest rope between its knots, the whole tightening stage, and the cable statics (a convex
// QP) of one anchor pair.  `build/bench/kernels`
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "ropenet/core/shortest_rope.h"
#include "ropenet/hoist/candidates.h"
#include "ropenet/hoist/net_statics.h"
#include "ropenet/hoist/plan.h"
#include "ropenet/pipeline.h"
#include "ropenet/tighten/tighten.h"

namespace {

using namespace ropenet;

struct Input {
  RunResult run;       // up to selection
  RopeGraph tight;     // the tightened net
  TightenOptions tighten;
  AnchorPair pair;
  Vec3 lift = Vec3::Zero();
  HoistOptions hoist;
  int candidate_pairs = 0;
  bool feasible_pair = false;
};

const Input& input() {
  static const Input in = [] {
    Input i;
    RunOptions o;
    o.stop_after = Stage::kSelect;
    i.run = run_pipeline(load_input("shape:sphere"), "shape:sphere", o);
    i.tighten.rope_radius = rope_clearance_unit(i.run.intake, o);
    i.tight = tighten_net(i.run.intake.surface, *i.run.net, i.tighten).graph;
    const Vec3 up = i.run.intake.up, cog = i.run.intake.center_of_gravity;
    double top = -1e300;
    for (int v = 0; v < i.run.intake.surface.num_vertices(); ++v)
      top = std::max(top, i.run.intake.surface.V.row(v).dot(up));
    i.lift = cog + (top + i.hoist.lift_height - cog.dot(up)) * up;
    i.hoist.rope_radius = i.tighten.rope_radius;
    const SurfaceDistance dist(i.run.intake.surface);
    const CandidateSet set = find_anchor_pairs(i.tight, dist.tree(), cog, i.lift, up, i.hoist.candidates);
    i.candidate_pairs = static_cast<int>(set.pairs.size());
    // The first pair, from the middle of the list on, whose net holds (the planner's usual case).
    for (size_t k = 0; k < set.pairs.size(); ++k) {
      const AnchorPair& p = set.pairs[(set.pairs.size() / 2 + k) % set.pairs.size()];
      if (solve_pair_statics(i.run.intake.surface, i.tight, p, i.lift, up, 100 * 9.81, i.hoist).feasible) {
        i.pair = p;
        i.feasible_pair = true;
        break;
      }
    }
    return i;
  }();
  return in;
}

// The longest selected edge, pushed sideways by a bump of 0.05 (the sphere's traced edges are
// great circles already), made the shortest rope between its knots again.
void BM_ShortenLongestEdge(benchmark::State& state) {
  const Input& in = input();
  const SurfaceDistance dist(in.run.intake.surface);
  const RopeGraph& net = *in.run.net;
  int longest = 0;  // between two different knots
  for (int e = 0; e < net.num_edges(); ++e)
    if (net.edges[e].ends[0] != net.edges[e].ends[1] &&
        polyline_length(net.edges[e].polyline) > polyline_length(net.edges[longest].polyline))
      longest = e;
  ShortenOptions opt;
  opt.clearance = in.tighten.rope_radius;
  opt.spacing = mean_edge_length(in.run.intake.surface);
  Polyline bumped = net.edges[longest].polyline;
  const double length = polyline_length(bumped);
  const Vec3 c = in.run.intake.center_of_gravity;
  const Vec3 sideways = (bumped.front() - c).cross(bumped.back() - c).normalized();  // off its great circle
  double s = 0;
  for (size_t i = 1; i + 1 < bumped.size(); ++i) {
    s += (net.edges[longest].polyline[i] - net.edges[longest].polyline[i - 1]).norm();
    bumped[i] += 0.05 * std::sin(M_PI * s / length) * sideways;
  }
  // As the stage does first: the whole rope, its knots too, lifted to the rope's clearance.
  for (Vec3& p : bumped) p = dist.push_out(p, in.tighten.rope_radius);
  ShortenReport report;
  for (auto _ : state) {
    Polyline line = bumped;
    report = shorten_between_fixed_ends(dist, line, opt);
    benchmark::DoNotOptimize(line.data());
  }
  state.counters["points"] = static_cast<double>(net.edges[longest].polyline.size());
  state.counters["newton_steps"] = report.iterations;
  state.counters["converged"] = report.converged;
  state.counters["blocked"] = report.blocked;
  state.counters["length_traced"] = length;
  state.counters["length_bumped"] = polyline_length(bumped);
}
BENCHMARK(BM_ShortenLongestEdge)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_TightenStage(benchmark::State& state) {
  const Input& in = input();
  for (auto _ : state) benchmark::DoNotOptimize(tighten_net(in.run.intake.surface, *in.run.net, in.tighten));
  state.counters["knots"] = in.run.net->num_nodes();
  state.counters["faces"] = in.run.intake.surface.num_faces();
}
BENCHMARK(BM_TightenStage)->Unit(benchmark::kMillisecond)->UseRealTime();

// One pair's statics as the planner solves it: the net's statics model (rope points, contacts,
// the distance queries) built once, then one QP per pair.
void BM_PairStatics(benchmark::State& state) {
  const Input& in = input();
  if (!in.feasible_pair) {
    state.SkipWithError("no candidate pair on the sphere's net holds");
    return;
  }
  const double weight = 100 * 9.81;
  const NetStatics model(in.run.intake.surface, in.tight, in.hoist);
  bool feasible = false;
  for (auto _ : state) {
    const PairStatics s = model.solve(in.pair, in.lift, in.run.intake.up, weight);
    feasible = s.feasible;
    benchmark::DoNotOptimize(s.edge_max_tension.data());
  }
  state.counters["feasible"] = feasible;
  state.counters["edges"] = in.tight.num_edges();
}
BENCHMARK(BM_PairStatics)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same with the model built for the pair alone (solve_pair_statics: what a caller outside
// the planner pays).
void BM_PairStaticsWithModel(benchmark::State& state) {
  const Input& in = input();
  if (!in.feasible_pair) {
    state.SkipWithError("no candidate pair on the sphere's net holds");
    return;
  }
  for (auto _ : state)
    benchmark::DoNotOptimize(
        solve_pair_statics(in.run.intake.surface, in.tight, in.pair, in.lift, in.run.intake.up, 100 * 9.81, in.hoist));
}
BENCHMARK(BM_PairStaticsWithModel)->Unit(benchmark::kMillisecond)->UseRealTime();

// Points a rope's clearance off the sphere's surface (one per vertex, along its normal), as
// the tightening and the slides query them.
std::vector<Vec3> points_near_the_surface(const TriMesh& m) {
  std::vector<Vec3> normal(m.num_vertices(), Vec3::Zero());
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) normal[m.F(f, k)] += face_normal_scaled(m, f);
  std::vector<Vec3> out;
  for (int v = 0; v < m.num_vertices(); ++v) out.push_back(m.vertex(v) + 0.005 * normal[v].normalized());
  return out;
}

// One signed-distance query (the closest point, its pseudo-normal, the sign).
void BM_DistanceQuery(benchmark::State& state) {
  const Input& in = input();
  const SurfaceDistance dist(in.run.intake.surface);
  const std::vector<Vec3> points = points_near_the_surface(in.run.intake.surface);
  size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(dist.query(points[k++ % points.size()]));
  state.counters["faces"] = in.run.intake.surface.num_faces();
}
BENCHMARK(BM_DistanceQuery)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
