#include "ropenet/core/polyline.h"

#include <algorithm>
#include <cmath>

namespace ropenet {

double polyline_length(const Polyline& line) {
  double len = 0;
  for (size_t i = 1; i < line.size(); ++i) len += (line[i] - line[i - 1]).norm();
  return len;
}

bool polyline_closed(const Polyline& line, double tol) {
  return line.size() >= 2 && (line.front() - line.back()).norm() <= tol;
}

double squared_distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

double squared_distance_to_polyline(const Vec3& p, const Polyline& line) {
  if (line.empty()) return INFINITY;
  if (line.size() == 1) return (p - line[0]).squaredNorm();
  double best = INFINITY;
  for (size_t i = 1; i < line.size(); ++i)
    best = std::min(best, squared_distance_to_segment(p, line[i - 1], line[i]));
  return best;
}

Polyline densify(const Polyline& line, double spacing) {
  if (line.size() < 2 || !(spacing > 0)) return line;
  Polyline out;
  out.push_back(line[0]);
  for (size_t i = 1; i < line.size(); ++i) {
    const Vec3 a = line[i - 1], b = line[i];
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
    for (int s = 1; s <= pieces; ++s) out.push_back(a + (b - a) * (double(s) / pieces));
  }
  return out;
}

Polyline reversed(const Polyline& line) { return Polyline(line.rbegin(), line.rend()); }

}  // namespace ropenet
