// Shape diameter function (Shapira et al. 2007, as in CGAL's Surface_mesh_segmentation):
// per face, rays in a cone of 120° around the inward normal; a ray counts if it leaves the
// solid through a face that faces away from it; ray lengths more than 1.5 median absolute
// deviations from the median are dropped; the rest are averaged with Gaussian weights on the
// angle from the cone axis. Then bilateral smoothing over a ring of faces and normalisation.
#include "ropenet/loops/sdf_segmentation.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "backends/cgal/cgal_backend.h"
#include "backends/ray_caster.h"
#include "ropenet/core/parallel.h"

namespace ropenet {
namespace {

struct DiskSample {
  double x, y, weight;
};

// Vogel (golden-angle) spiral on the unit disk; weight falls off with the angle from the axis.
std::vector<DiskSample> vogel_disk(int n) {
  std::vector<DiskSample> samples;
  const double golden = 3.0 - std::sqrt(5.0);
  for (int i = 0; i < n; ++i) {
    const double angle = i * golden * M_PI;
    const double r = std::sqrt(static_cast<double>(i) / n);
    samples.push_back({r * std::cos(angle), r * std::sin(angle), std::exp(-0.5 * (r / 2) * (r / 2))});
  }
  return samples;
}

// Median of v (mean of the two middle values for an even count); reorders v.
double median(std::vector<double> v) {
  const size_t half = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + half, v.end());
  double m = v[half];
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + half));
  return m;
}

// Weighted mean of the ray lengths that are not outliers; −1 if no ray was accepted.
double robust_mean(const std::vector<std::pair<double, double>>& rays) {
  if (rays.empty()) return -1;
  if (rays.size() == 1) return rays[0].first;
  std::vector<double> lengths;
  for (const auto& r : rays) lengths.push_back(r.first);
  const double med = median(lengths);
  std::vector<double> deviation;
  for (double l : lengths) deviation.push_back(std::abs(l - med));
  const double mad = median(deviation);
  double sum = 0, weights = 0;
  for (const auto& [length, weight] : rays) {
    if (std::abs(length - med) > 1.5 * mad) continue;
    sum += length * weight;
    weights += weight;
  }
  return sum > 0 ? sum / weights : med;
}

// A unit basis (u, v) of the plane normal to n.
void plane_basis(const Vec3& n, Vec3& u, Vec3& v) {
  u = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
  v = n.cross(u);
}

std::vector<double> raw_sdf(const TriMesh& mesh, const SdfOptions& options) {
  const auto caster = make_ray_caster(
      mesh, options.backend == SdfRayBackend::kEmbree ? RayBackend::kEmbree : RayBackend::kCgal);
  const std::vector<DiskSample> disk = vogel_disk(options.rays);
  const double axial = std::cos(options.cone_angle / 2), radial = std::sin(options.cone_angle / 2);
  std::vector<double> raw(mesh.num_faces(), -1);
  parallel_for(mesh.num_faces(), options.threads, [&](int begin, int end) {
    std::vector<RayQuery> queries(disk.size());
    std::vector<RayHit> hits(disk.size());
    std::vector<std::pair<double, double>> accepted;
    for (int f = begin; f < end; ++f) {
      const Vec3 n = face_normal(mesh, f);
      if (n.norm() == 0) continue;
      const Vec3 center = (mesh.corner(f, 0) + mesh.corner(f, 1) + mesh.corner(f, 2)) / 3.0;
      Vec3 u, v;
      plane_basis(n, u, v);
      for (size_t i = 0; i < disk.size(); ++i)
        queries[i] = {center, (-axial * n + radial * (disk[i].x * u + disk[i].y * v)).normalized(), f};
      caster->cast(queries.data(), hits.data(), static_cast<int>(queries.size()));
      accepted.clear();
      for (size_t i = 0; i < disk.size(); ++i) {
        // Only an exit through the inside of a face counts (not a grazing or backward hit).
        if (hits[i].face < 0 || queries[i].direction.dot(face_normal(mesh, hits[i].face)) <= 0)
          continue;
        accepted.push_back({hits[i].t, disk[i].weight});
      }
      raw[f] = robust_mean(accepted);
    }
  });
  return raw;
}

