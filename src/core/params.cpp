#include "ropenet/core/params.h"

namespace ropenet {

const char* stage_name(Stage stage) {
  switch (stage) {
    case Stage::kIntake: return "intake";
    case Stage::kLoops: return "loops";
    case Stage::kField: return "field";
    case Stage::kCurves: return "curves";
    case Stage::kSelect: return "select";
    case Stage::kTighten: return "tighten";
    case Stage::kHoist: return "hoist";
    case Stage::kAssembly: return "assembly";
  }
  return "?";
}

std::optional<Stage> parse_stage(const std::string& name) {
  for (Stage s : kAllStages)
    if (name == stage_name(s)) return s;
  return std::nullopt;
}

}  // namespace ropenet
