// The pipeline orchestrator: the one place that knows the order of the stages (DESIGN §1),
// times each, reports progress, and stops after the stage the user asked for. A stage that is
// not built yet stops the run with NotImplementedError — never a made-up net.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ropenet/assembly/instructions.h"
#include "ropenet/core/hoist_plan.h"
#include "ropenet/core/params.h"
#include "ropenet/core/progress.h"
#include "ropenet/core/rope_graph.h"
#include "ropenet/intake/intake.h"
#include "ropenet/intake/read_mesh.h"
#include "ropenet/intake/rope_size.h"
#include "ropenet/field/cross_field.h"
#include "ropenet/hoist/plan.h"
#include "ropenet/loops/key_loops.h"
#include "ropenet/network/select_curves.h"
#include "ropenet/repair/repair.h"
#include "ropenet/tighten/tighten.h"
#include "ropenet/trace/assistant_curves.h"

namespace ropenet {

struct StageTiming {
  std::string stage;
  double seconds = 0;
};

/// Figures of merit of a net (paper §6.2); empty until the stage that measures them has run.
struct NetMetrics {
  std::optional<double> tightness;             ///< eq. (14)
  std::optional<double> stress_sum;            ///< eq. (13) at the chosen plan
  std::optional<double> max_penetration_unit;  ///< deepest rope point inside the object
  std::optional<double> max_knot_residual;     ///< force-balance residual after tightening
};

/// Everything a run produced, in the unit frame (the writer converts to model units).
struct RunResult {
  std::string input_path;              ///< as given, or "shape:NAME"
  RunOptions options;                  ///< as used
  IntakeResult intake;                 ///< surface, frame, units, mass
  std::optional<KeyLoopsResult> loops; ///< key loops (unit frame) once that stage has run
  std::optional<CrossField> field;     ///< the cross field on the surface's faces
  std::optional<TraceResult> curves;   ///< assistant curves (unit frame)
  std::optional<SelectStats> selection;  ///< figures of the curve selection
  std::vector<int> selected_curves;    ///< trace indices of the assistant curves in the net
  std::vector<Attempt> attempts;       ///< every repair try, in order (kept or not)
  std::optional<TightenStats> tightening;  ///< figures of the tightening
  std::vector<Stage> completed;        ///< stages run to the end, in order
  std::optional<RopeGraph> net;        ///< the rope net once a stage has built one
  std::optional<HoistPlan> hoist;      ///< the hoisting plan once planned
  std::optional<HoistStats> hoist_stats;  ///< figures of the hoist planning
  std::optional<AssemblyGuide> assembly;  ///< the rope's steps once assembled
  NetMetrics metrics;
  std::vector<StageTiming> timings;    ///< per completed stage
  double total_seconds = 0;
};

/// Reads `path` ("shape:NAME" builds a built-in object). Throws InputError.
RawMesh load_input(const std::string& path);

/// Runs the stages up to options.stop_after. Throws Error subclasses (see core/errors.h).
RunResult run_pipeline(const RawMesh& input, const std::string& input_path,
                       const RunOptions& options, Progress* progress = nullptr);

}  // namespace ropenet
