// Built-in objects made in code (no files): primitives for tests and objects with branches and
// handles for the demo. Each is a closed, outward-oriented, 2-manifold triangle mesh in metres.
#pragma once

#include <string>
#include <vector>

#include "ropenet/core/mesh.h"

namespace ropenet {

struct ShapeInfo {
  std::string name;         ///< as in `ropenet run shape:NAME`
  std::string description;  ///< one line for `ropenet shapes`
};

/// Every built-in object, in a fixed order.
std::vector<ShapeInfo> list_shapes();
/// The name `ropenet demo` uses.
std::string demo_shape_name();
/// Builds the named object; throws std::invalid_argument for an unknown name.
TriMesh make_shape(const std::string& name);

}  // namespace ropenet
