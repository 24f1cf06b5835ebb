#include "ropenet/network/clustering.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "ropenet/core/rng.h"

namespace ropenet {

double discrete_frechet(const Polyline& a, const Polyline& b) {
  const size_t n = a.size(), m = b.size();
  if (n == 0 || m == 0) return INFINITY;
  std::vector<double> prev(m), cur(m);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < m; ++j) {
      const double d = (a[i] - b[j]).norm();
      if (i == 0 && j == 0) cur[j] = d;
      else if (i == 0) cur[j] = std::max(cur[j - 1], d);
      else if (j == 0) cur[j] = std::max(prev[j], d);
      else cur[j] = std::max(std::min({prev[j], prev[j - 1], cur[j - 1]}), d);
    }
    std::swap(prev, cur);
  }
  return prev[m - 1];
}

Polyline resample(const Polyline& line, int n) {
  if (line.size() < 2 || n < 2) return line;
  std::vector<double> arc(line.size(), 0.0);
  for (size_t i = 1; i < line.size(); ++i) arc[i] = arc[i - 1] + (line[i] - line[i - 1]).norm();
  Polyline out;
  size_t seg = 0;
  for (int k = 0; k < n; ++k) {
    const double s = arc.back() * k / (n - 1);
    while (seg + 2 < line.size() && arc[seg + 1] < s) ++seg;
    const double len = arc[seg + 1] - arc[seg];
    const double t = len > 0 ? std::clamp((s - arc[seg]) / len, 0.0, 1.0) : 0.0;
    out.push_back(line[seg] + t * (line[seg + 1] - line[seg]));
  }
  return out;
}

Eigen::MatrixXd classical_mds(const Eigen::MatrixXd& distances, int dims) {
  const int n = static_cast<int>(distances.rows());
  // Double centring of the squared distances, in O(n²): B = −½ (D² − row means − column
  // means + grand mean).
  const Eigen::MatrixXd sq = distances.cwiseProduct(distances);
  const Eigen::VectorXd row = sq.rowwise().mean();
  const double grand = row.mean();
  Eigen::MatrixXd b(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) b(i, j) = -0.5 * (sq(i, j) - row[i] - row[j] + grand);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(b);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, dims);
  for (int d = 0; d < dims && d < n; ++d) {
    const int col = n - 1 - d;  // largest eigenvalues last
    const double lambda = std::max(0.0, eig.eigenvalues()[col]);
    Eigen::VectorXd v = eig.eigenvectors().col(col);
    int big = 0;
    v.cwiseAbs().maxCoeff(&big);
    if (v[big] < 0) v = -v;  // fixed sign: the embedding does not depend on the solver's choice
    out.col(d) = v * std::sqrt(lambda);
  }
  return out;
}

namespace {

KMeans lloyd(const Eigen::MatrixXd& pts, int k, Rng& rng, int iterations) {
  const int n = static_cast<int>(pts.rows());
  // k-means++: each next centre drawn with probability ∝ squared distance to the nearest one.
  Eigen::MatrixXd centres(k, pts.cols());
  centres.row(0) = pts.row(static_cast<int>(rng.below(n)));
  std::vector<double> d2(n);
  for (int c = 1; c < k; ++c) {
    double total = 0;
    for (int i = 0; i < n; ++i) {
      double best = INFINITY;
      for (int j = 0; j < c; ++j) best = std::min(best, (pts.row(i) - centres.row(j)).squaredNorm());
      d2[i] = best;
      total += best;
    }
    double pick = rng.uniform() * total;
    int chosen = n - 1;
    for (int i = 0; i < n; ++i) {
      pick -= d2[i];
      if (pick <= 0) {
        chosen = i;
        break;
      }
    }
    centres.row(c) = pts.row(chosen);
  }
  KMeans result;
  result.label.assign(n, 0);
  for (int it = 0; it < iterations; ++it) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      int best = 0;
      double bd = INFINITY;
      for (int j = 0; j < k; ++j) {
        const double d = (pts.row(i) - centres.row(j)).squaredNorm();
        if (d < bd) bd = d, best = j;
      }
      changed |= result.label[i] != best;
      result.label[i] = best;
    }
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(k, pts.cols());
    std::vector<int> count(k, 0);
    for (int i = 0; i < n; ++i) sum.row(result.label[i]) += pts.row(i), ++count[result.label[i]];
    for (int j = 0; j < k; ++j)
      if (count[j] > 0) centres.row(j) = sum.row(j) / count[j];
    if (!changed && it > 0) break;
  }
  for (int i = 0; i < n; ++i) result.sse += (pts.row(i) - centres.row(result.label[i])).squaredNorm();
  return result;
}

}  // namespace

