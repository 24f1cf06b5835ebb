// The unit-box frame every stage works in: the object moved to its box centre and scaled so
// its largest side is 1 (paper §4.1, §6.2). unit = (model − center) · scale.
#pragma once

#include "ropenet/core/mesh.h"

namespace ropenet {

struct Frame {
  Vec3 center = Vec3::Zero();  ///< model-frame box centre
  double scale = 1.0;          ///< 1 / largest box side (model units)

  Vec3 to_unit(const Vec3& model) const { return (model - center) * scale; }
  Vec3 to_model(const Vec3& unit) const { return unit / scale + center; }
  double length_to_unit(double model) const { return model * scale; }
  double length_to_model(double unit) const { return unit / scale; }
};

/// The frame of a box: centre and 1 / largest side (1 for an empty or flat-zero box).
Frame frame_of_box(const Box3& box);
/// Every vertex mapped with `to_unit` (or `to_model`).
TriMesh to_unit_frame(const TriMesh& mesh, const Frame& frame);
TriMesh to_model_frame(const TriMesh& mesh, const Frame& frame);

}  // namespace ropenet
