// The nearest push of a cone of surface normals (include/ropenet/core/contact_cone.h).
#include "ropenet/core/contact_cone.h"

#include <Eigen/Dense>
#include <cmath>

namespace ropenet {

ConePush push_in_cone(const Vec3& pull, const std::vector<Vec3>& normals) {
  ConePush best;
  best.leftover = pull;
  double best_norm = pull.norm();
  const auto offer = [&](const Vec3& leftover, double press) {
    const double n = leftover.norm();
    if (n < best_norm - 1e-15 || (n <= best_norm + 1e-15 && press > best.press)) {
      best_norm = n;
      best = {leftover, press};
    }
  };
  const int k = static_cast<int>(normals.size());
  for (int a = 0; a < k; ++a) {
    const double la = -pull.dot(normals[a]);
    if (la > 0) offer(pull + la * normals[a], la);
    for (int b = a + 1; b < k; ++b) {
      const double g = normals[a].dot(normals[b]);
      const double det = 1 - g * g;
      if (det < 1e-9) continue;  // the same normal twice
      const double ra = -pull.dot(normals[a]), rb = -pull.dot(normals[b]);
      const double xa = (ra - g * rb) / det, xb = (rb - g * ra) / det;
      if (xa >= 0 && xb >= 0) offer(pull + xa * normals[a] + xb * normals[b], xa + xb);
      for (int c = b + 1; c < k; ++c) {
        Eigen::Matrix3d m;
        m << normals[a], normals[b], normals[c];
        if (std::abs(m.determinant()) < 1e-9) continue;
        const Vec3 x = m.lu().solve(-pull);
        if (x.minCoeff() >= 0) offer(Vec3::Zero(), x.sum());
      }
    }
  }
  return best;
}

}  // namespace ropenet
