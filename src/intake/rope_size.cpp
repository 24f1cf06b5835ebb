// The rope's size in the unit frame (rope_size.h).
#include "ropenet/intake/rope_size.h"

#include <algorithm>

namespace ropenet {

double rope_radius_unit(const IntakeResult& intake, const RunOptions& options) {
  const double radius_m = options.rope_diameter_mm / 2000.0;
  return radius_m / intake.meters_per_unit * intake.frame.scale;
}

double rope_clearance_unit(const IntakeResult& intake, const RunOptions& options) {
  return std::max(rope_radius_unit(intake, options), kClearanceFloor * mean_edge_length(intake.surface));
}

}  // namespace ropenet
