// Tied-net balance at a knot: analytic cases on a flat surface (normal +z).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ropenet/tighten/knot_balance.h"

namespace ropenet {
namespace {

Vec3 flat(double degrees) {
  const double a = degrees * M_PI / 180;
  return {std::cos(a), std::sin(a), 0};
}

KnotForces on_plane(std::vector<Vec3> directions) {
  KnotForces k;
  k.directions = std::move(directions);
  k.normal = Vec3::UnitZ();
  k.in_contact = true;
  return k;
}

TEST(KnotBalance, ACrossBalancesWithOneTension) {
  const KnotForces cross = on_plane({flat(0), flat(90), flat(180), flat(270)});
  EXPECT_NEAR(tied_balance(cross, 0, 1).residual, 0, 1e-12);
  EXPECT_EQ(tension_evenness(cross, 0, 1e-3), 1.0);
}

TEST(KnotBalance, ThreeWayStarWithADoubledRopeNeedsHalfTensions) {
  // Three ropes 120° apart cancel; a fourth along the first leaves a pull of 1 with one
  // tension. Tied, the two ropes along 0° share the pull of one: a + b = 1, so the least of
  // them can be at most half the largest.
  const KnotForces star = on_plane({flat(0), flat(120), flat(240), flat(0)});
  EXPECT_NEAR(tied_balance(star, 0, 1).residual, 1, 1e-9);
  EXPECT_LT(tied_balance(star, 0, 0.4).residual, 1e-6);
  EXPECT_GT(tied_balance(star, 0, 0.6).residual, 0.05);
  EXPECT_NEAR(tension_evenness(star, 0, 1e-4), 0.5, 0.01);
}

TEST(KnotBalance, OneSidedKnotCannotBalance) {
  const KnotForces one_sided = on_plane({flat(10), flat(60), flat(120), flat(170)});
  EXPECT_EQ(tension_evenness(one_sided, 0, 0.02), -1.0);
}

TEST(KnotBalance, FrictionHoldsASidewaysPullWithinMuTimesThePush) {
  // Ropes bent down round the knot press it into the surface (z < 0), and pull 0.2 sideways.
  const double down = -0.3;
  std::vector<Vec3> d = {Vec3(1, 0, down), Vec3(-1, 0, down), Vec3(0, 1, down), Vec3(0.2, -1, down)};
  for (Vec3& v : d) v.normalize();
  const KnotForces knot = on_plane(d);
  const Vec3 f = d[0] + d[1] + d[2] + d[3];
  const double sideways = std::hypot(f.x(), f.y()), push = -f.z();
  EXPECT_GT(tied_balance(knot, 0, 1).residual, 0.1);
  EXPECT_NEAR(tied_balance(knot, 0.5 * sideways / push, 1).residual, 0.5 * sideways, 1e-9);
  EXPECT_EQ(tied_balance(knot, 1.01 * sideways / push, 1).residual, 0.0);
}

// One tension (eq. 11): four equal pulls cancel only in opposite pairs (a rhombus), so a
// straight crossing at any angle balances frictionlessly and a kinked one does not.
TEST(KnotBalance, AtOneTensionOnlyStraightCrossingsBalanceWithoutFriction) {
  for (double angle : {30.0, 60.0, 90.0}) {
    const OneTensionBalance straight = one_tension_balance(on_plane({flat(0), flat(angle), flat(180), flat(180 + angle)}), 0);
    EXPECT_NEAR(straight.frictionless, 0, 1e-12) << angle;
    EXPECT_NEAR(straight.friction_held, 0, 1e-12) << angle;
  }
  // One rope kinked by 10°: the pull left is 2 sin(5°) of the tension, on the surface or not.
  const OneTensionBalance kinked = one_tension_balance(on_plane({flat(0), flat(90), flat(190), flat(270)}), 0.3);
  EXPECT_NEAR(kinked.frictionless, 2 * std::sin(5 * M_PI / 180), 1e-9);
  EXPECT_NEAR(kinked.friction_held, kinked.frictionless, 1e-9);  // ropes flat on the surface press nothing on
}

// A knot whose ropes all pull into one half-plane (an angular gap of π or more) has a pull
// along the surface that no push can take, and nothing presses it on for friction to hold.
TEST(KnotBalance, AKnotWhoseRopesAllPullOneWayNeverHoldsAtOneTension) {
  const KnotForces one_sided = on_plane({flat(10), flat(60), flat(120), flat(170)});
  const Vec3 pull = flat(10) + flat(60) + flat(120) + flat(170);
  const OneTensionBalance b = one_tension_balance(one_sided, 2.0);
  EXPECT_NEAR(b.frictionless, pull.norm(), 1e-9);
  EXPECT_NEAR(b.friction_held, pull.norm(), 1e-9);
}

// Ropes bent down round the knot press it on with N = −Σ uᵢ · n; a sideways pull T is held by
// friction μ exactly when T ≤ μ N, and what is left is T − μ N.
TEST(KnotBalance, AtOneTensionFrictionHoldsAKinkUpToMuTimesThePress) {
  const double down = -0.2;
  std::vector<Vec3> d = {Vec3(1, 0, down), Vec3(-1, 0.15, down), Vec3(0, 1, down), Vec3(0, -1, down)};
  for (Vec3& v : d) v.normalize();
  const Vec3 f = d[0] + d[1] + d[2] + d[3];
  const double sideways = std::hypot(f.x(), f.y()), press = -f.z();
  const KnotForces knot = on_plane(d);
  EXPECT_NEAR(one_tension_balance(knot, 0).frictionless, sideways, 1e-9);
  EXPECT_NEAR(one_tension_balance(knot, 0.5 * sideways / press).friction_held, 0.5 * sideways, 1e-9);
  EXPECT_EQ(one_tension_balance(knot, 1.01 * sideways / press).friction_held, 0.0);
}

// A knot on a box's edge: two faces under its body, normals +x and +y. Its ropes pull into the
// edge, leaning towards the +x face; both faces push at once (1 and 0.3 of the tension), which
// neither face alone, nor the push along their mean normal, can do.
TEST(KnotBalance, AtOneTensionAKnotOnAnEdgeIsPushedByBothFacesAtOnce) {
  const double h = std::sqrt(1 - 0.25 - 0.0225);
  KnotForces knot;
  knot.directions = {Vec3(0, 0, 1), Vec3(0, 0, -1), Vec3(-0.5, -0.15, h), Vec3(-0.5, -0.15, -h)};
  knot.normal = Vec3(1, 1, 0).normalized();
  knot.body_normals = {Vec3::UnitX(), Vec3::UnitY()};
  knot.in_contact = true;
  EXPECT_NEAR(one_tension_balance(knot, 0).frictionless, 0, 1e-9);
  // One rope along the edge tipped 0.4 towards +x: the ropes now also pull along the edge,
  // which no push takes; friction at both faces together (μ times what they press with) does.
  knot.directions[0] = Vec3(0.4, 0, 1).normalized();
  const Vec3 f = knot.directions[0] + knot.directions[1] + knot.directions[2] + knot.directions[3];
  ASSERT_LT(f.x(), 0);  // still into both faces
  ASSERT_LT(f.y(), 0);
  const double along = std::abs(f.z()), press = -f.x() - f.y();
  EXPECT_NEAR(one_tension_balance(knot, 0).frictionless, along, 1e-9);
  EXPECT_NEAR(one_tension_balance(knot, 0.5 * along / press).friction_held, 0.5 * along, 1e-9);
  EXPECT_EQ(one_tension_balance(knot, 1.01 * along / press).friction_held, 0.0);
}

TEST(KnotBalance, OffTheSurfaceTheTensionsMustCancel) {
  KnotForces knot = on_plane({flat(0), flat(90), flat(180), flat(270)});
  knot.directions[1] = Vec3(0, 0.6, 0.8);
  knot.in_contact = false;
  EXPECT_GT(tied_balance(knot, 0.3, 0.25).residual, 0.1);  // nothing cancels the +z pull
  EXPECT_LT(tied_balance(knot, 0.3, 0).residual, 1e-3);   // unless that rope may go slack
}

TEST(KnotBalance, TouchingKnotsPushBack) {
  // All pull towards +x, where another knot touches this one: it takes the pull.
  KnotForces knot = on_plane({flat(0), flat(30), flat(-30), flat(180)});
  EXPECT_GT(tied_balance(knot, 0, 1).residual, 0.5);
  knot.touching = {flat(0)};
  EXPECT_LT(tied_balance(knot, 0, 1).residual, 1e-9);
}

// Allowing lower tensions can only help: a knot balanced at some ratio is balanced at every
// lower one, so its evenness is at least that ratio. Knots on an edge of the object (two faces
// under the body, four push directions) drawn at random, each rope bending over the edge.
TEST(KnotBalance, LowerTensionRatiosNeverBalanceWorse) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int balanced_at_quarter = 0;
  for (int trial = 0; trial < 400; ++trial) {
    KnotForces k;
    k.normal = Vec3(0, 0.3 * u(rng), 1).normalized();
    k.body_normals = {Vec3(1, 0, 0.2 * u(rng)).normalized(), Vec3(0, 0, 1)};
    k.in_contact = true;
    for (int i = 0; i < 4; ++i) k.directions.push_back(Vec3(u(rng), u(rng), 0.5 * u(rng)).normalized());
    const double at_quarter = tied_balance(k, 0.3, 0.25).residual;
    EXPECT_LE(tied_balance(k, 0.3, 0.0).residual, at_quarter + 1e-6) << trial;
    if (at_quarter <= 0.02) {
      ++balanced_at_quarter;
      EXPECT_GE(tension_evenness(k, 0.3, 0.02), 0.25 - 1e-3) << trial;
    }
  }
  EXPECT_GT(balanced_at_quarter, 20);  // the draw does reach balanced knots
}

}  // namespace
}  // namespace ropenet
