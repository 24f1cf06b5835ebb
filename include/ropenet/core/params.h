// Options of a whole run (the CLI's flags, DESIGN §5) and the pipeline's stage names.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "ropenet/core/mesh.h"

namespace ropenet {

/// Pipeline stages in order (DESIGN §1).
enum class Stage { kIntake, kLoops, kField, kCurves, kSelect, kTighten, kHoist, kAssembly };

constexpr std::array<Stage, 8> kAllStages = {Stage::kIntake,  Stage::kLoops,   Stage::kField,
                                             Stage::kCurves,  Stage::kSelect,  Stage::kTighten,
                                             Stage::kHoist,   Stage::kAssembly};

const char* stage_name(Stage stage);
std::optional<Stage> parse_stage(const std::string& name);

/// Everything a run can be told. Defaults are the paper's values or DESIGN's.
struct RunOptions {
  Vec3 up = Vec3(0, 0, 1);               ///< vertical axis of the object, model frame, unit
  std::optional<double> height_m;        ///< physical height along `up`; 1 m if neither is given
  std::optional<double> unit_m;          ///< metres per model unit (instead of height_m)
  std::optional<double> mass_kg;         ///< object mass; else density × volume
  double density_kg_m3 = 2000.0;         ///< stone
  std::string material = "nylon";        ///< rope material (hoist stage)
  double rope_diameter_mm = 10.0;        ///< rope diameter
  double lift_height = 0.3;              ///< lift point above the object's top, unit frame (§5.2)
  double friction = 0.3;                 ///< μ between knots and the object (tighten, hoist)
  double design_factor = 5.0;            ///< working load limit = breaking force × knot efficiency / this
  double knot_efficiency = 0.5;          ///< share of a rope's breaking force a knot keeps
  int k1 = 2;                            ///< eq. (7): min curves per ending-loop side
  int k2 = 3;                            ///< eq. (7): max curves per ending-loop side
  std::uint64_t seed = 1;                ///< drives every random choice
  int threads = 0;                       ///< 0 = all hardware threads
  int target_faces = 20000;              ///< remeshing target (faces)
  /// Inputs with more polygons are refused (bad input) before any work: larger files are
  /// simplified to target_faces by the remeshing, but reading and cleaning them first costs
  /// memory in proportion (about 0.5 kB per face).
  long max_input_faces = 5000000;
  /// Branch-and-bound subproblems per solve of the curve selection (a count, not a time, so
  /// the net does not depend on the machine). A repair try that makes the net again around
  /// reinforcement loops uses reinforcement_node_limit instead: such a try is only kept if it
  /// plans better, so it need not be solved as far as the first net.
  long selection_node_limit = 10000;
  long reinforcement_node_limit = 2000;
  /// One selection's solves together, in simplex iterations × program size (variables + rows)
  /// (`--selection-work`; 0: no bound but the nodes and rounds). Once spent the selection gives
  /// no net and the repair's cage is tried: a program of thousands of curves spends seconds a
  /// node. The default is about 20 s of solving on the development machine (~4.6 million a
  /// second, measured on a program of 2,134 curves and 1,290 rows).
  double selection_work_budget = 1e8;
  /// Repair tries in all (docs/method/repair.md): nets chosen again without the curves or key
  /// loops through knots that do not settle, and reinforcement loops where no plan is safe.
  /// Each try runs the selection or the tightening and the stages after it again. 0: none.
  int repair_budget = 20;
  /// Surface queries (core/work_meter.h) the repair's tries may make in all; once spent, no try
  /// is begun and the best net so far stands (or none is written, with the reason). Counted in
  /// work, not seconds, so a run ends the same way on every machine. 0: no bound but the tries.
  /// The default is about 35 s of tries on the development machine (2 cores, ~1.8 million
  /// queries a second), so a run with its first net made in 20 s ends within the 60 s target.
  long long repair_work_budget = 60000000;
  int sdf_clusters = 5;                  ///< paper §4.1: k, SDF levels of the segmentation
  double sdf_smoothing = 0.26;           ///< graph-cut smoothing λ of the segmentation
  std::optional<double> envelope;        ///< force the alpha wrap with this alpha (unit frame)
  Stage stop_after = Stage::kAssembly;   ///< write what exists after this stage and stop
  bool keep_intermediate = false;        ///< keep key loops / curves in ropenet.json
};

}  // namespace ropenet
