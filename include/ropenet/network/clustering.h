// Clustering of similar assistant curves (paper §4.3, constraint 9): discrete Fréchet distance
// (Eiter & Mannila 1994) between curves, classical multidimensional scaling to 2D, k-means
// seeded through our RNG, the number of clusters by the elbow rule.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ropenet/core/polyline.h"

namespace ropenet {

/// Discrete Fréchet distance between two polylines (their vertices), O(n·m).
double discrete_frechet(const Polyline& a, const Polyline& b);
/// `n` points evenly spaced by arc length (first and last kept).
Polyline resample(const Polyline& line, int n);
/// Classical MDS: n points in `dims` dimensions whose distances approximate D (n×n).
Eigen::MatrixXd classical_mds(const Eigen::MatrixXd& distances, int dims);

struct KMeans {
  std::vector<int> label;  ///< per point, cluster in [0, k)
  double sse = 0;          ///< sum of squared distances to the centres
};
/// Lloyd's k-means with k-means++ seeding from `seed`, best of `restarts`.
KMeans kmeans(const Eigen::MatrixXd& points, int k, std::uint64_t seed, int restarts = 4,
              int iterations = 60);
/// The elbow of a decreasing SSE curve sse[k−1], k = 1..K: the k farthest above the chord
/// from the first to the last point (the "knee").
int elbow(const std::vector<double>& sse);

/// Clusters curves by shape: labels per curve (0-based), at most max_clusters clusters.
std::vector<int> cluster_curves(const std::vector<Polyline>& curves, int max_clusters,
                                std::uint64_t seed);

}  // namespace ropenet
