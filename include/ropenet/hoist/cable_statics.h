// Cable statics of a rope net holding an object (replaces the paper's FEM of §5.2). The
// geometry is the tightened net's, fixed; the unknowns are one tension per rope member and the
// contact forces. Ropes only pull (t ≥ 0), the object only pushes, within a friction cone;
// every free node balances. The tensions are statically indeterminate, so the solution is the
// one of least complementary energy Σ t² L / (2 EA) (Castigliano / Menabrea): a convex QP. (Of
// contact forces that balance alike it takes the least: a millionth of a rope's compliance on
// each, so that squeezing a node from two sides is not free; src/hoist/cable_statics.cpp.)
#pragma once

#include <vector>

#include "ropenet/core/mesh.h"

namespace ropenet {

/// A point where members meet: a knot, an anchor, a rope point on the surface, a hook.
struct CableNode {
  /// Directions of the forces the object can exert on the node; any non-negative combination
  /// of them is allowed (a friction pyramid, or one normal without friction). Empty = free.
  std::vector<Vec3> reactions;
  Vec3 load = Vec3::Zero();  ///< external force on the node
  bool fixed = false;        ///< a support: its balance is not asked for
};

/// A straight-in-force piece of rope between two nodes with one tension along it.
struct CableMember {
  int a = -1, b = -1;
  Vec3 direction_at_a = Vec3::Zero();  ///< unit: the way the rope pulls node a
  Vec3 direction_at_b = Vec3::Zero();  ///< unit: the way the rope pulls node b
  double compliance = 1;               ///< L / (EA), or anything proportional to it
};

struct CableNetwork {
  std::vector<CableNode> nodes;
  std::vector<CableMember> members;
};

/// How the statics' QP is solved: the settings a caller chooses of the QP solver's
/// (src/backends/qp/qp.h, which stays private to the backends); the rest keep their defaults.
struct CableStaticsOptions {
  double tolerance = 1e-9;  ///< relative accuracy of the optimum (forces in units of the largest load)
  /// Hints that change only how soon the answer comes: no balance is expected (the previous,
  /// similar network had none), and the elastic penalty of the QP's first run.
  bool expect_infeasible = false;
  double first_penalty = 1e4;
};

struct CableSolution {
  bool feasible = false;          ///< a balance with t ≥ 0 and contact in the cones exists
  std::vector<double> tension;    ///< per member
  double max_residual = 0;        ///< worst node imbalance |Σ forces|, in load units
  int worst_node = -1;            ///< where it is
  double energy = 0;              ///< ½ Σ t² compliance
  int iterations = 0;
  double penalty = 0;             ///< the QP's elastic penalty that solved it (QpResult::penalty)
};

/// Friction pyramid inscribed in the cone of half-angle atan μ about `normal`: four
/// generators n ± μ t₁, n ± μ t₂ with t₁ along `along` projected on the tangent plane (so
/// friction along a rope is exact); just n when μ = 0.
std::vector<Vec3> friction_pyramid(const Vec3& normal, double mu, const Vec3& along);

/// The extreme rays of the cone that `rays` span (every other one is a non-negative combination
/// of them), in their order; all of them where that cone is not pointed (a node squeezed from
/// opposite sides).
std::vector<Vec3> extreme_rays(const std::vector<Vec3>& rays);

/// Solves the statics.
CableSolution solve_cable_statics(const CableNetwork& network, const CableStaticsOptions& options = {});

/// The same on a network whose geometry was found rather than built (a form-found net): there a
/// node in the air that a rope only passes through (two members, no load, no contact) is
/// straight only to the form-finding's tolerance, and taken as it is, the few millionths of a
/// radian its rope bends by would have to balance with no tension at all. Such a node's two
/// members are solved as one rope; the solution gives each member its rope's tension.
CableSolution solve_cable_statics_of_form(const CableNetwork& network, const CableStaticsOptions& options = {});

}  // namespace ropenet