KMeans kmeans(const Eigen::MatrixXd& points, int k, std::uint64_t seed, int restarts, int iterations) {
  const int n = static_cast<int>(points.rows());
  k = std::clamp(k, 1, std::max(1, n));
  Rng rng(seed);
  KMeans best;
  best.sse = INFINITY;
  for (int r = 0; r < restarts; ++r) {
    KMeans km = lloyd(points, k, rng, iterations);
    if (km.sse < best.sse) best = std::move(km);
  }
  // Relabel in order of first appearance so labels are canonical.
  std::vector<int> map(k, -1);
  int next = 0;
  for (int& l : best.label) {
    if (map[l] < 0) map[l] = next++;
    l = map[l];
  }
  return best;
}

int elbow(const std::vector<double>& sse) {
  const int n = static_cast<int>(sse.size());
  if (n <= 2) return 1;
  const double span = sse.front() - sse.back();
  if (!(span > 1e-12 * std::max(1.0, sse.front()))) return 1;
  int best = 1;
  double best_gain = -INFINITY;
  for (int i = 0; i < n; ++i) {
    const double x = double(i) / (n - 1), y = (sse.front() - sse[i]) / span;
    if (y - x > best_gain + 1e-12) best_gain = y - x, best = i + 1;
  }
  return best;
}

std::vector<int> cluster_curves(const std::vector<Polyline>& curves, int max_clusters,
                                std::uint64_t seed) {
  const int total = static_cast<int>(curves.size());
  if (total <= 1) return std::vector<int>(total, 0);
  std::vector<Polyline> all;
  for (const Polyline& c : curves) all.push_back(resample(c, 24));
  // Large groups are clustered through representatives (every few curves, in the given
  // order, which follows the loop), the rest joining their nearest representative's cluster:
  // the cost stays O(m² + n·m) instead of O(n³).
  constexpr int kMaxRepresentatives = 256;
  const int stride = (total + kMaxRepresentatives - 1) / kMaxRepresentatives;
  std::vector<int> reps;
  for (int i = 0; i < total; i += stride) reps.push_back(i);
  const int n = static_cast<int>(reps.size());
  std::vector<Polyline> samples;
  for (int r : reps) samples.push_back(all[r]);
  Eigen::MatrixXd dist = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) dist(i, j) = dist(j, i) = discrete_frechet(samples[i], samples[j]);
  const Eigen::MatrixXd embedded = classical_mds(dist, 2);
  const int kmax = std::min(max_clusters, n);
  std::vector<double> sse;
  std::vector<KMeans> runs;
  for (int k = 1; k <= kmax; ++k) {
    runs.push_back(kmeans(embedded, k, seed + 7919ull * k));
    sse.push_back(runs.back().sse);
  }
  const std::vector<int>& rep_label = runs[elbow(sse) - 1].label;
  if (stride == 1) return rep_label;
  std::vector<int> label(total);
  for (int i = 0; i < total; ++i) {
    if (i % stride == 0) {
      label[i] = rep_label[i / stride];
      continue;
    }
    int best = 0;
    double bd = INFINITY;
    for (int r = 0; r < n; ++r) {
      const double d = discrete_frechet(all[i], samples[r]);
      if (d < bd) bd = d, best = r;
    }
    label[i] = rep_label[best];
  }
  return label;
}

}  // namespace ropenet