// Faces whose rays all missed take the mean of their neighbours (repeated until none is left).
int fill_missing(const MeshAdjacency& adj, std::vector<double>& values) {
  int missing = static_cast<int>(std::count_if(values.begin(), values.end(), [](double x) { return x < 0; }));
  const int initially = missing;
  for (int round = 0; missing > 0 && round < 1000; ++round) {
    std::vector<double> next = values;
    for (size_t f = 0; f < values.size(); ++f) {
      if (values[f] >= 0) continue;
      double sum = 0;
      int count = 0;
      for (int k = 0; k < 3; ++k) {
        const int g = adj.face_across(static_cast<int>(f), k);
        if (g >= 0 && values[g] >= 0) sum += values[g], ++count;
      }
      if (count > 0) next[f] = sum / count;
    }
    values.swap(next);
    missing = static_cast<int>(std::count_if(values.begin(), values.end(), [](double x) { return x < 0; }));
  }
  for (double& x : values) x = std::max(x, 0.0);
  return initially;
}

// Faces within `window` edge-steps of f with their step counts (breadth-first over edges).
void ring(const MeshAdjacency& adj, int f, int window, std::vector<std::pair<int, int>>& out,
          std::vector<int>& mark, int stamp) {
  out.clear();
  out.push_back({f, 0});
  mark[f] = stamp;
  for (size_t head = 0; head < out.size(); ++head) {
    const auto [g, d] = out[head];
    if (d == window) continue;
    for (int k = 0; k < 3; ++k) {
      const int h = adj.face_across(g, k);
      if (h >= 0 && mark[h] != stamp) {
        mark[h] = stamp;
        out.push_back({h, d + 1});
      }
    }
  }
}

// Bilateral filter: Gaussian in ring distance (σ = window/2) times Gaussian in value (σ = 1.5 ×
// the local deviation). Window grows with √(faces/2000), as CGAL's.
std::vector<double> bilateral_smooth(const MeshAdjacency& adj, const std::vector<double>& values,
                                     int threads) {
  const int n = static_cast<int>(values.size());
  const int window = static_cast<int>(std::sqrt(n / 2000.0)) + 1;
  const double spatial = window / 2.0;
  std::vector<double> out(n);
  parallel_for(n, threads, [&](int begin, int end) {
    std::vector<std::pair<int, int>> neighbours;
    std::vector<int> mark(n, -1);
    for (int f = begin; f < end; ++f) {
      ring(adj, f, window, neighbours, mark, f);
      double deviation = 0;
      for (const auto& [g, d] : neighbours) deviation += (values[g] - values[f]) * (values[g] - values[f]);
      deviation = std::sqrt(deviation / neighbours.size());
      if (deviation == 0) {
        out[f] = values[f];
        continue;
      }
      const double range = 1.5 * deviation;
      double sum = 0, weights = 0;
      for (const auto& [g, d] : neighbours) {
        const double w = std::exp(-0.5 * (d / spatial) * (d / spatial)) *
                         std::exp(-0.5 * ((values[g] - values[f]) / range) * ((values[g] - values[f]) / range));
        sum += values[g] * w;
        weights += w;
      }
      out[f] = sum / weights;
    }
  });
  return out;
}

}  // namespace

SdfResult compute_sdf(const TriMesh& mesh, const SdfOptions& options) {
  const MeshAdjacency adj(mesh);
  SdfResult result;
  result.raw = raw_sdf(mesh, options);
  result.faces_without_hit = fill_missing(adj, result.raw);
  result.values = options.postprocess ? bilateral_smooth(adj, result.raw, options.threads) : result.raw;
  const auto [lo, hi] = std::minmax_element(result.values.begin(), result.values.end());
  result.min_raw = *lo;
  result.max_raw = *hi;
  const double span = *hi - *lo;
  for (double& x : result.values) x = span > 0 ? (x - result.min_raw) / span : 0.0;
  return result;
}

Segmentation segment_from_sdf(const TriMesh& mesh, const SdfResult& sdf,
                              const SegmentationOptions& options) {
  Segmentation s;
  s.face_segment = cgal::segment_sdf(mesh, sdf.values, options.clusters, options.smoothing,
                                     s.segment_count);
  return s;
}

}  // namespace ropenet
