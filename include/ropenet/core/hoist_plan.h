// A hoisting plan (paper §5.2, Fig. 18): a lift point on the plumb line through the centre of
// gravity, two anchors on the net, sling and edge tensions, stresses against the material.
#pragma once

#include <array>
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
};

/// Standard gravity, m/s².
constexpr double kGravity = 9.80665;

}  // namespace ropenet
