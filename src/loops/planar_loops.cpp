// Segmentation boundaries run along mesh edges and zig-zag by ±60° from edge to edge; a cross
// field cannot follow that, and it leaves pairs of singularities on the loop. Most boundaries
// of an SDF segmentation sit on necks and are close to planar, so such a loop is replaced by
// the plane section through it (best-fit plane), which crosses faces smoothly — when that
// section stays close to the loop and crosses no other loop. Non-planar loops are kept.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <optional>

#include "loops/detail/loop_builders.h"

namespace ropenet::loops_detail {
namespace {

struct PlaneFit {
  Vec3 centre, normal;
  double radius = 0;    ///< mean distance of the points from the centre
  double offplane = 0;  ///< largest distance from the plane
};

PlaneFit fit_plane(const std::vector<Vec3>& pts) {
  PlaneFit fit;
  const int n = static_cast<int>(pts.size()) - 1;  // closed: last = first
  fit.centre = Vec3::Zero();
  for (int i = 0; i < n; ++i) fit.centre += pts[i];
  fit.centre /= n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) cov += (pts[i] - fit.centre) * (pts[i] - fit.centre).transpose();
  fit.normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
  for (int i = 0; i < n; ++i) {
    fit.radius += (pts[i] - fit.centre).norm() / n;
    fit.offplane = std::max(fit.offplane, std::abs((pts[i] - fit.centre).dot(fit.normal)));
  }
  return fit;
}

// Largest distance from the points of `a` to polyline `b`.
double max_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double d = 0;
  for (const Vec3& p : a) d = std::max(d, squared_distance_to_polyline(p, b));
  return std::sqrt(d);
}

}  // namespace

void replace_planar_loops(const TriMesh& mesh, const MeshAdjacency& adj, std::vector<KeyLoop>& loops) {
  // A boundary along edges strays about an edge length from any smooth curve: tolerances are
  // a share of the loop's radius plus that.
  const double edge = mean_edge_length(mesh);
  for (size_t i = 0; i < loops.size(); ++i) {
    KeyLoop& loop = loops[i];
    const PlaneFit fit = fit_plane(loop.curve.points);
    if (fit.offplane > 0.25 * fit.radius + edge) continue;
    // The section component that follows the loop best.
    std::optional<SurfaceCurve> best;
    double best_gap = INFINITY;
    for (SurfaceCurve& c : plane_sections(mesh, adj, fit.normal, fit.normal.dot(fit.centre))) {
      const double gap = std::max(max_distance(loop.curve.points, c.points), max_distance(c.points, loop.curve.points));
      if (gap < best_gap) {
        best_gap = gap;
        best = std::move(c);
      }
    }
    if (!best || best_gap > 0.35 * fit.radius + 1.5 * edge) continue;
    const double ratio = best->length() / loop.length;  // zig-zags make the loop longer
    if (ratio < 0.5 || ratio > 1.2) continue;
    bool crosses = false;
    for (size_t j = 0; j < loops.size() && !crosses; ++j)
      crosses = j != i && !curve_crossings(mesh, adj, *best, loops[j].curve).empty();
    if (crosses) continue;
    loop = make_key_loop(mesh, adj, std::move(*best), loop.source);
  }
}

}  // namespace ropenet::loops_detail
