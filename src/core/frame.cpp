#include "ropenet/core/frame.h"

namespace ropenet {

Frame frame_of_box(const Box3& box) {
  Frame frame;
  if (box.empty()) return frame;
  frame.center = box.center();
  const double side = box.extent().maxCoeff();
  frame.scale = side > 0 ? 1.0 / side : 1.0;
  return frame;
}

TriMesh to_unit_frame(const TriMesh& mesh, const Frame& frame) {
  TriMesh out = mesh;
  for (int v = 0; v < out.num_vertices(); ++v) out.V.row(v) = frame.to_unit(mesh.vertex(v));
  return out;
}

TriMesh to_model_frame(const TriMesh& mesh, const Frame& frame) {
  TriMesh out = mesh;
  for (int v = 0; v < out.num_vertices(); ++v) out.V.row(v) = frame.to_model(mesh.vertex(v));
  return out;
}

}  // namespace ropenet
