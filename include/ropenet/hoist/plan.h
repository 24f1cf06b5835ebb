// The hoist plan (paper §5.2, eqs. 12–13): for every candidate anchor pair, the cable statics
// of the net holding the object's weight; the plan is the pair whose edges all stay under the
// material's limit with the least Σ stress × length.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ropenet/core/hoist_plan.h"
#include "ropenet/core/mesh.h"
#include "ropenet/core/rope_graph.h"
#include "ropenet/hoist/candidates.h"
#include "ropenet/hoist/materials.h"

namespace ropenet {

struct HoistOptions {
  std::string material = "nylon";
  double rope_diameter_m = 0.01;
  double design_factor = kDefaultDesignFactor;  ///< working load = breaking force / this
  double lift_height = 0.3;       ///< lift point above the object's top (unit frame, paper §5.2)
  /// Heights tried in turn when no pair meets the rigging rules or the limit at the first:
  /// slings can be cut to any length.
  std::vector<double> other_heights = {0.2, 0.1, 0.05, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0};
  double friction = 0.3;          ///< μ between the rope (knots, anchors, edges) and the object
  double statics_spacing = 0.1;   ///< unit frame: rope points of the statics along each edge
  bool form_finding = true;       ///< find the loaded shape where the unmoved net cannot hold
  /// Unheld pairs lifted at most, the closest to balance first, at a height where no pair the
  /// unmoved net holds is safe.
  int max_pairs_form_found = 32;
  /// The best pairs the unmoved net holds are form-found too, and judged on their loaded shape
  /// where it holds: at most this many per lift height.
  int refined_pairs = 10;
  /// At a height where no pair is safe, the pairs that neither the unmoved nor the lifted net
  /// holds, closest to balance first, are slid (the whole net on a frictionless object; 30–300
  /// ms each): the first two, and up to this many in all where one of those holds ...
  int slid_pairs = 8;
  /// ... or, where neither does, on in fours until one holds: at most this many per height (at
  /// most two of a family a round, and none of a family whose first three stalled far).
  int max_slid_pairs = 24;
  double rope_radius = 0.005;     ///< unit frame: contact is within this + 1e-3 of the surface
  double meters_per_unit = 1;     ///< metres per unit-frame length
  int threads = 0;                ///< for the pairs' statics (0: all cores); the plan does not depend on it
  int max_pairs_solved = 500;     ///< pairs solved at most, over all heights (an even thinning)
  /// Solve a height's pairs coarse to fine (every 4th first, then around the best safe ones;
  /// the rest only where none is safe); false: every pair of the even thinning.
  bool coarse_to_fine = true;
  CandidateOptions candidates;
};

struct HoistStats {
  std::vector<double> heights_tried;  ///< unit frame, in order
  double lift_height = 0;             ///< the one used
  int samples = 0, candidate_anchors = 0, candidate_pairs = 0;
  int solved_pairs = 0, feasible_pairs = 0, safe_pairs = 0;
  int form_found_pairs = 0;  ///< pairs the unmoved net could not hold whose loaded shape was found
  int refined_pairs = 0;     ///< of the best pairs the unmoved net holds, those judged on their loaded shape
  int slid_pairs = 0;        ///< pairs whose whole net was slid into its loaded shape
  int slid_held = 0;         ///< of those, the ones that hold
  double median_pair_ms = 0, pairs_per_second = 0;
  double stress_limit_pa = 0, working_stress_pa = 0;  ///< λ, and breaking stress / design factor
  double working_load_n = 0;                          ///< per rope
  double max_stress_ratio = 0;        ///< chosen plan's max stress / λ
  double max_knot_residual = 0;       ///< worst node imbalance at the plan, / weight
  bool chosen_form_found = false;     ///< the plan's statics is on the form-found net, not the unmoved one
  bool chosen_slid = false;           ///< ... on the whole net slid into its loaded shape
  double stress_sum = 0;              ///< eq. (13), Pa·m
  double seconds = 0;
  /// Where the time went: the unmoved net's statics of every pair, the lifted forms of the
  /// unheld ones, the refined leaders, the slides, the leveling of the chosen hook.
  double unmoved_seconds = 0, lifted_seconds = 0, refined_seconds = 0, slid_seconds = 0, leveled_seconds = 0;
  /// Where no pair holds: the pair that came closest to balance, what it left unbalanced (/
  /// weight) and where (unit frame; the knot, or -1).
  bool none_held = false;
  double closest_residual = 0;
  Vec3 closest_slip_point = Vec3::Zero();
  int closest_slip_knot = -1;
};

struct HoistResult {
  HoistPlan plan;   ///< `valid` says whether it keeps every edge under the limit
  HoistStats stats;
  bool found = false;  ///< some pair was solved (plan holds its figures even if not valid)
};

/// The statics of one pair: sling and edge tensions (newtons) for a weight `weight_n`.
struct PairStatics {
  bool feasible = false;
  std::array<double, 2> sling_tension{0, 0};
  std::vector<std::array<double, 2>> edge_tension;  ///< per edge, at its ends[0] and ends[1] sides
  std::vector<double> edge_max_tension;
  double max_residual = 0;  ///< newtons
  /// Where the balance fails most (the node of max_residual; unit frame), and the knot that is
  /// (-1: a rope point or an anchor). Set where the pair does not hold.
  Vec3 slip_point = Vec3::Zero();
  int slip_knot = -1;
  /// A slide that did not settle: the least residual of its last round (newtons; 0 otherwise).
  double slide_stalled_at = 0;
  int iterations = 0;
  bool form_found = false;     ///< the loaded shape was sought (the unmoved net could not hold, or refining)
  bool on_found_form = false;  ///< these figures are the form-found net's, not the unmoved one's
  bool slid = false;  ///< ... of the whole net slid into its loaded shape
  /// On a found form (the slings tied to a hook that the weight pulls up), where the hook and the
  /// anchors are then.

  Vec3 loaded_hook = Vec3::Zero();
  std::array<Vec3, 2> loaded_anchors{Vec3::Zero(), Vec3::Zero()};
  /// Each sling's length as cut, unloaded (unit frame): lift point to anchor, less what it was
  /// shortened by to level the object.
  std::array<double, 2> sling_length{0, 0};
  double qp_penalty = 0;  ///< the unmoved net's QP: the elastic penalty that solved it (0: none)
};

/// Solves the statics of `net` lifted at `pair` from `lift_point` (unit frame).
PairStatics solve_pair_statics(const TriMesh& surface, const RopeGraph& net, const AnchorPair& pair,
                               const Vec3& lift_point, const Vec3& up, double weight_n, const HoistOptions& options);

/// Where the plumb line through the centre of gravity enters the object from above: the top of
/// the object over its centre of gravity. A net with no rope there may have no anchors on one
/// side of the plumb line; a loop through this point crosses it on both. None if the line
/// misses the object (a ring lifted through its hole).
std::optional<Vec3> top_on_plumb_line(const TriMesh& surface, const Vec3& center_of_gravity, const Vec3& up);

/// Plans the hoist of `net` on `surface` (unit frame). Throws UsageError for an unknown material.
HoistResult plan_hoist(const TriMesh& surface, const RopeGraph& net, const Vec3& center_of_gravity, const Vec3& up,
                       double mass_kg, const HoistOptions& options);

}  // namespace ropenet
