// The hanging object's tilt (ropenet/core/hoist_plan.h).
#include "ropenet/core/hoist_plan.h"

#include <cmath>

namespace ropenet {

double hanging_tilt(const Vec3& hook, const Vec3& center_of_gravity, const Vec3& up) {
  const Vec3 u = up.normalized(), d = hook - center_of_gravity;
  return std::atan2((d - d.dot(u) * u).norm(), d.dot(u));
}

}  // namespace ropenet
