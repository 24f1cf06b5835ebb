// A polygon soup as the mesh readers return it (read_mesh.h) and repair takes it (repair.h):
// plain data, apart from the readers so that they and their entry point need not include each other.
#pragma once

#include <string>
#include <vector>

#include "ropenet/core/vec3.h"

namespace ropenet {

/// A polygon soup as read from a file: positions and polygons (0-based indices, ≥ 3 each).
struct RawMesh {
  std::vector<Vec3> points;               ///< every vertex of the file, in order
  std::vector<std::vector<int>> polygons; ///< faces as read (triangles or larger polygons)
  std::string format;                     ///< "obj", "off", "ply", "stl" or "shape"
  std::string source;                     ///< file name or "shape:NAME", for messages
};

}  // namespace ropenet
