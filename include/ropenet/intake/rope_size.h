// The rope's size in the unit frame: its radius from the run's diameter and the intake's units,
// and the clearance its centre line keeps from the surface (DESIGN §3, "Tighten").
#pragma once

#include "ropenet/core/params.h"
#include "ropenet/intake/intake.h"

namespace ropenet {

/// The rope's radius in the unit frame.
double rope_radius_unit(const IntakeResult& intake, const RunOptions& options);

/// The clearance the rope's centre line keeps from the surface (unit frame): the rope's radius,
/// but at least kClearanceFloor of the surface's mean edge length. A rope much thinner than the
/// mesh's triangles cannot be drawn closer than the sag of its chords across them: dragged, its
/// chords cut the surface between their points, and no knot can move.
double rope_clearance_unit(const IntakeResult& intake, const RunOptions& options);
inline constexpr double kClearanceFloor = 0.2;

}  // namespace ropenet
