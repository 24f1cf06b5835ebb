// Google Benchmark: the SDF of a 20k-face mesh with Embree rays vs CGAL AABB-tree rays
// (issue [2/8]); counters report rays per second and the largest difference between the two.
//   build/bench/sdf_rays [--benchmark_filter=...]   (model: ../shared/meshes/armadillo.obj)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "ropenet/loops/sdf_segmentation.h"
#include "ropenet/pipeline.h"

namespace {

const ropenet::TriMesh& bench_mesh() {
  static const ropenet::TriMesh mesh =
      ropenet::compute_intake(ropenet::load_input(std::string(ROPENET_MESH_DIR) + "/armadillo.obj")).surface;
  return mesh;
}

void sdf(benchmark::State& state, ropenet::SdfRayBackend backend) {
  ropenet::SdfOptions options;
  options.backend = backend;
  options.threads = static_cast<int>(state.range(0));
  const ropenet::TriMesh& mesh = bench_mesh();
  for (auto _ : state) benchmark::DoNotOptimize(ropenet::compute_sdf(mesh, options));
  state.counters["faces"] = mesh.num_faces();
  state.counters["rays/s"] = benchmark::Counter(double(mesh.num_faces()) * options.rays,
                                                benchmark::Counter::kIsIterationInvariantRate);
}

void BM_SdfEmbree(benchmark::State& state) { sdf(state, ropenet::SdfRayBackend::kEmbree); }
void BM_SdfCgalAabb(benchmark::State& state) { sdf(state, ropenet::SdfRayBackend::kCgal); }
BENCHMARK(BM_SdfEmbree)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SdfCgalAabb)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Not a timing: how far apart the two backends' raw SDF values are (relative).
void BM_SdfBackendsAgree(benchmark::State& state) {
  ropenet::SdfOptions a, b;
  a.backend = ropenet::SdfRayBackend::kEmbree;
  b.backend = ropenet::SdfRayBackend::kCgal;
  std::vector<double> rel;
  for (auto _ : state) {
    const auto ea = ropenet::compute_sdf(bench_mesh(), a), eb = ropenet::compute_sdf(bench_mesh(), b);
    rel.clear();
    for (size_t f = 0; f < ea.raw.size(); ++f) rel.push_back(std::abs(ea.raw[f] - eb.raw[f]) / eb.raw[f]);
  }
  std::sort(rel.begin(), rel.end());
  state.counters["median_rel"] = rel[rel.size() / 2];
  state.counters["p999_rel"] = rel[rel.size() * 999 / 1000];
  state.counters["max_rel"] = rel.back();
}
BENCHMARK(BM_SdfBackendsAgree)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
