// Output format ropenet-1 (DESIGN §4): ropenet.json, surface.obj, net.obj, written to a
// temporary folder next to the target and renamed into place, so a failure leaves nothing
// half-written; and the reader that `ropenet validate` uses.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ropenet/core/frame.h"
#include "ropenet/core/hoist_plan.h"
#include "ropenet/core/mesh.h"
#include "ropenet/core/rope_graph.h"
#include "ropenet/pipeline.h"

namespace ropenet {

constexpr const char* kFormatName = "ropenet-1";

/// Names of every file ropenet may write into a result folder.
const std::vector<std::string>& result_file_names();

/// ropenet.json text for a run (model units).
std::string result_to_json(const RunResult& result);

/// Writes the result folder `dir` atomically. An existing `dir` is replaced only if it is empty
/// or holds nothing but ropenet's own files; otherwise OutputError (nothing the user made is
/// overwritten).
void write_result_folder(const RunResult& result, const std::string& dir);

/// A written result, read back (model units as in the files).
struct LoadedResult {
  std::string dir;
  std::string format;
  std::vector<std::string> completed;  ///< "completed_stages"
  Frame frame;
  Vec3 up = Vec3(0, 0, 1);
  double meters_per_unit = 1;
  TriMesh surface;                      ///< from surface.obj
  RopeGraph graph;                      ///< nodes, edges, rotation, circuit
  bool has_rotation = false;
  bool has_circuit = false;
  /// Circuit steps (0-based) on an edge whose two ends are one knot that give no "forward": the
  /// way they walk it cannot be told from "from" and "to" (elsewhere it is inferred).
  std::vector<int> undirected_loop_steps;
  std::optional<HoistPlan> hoist;
  std::optional<double> rope_diameter_m;
  double friction = 0;              ///< tightening's μ (0: frictionless balance)
  double knot_size_unit = 0;        ///< tightening's knot size (0: read directions at once)
  double tension_ratio = 1;         ///< tied-net balance: least tension over the largest at a knot
  double min_edge_length_unit = 0;  ///< edges this short (× kTouchBand) are knots touching
  double rope_radius_unit = 0;      ///< the rope's radius
  double clearance_unit = 0;        ///< the centre line's clearance from the surface (≥ the radius)

  bool completed_stage(const std::string& stage) const;
};
/// Reads ropenet.json and surface.obj of a result folder. Throws InputError naming the file.
LoadedResult load_result_folder(const std::string& dir);

}  // namespace ropenet
