// Shape diameter function per face and segmentation into parts (paper §4.1; Shapira et al.
// 2007). The SDF is ours — rays in an inward cone, outliers removed by median absolute
// deviation, bilateral smoothing — cast with Embree or CGAL's AABB tree; the clustering and
// graph cut are CGAL's segmentation_from_sdf_values. The SDF is computed once and reused when
// only the clustering changes.
#pragma once

#include <vector>

#include "ropenet/core/mesh.h"

namespace ropenet {

enum class SdfRayBackend { kEmbree, kCgal };

struct SdfOptions {
  double cone_angle = 2.0 / 3.0 * 3.14159265358979323846;  ///< opening angle (CGAL default)
  int rays = 25;                             ///< rays per face (CGAL default)
  bool postprocess = true;                   ///< bilateral smoothing + normalisation to [0, 1]
  SdfRayBackend backend = SdfRayBackend::kEmbree;  ///< faster here (bench/sdf_rays)
  int threads = 0;                           ///< 0 = all cores; the values do not depend on it
};

struct SdfResult {
  std::vector<double> raw;     ///< per face: weighted mean ray length (mesh units)
  std::vector<double> values;  ///< per face: smoothed and normalised to [0, 1]
  double min_raw = 0, max_raw = 0;
  int faces_without_hit = 0;   ///< faces whose rays all missed; filled from neighbours
};

SdfResult compute_sdf(const TriMesh& mesh, const SdfOptions& options = {});

struct SegmentationOptions {
  int clusters = 5;         ///< k, the number of SDF levels (paper §4.1)
  double smoothing = 0.26;  ///< graph-cut smoothing λ (CGAL's default)
};

struct Segmentation {
  std::vector<int> face_segment;  ///< per face, segment id in [0, segment_count)
  int segment_count = 0;
};

Segmentation segment_from_sdf(const TriMesh& mesh, const SdfResult& sdf,
                              const SegmentationOptions& options = {});

}  // namespace ropenet
