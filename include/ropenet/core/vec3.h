// Vec3, the one 3-vector type of ropenet (Eigen's, in double precision), in a header of its own
// so that plain-data headers can name it without the mesh.
#pragma once

#include <Eigen/Core>

namespace ropenet {

using Vec3 = Eigen::Vector3d;

}  // namespace ropenet
