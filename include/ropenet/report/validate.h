// `ropenet validate`: re-checks every invariant of DESIGN §6 on a written result, from the
// files alone (rotation from the geometry, not only from the file).
#pragma once

#include <string>
#include <vector>

#include "ropenet/report/result_io.h"

namespace ropenet {

struct ValidationOptions {
  double join_tol_unit = 1e-6;         ///< polyline ends vs their knots (unit frame)
  double penetration_tol_unit = 1e-3;  ///< DESIGN §6: no rope point deeper inside than this
  double sample_spacing_unit = 2e-3;   ///< rope sampled at least this densely for penetration
  double on_surface_unit = 2e-3;       ///< a knot this close to the surface touches it
  double tangent_reach_unit = 0.01;    ///< arc length over which a leaving direction is read
  double balance_tol = 0.05;           ///< |Σ unit tangents| (tangential part on the surface)
  /// The one-tension rule's own tolerance, the run's (TightenOptions::residual_tol): a knot
  /// holds when its friction-held residual is within it, as the run judges (the run's
  /// residuals and these agree to 1e-6 on the corpus).
  double one_tension_tol = TightenOptions{}.residual_tol;
  double straight_tol = 0.02;          ///< off-surface polyline points: 1 − cos(turn) bound
  double anchor_on_net_tol_unit = 1e-3;
  double angle_tol = 1e-6;             ///< radians, hoist angle ranges
  double vertical_plane_tol = 1e-3;    ///< |normal of the sling plane · up|
  double hook_balance_rel = 1e-6;      ///< |Σ sling forces + weight| / weight
};

struct ValidationCheck {
  enum class Status { kPass, kFail, kSkip };
  std::string name;
  Status status = Status::kPass;
  std::string detail;
};

struct ValidationReport {
  std::vector<ValidationCheck> checks;
  bool ok() const;
  /// One line per check: "PASS degree  every knot has 4 rope edges (12 knots)".
  std::string text() const;
};

ValidationReport validate_result(const LoadedResult& result, const ValidationOptions& options = {});

}  // namespace ropenet
