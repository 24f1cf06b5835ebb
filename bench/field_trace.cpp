// Google Benchmark: the cross field and the tracing of assistant curves on a 20k-face mesh
// (issue [3/8] targets: field ≤ 1 s, tracing ≤ 1 s). Model: ../shared/meshes/armadillo.obj.
#include <benchmark/benchmark.h>

#include "ropenet/field/cross_field.h"
#include "ropenet/pipeline.h"
#include "ropenet/trace/assistant_curves.h"

namespace {

struct Input {
  ropenet::TriMesh mesh;
  ropenet::KeyLoopsResult loops;
  ropenet::CrossField field;
};

const Input& input() {
  static const Input in = [] {
    Input i;
    i.mesh = ropenet::compute_intake(ropenet::load_input(std::string(ROPENET_MESH_DIR) + "/armadillo.obj")).surface;
    i.loops = ropenet::compute_key_loops(i.mesh);
    i.field = ropenet::compute_cross_field(i.mesh, i.loops.loops);
    return i;
  }();
  return in;
}

void BM_CrossField(benchmark::State& state) {
  const Input& in = input();
  for (auto _ : state) benchmark::DoNotOptimize(ropenet::compute_cross_field(in.mesh, in.loops.loops));
  state.counters["faces"] = in.mesh.num_faces();
  state.counters["singularities"] = static_cast<double>(in.field.singularities.size());
}
BENCHMARK(BM_CrossField)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_TraceAssistantCurves(benchmark::State& state) {
  const Input& in = input();
  ropenet::TraceOptions options;
  options.threads = static_cast<int>(state.range(0));
  ropenet::TraceResult r;
  for (auto _ : state) benchmark::DoNotOptimize(r = ropenet::trace_assistant_curves(in.mesh, in.loops.loops, in.field, options));
  state.counters["traced"] = r.stats.traced;
  state.counters["kept"] = r.stats.kept;
  state.counters["curves/s"] = benchmark::Counter(r.stats.traced, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_TraceAssistantCurves)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
