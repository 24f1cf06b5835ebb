// Tied-net balance at a knot: analytic cases on a flat surface (normal +z).
#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace ropenet
