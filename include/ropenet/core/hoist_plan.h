// A hoisting plan (paper §5.2, Fig. 18): a lift point on the plumb line through the centre of
// gravity, two anchors on the net, sling and edge tensions, stresses against the material.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "ropenet/core/mesh.h"

namespace ropenet {

struct HoistAnchor {
  Vec3 position = Vec3::Zero();  ///< on the net
  int edge = -1;                 ///< rope edge the anchor lies on
};

struct RopeMaterial {
  std::string name = "nylon";
  double diameter_m = 0.01;
  double yield_pa = 5.48e7;  ///< stress limit λ (paper §5.2)
};

struct HoistPlan {
  Vec3 lift_point = Vec3::Zero();
  /// The vertical the object hangs along from the anchors, in its own frame (unit), and the
  /// hook (lift_point) is on it above the centre of gravity: the object's up, or up turned the
  /// least way into the plane of the slings where that plane misses the plumb line (the object
  /// hangs tilted by tilt_deg so that its centre of gravity is in that plane). Written as
  /// gravity_direction, its opposite.
  Vec3 vertical = Vec3::UnitZ();
  Vec3 center_of_gravity = Vec3::Zero();
  double mass_kg = 0;
  std::array<HoistAnchor, 2> anchors;
  std::array<double, 2> sling_tension_n{0, 0};
  std::vector<std::array<double, 2>> edge_tension_n;  ///< per edge: at end 0, at end 1
  std::vector<double> edge_stress_pa;                 ///< per edge: the larger of its stresses
  RopeMaterial material;
  double max_stress_pa = 0;
  bool valid = false;
  int reinforcement_rounds = 0;
  /// Of those, the rounds whose loops were tied into the net as it stood (a knot where each
  /// crosses a rope) instead of the net being made again around them.
  int reinforcement_tied_in = 0;
  /// Where the statics is of the whole net slid into its loaded shape: the hook and the anchors
  /// there. The slings' tensions balance the weight along those; the hook is off the plumb line
  /// by as much as the object will tilt when it hangs.
  bool loaded_shape = false;
  Vec3 loaded_hook = Vec3::Zero();
  std::array<Vec3, 2> loaded_anchors{Vec3::Zero(), Vec3::Zero()};
  /// How far the object hangs from level: the angle between `vertical` and its up, or where
  /// the statics is of the loaded shape, see hanging_tilt.
  double tilt_deg = 0;
  /// The tilt with both slings cut to reach the lift point, where one was cut shorter to level
  /// the object (then tilt_deg is what is left); 0 if neither was.
  double unleveled_tilt_deg = 0;
  /// Each sling's length as cut, unloaded, in metres: to the lift point, less any leveling cut.
  std::array<double, 2> sling_length_m{0, 0};
};

/// False where no anchor pair holds the net: the plan is only its centre of gravity, mass and
/// material (its anchors' edges are −1).
inline bool plan_has_anchors(const HoistPlan& plan) { return plan.anchors[0].edge >= 0 && plan.anchors[1].edge >= 0; }

/// The object's tilt when it hangs from a hook at `hook` (radians): the angle at the centre of
/// gravity between the vertical and the hook.
double hanging_tilt(const Vec3& hook, const Vec3& center_of_gravity, const Vec3& up);

/// Standard gravity, m/s².
constexpr double kGravity = 9.80665;

}  // namespace ropenet
