// Diagnostic: settles every cage start of a model as a closed geodesic and prints each (settled,
// pull, length, steps, time), then the cage made of them.
// `build/bench/cage_probe MESH`
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "ropenet/intake/rope_size.h"
#include "ropenet/loops/key_loops.h"
#include "ropenet/network/cage_net.h"
#include "ropenet/pipeline.h"
#include "ropenet/tighten/tighten.h"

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
  const std::vector<Polyline> starts = cage_loop_starts(r.intake.surface, CageStarts::kThirteenPlanes);
  std::printf("%zu starts in %.2f s\n", starts.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  for (size_t i = 0; i < starts.size(); ++i) {
    const auto t1 = std::chrono::steady_clock::now();
    const ClosedGeodesicResult c = closed_geodesic_near(dist, starts[i], g);
    std::printf("start %2zu: %zu points, %s pull %.4f length %.3f (from %.3f) steps %d, %.2f s\n", i, starts[i].size(),
                c.settled ? "settled" : "not    ", c.max_pull, c.length, polyline_length(starts[i]), c.steps,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
  }
  return 0;
}
