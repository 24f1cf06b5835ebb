// Candidate anchor pairs of a bridle hitch (paper §5.2, Fig. 18): points on the net that see
// the lift point, above the centre of gravity, with the rigging angles of the standard.
#pragma once

#include <array>
#include <vector>

#include "ropenet/core/aabb_tree.h"
#include "ropenet/core/rope_graph.h"

namespace ropenet {

/// A point on the net: on edge `edge`, at arc length `arc` from its ends[0].
struct NetPoint {
  Vec3 position = Vec3::Zero();
  int edge = -1;
  double arc = 0;
  Vec3 tangent = Vec3::Zero();  ///< unit, along the edge
  int knot = -1;                ///< the knot itself, if the point is one (then arc is 0 or the length)
};

struct AnchorPair {
  std::array<NetPoint, 2> anchors;
  std::array<double, 2> sling_angle{0, 0};  ///< each sling's angle to the horizontal, radians
  double apex_angle = 0;                    ///< angle between the slings at the lift point
  /// The vertical the object hangs along from this pair, in the object's frame: a hook balances
  /// two slings only in their own plane, and the object turns until its centre of gravity is
  /// in that plane too. The object's up where the pair is in one vertical plane with the plumb
  /// line; else up turned the least way into the plane through the anchors and the centre of
  /// gravity. The angles above are measured from it, and the hook (`lift`) is on it.
  Vec3 up = Vec3::UnitZ();
  Vec3 lift = Vec3::Zero();
  double tilt = 0;  ///< angle between `up` and the object's up, radians
};

struct CandidateOptions {
  double step = 0.001;            ///< sampling along the net (unit frame, the paper's value)
  double end_margin = 0.02;       ///< no anchor this close (arc length) to a knot
  double min_sling_angle = M_PI / 4, max_sling_angle = M_PI / 3;
  double min_apex_angle = M_PI / 3, max_apex_angle = M_PI / 2;
  /// The most a pair may tilt the object from level as it hangs (a lift-plan tolerance, not a
  /// standard's figure): past it the pair is not offered.
  double max_tilt = 5 * M_PI / 180;
};

struct CandidateSet {
  int samples = 0;                ///< points sampled on the net
  std::vector<NetPoint> anchors;  ///< those that qualify on their own
  std::vector<AnchorPair> pairs;
};

/// The bridle's geometry. Knots are candidates too (a sling tied to a knot). A hook balances two
/// slings only in their own plane, and the object hangs with its centre of gravity in it. Each
/// sampled anchor therefore takes as partners the exact points where the net crosses the
/// vertical plane through it and the plumb line, on the far side (the object hangs level; every
/// pair is found once, from the anchor on one half of the compass). Where that gives no pair at
/// all, each anchor takes on every edge the partner whose pair tilts the object least, if within
/// max_tilt (a rope that runs in the plane, or beside it: a loop round the object that misses
/// the plumb line): a level lift where there is one. Such a pair's hook is at the lift point's distance from the centre of gravity along
/// its tilted vertical.
CandidateSet find_anchor_pairs(const RopeGraph& net, const TriangleTree& object, const Vec3& center_of_gravity,
                               const Vec3& lift_point, const Vec3& up, const CandidateOptions& options = {});

/// Whether `net` carries rope where a bridle can take it: an anchor pair of find_anchor_pairs
/// for a lift point at one of `heights` above `top` (the object's highest point along `up`) on
/// the plumb line through the centre of gravity. The cage is chosen with it (decision 054).
bool offers_anchor_pair(const RopeGraph& net, const TriangleTree& object, const Vec3& center_of_gravity,
                        const Vec3& up, double top, const std::vector<double>& heights,
                        const CandidateOptions& options = {});

}  // namespace ropenet
