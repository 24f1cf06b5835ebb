// Form-finding of the part of a net that a hoist lifts off the object (DESIGN §3 "Hoist plan";
// replaces the paper's FEM of §5.2 where the fixed-geometry statics cannot hold): the net's
// ropes are elastic, tension-only, unstretched at their tightened lengths; nodes on the object
// stay where they are (friction holds them; the QP checks that afterwards) until the ropes to
// lifted nodes pull them off, and the lifted nodes go where the elastic net balances the slings.
// Private to the hoist stage.
#pragma once

#include <vector>

#include "ropenet/core/signed_distance.h"
#include "ropenet/hoist/cable_statics.h"

namespace ropenet::detail {

struct FormFindingOptions {
  double axial_stiffness = 1;  // EA of the rope, newtons
  double clearance = 0;        // the rope's centre line keeps this far from the surface
  double friction = 0.3;       // for the contact of a node that lands on the object
  double step = 0.05;          // largest move of a node per Newton step, unit frame
  int max_rounds = 24;         // of freeing and landing nodes
  // Every node may move, sliding on the object without friction (the object pushes only along
  // its normal); the nodes that end up pressing on it then take friction pyramids there.
  bool sliding = false;
};

struct FormFindingStats {
  int freed = 0;       // nodes pulled off the object
  int landed = 0;      // lifted nodes that came down on it again
  int rounds = 0;
  int newton_steps = 0;
  bool converged = false;
  /// A slide that did not settle: the least largest residual of its last round (newtons), the
  /// floor it stalled at.
  double stalled_at = 0;
};

/// Moves the free nodes of `network` (no contact, not fixed) and those the ropes pull off the
/// object to where the elastic net balances: member m unstretched at `rest[m]`, stiffness
/// EA / rest[m], pulling only when stretched. Updates `positions`, the members' directions and
/// the contact of nodes that are freed (none) or land (a friction pyramid at the surface).
/// Returns false if the balance was not found (the pair is then judged on the unmoved net).
bool find_lifted_form(const SurfaceDistance& distance, const FormFindingOptions& options, const std::vector<double>& rest,
                      CableNetwork& network, std::vector<Vec3>& positions, FormFindingStats* stats = nullptr);

}  // namespace ropenet::detail
