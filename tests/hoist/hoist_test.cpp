// Hoist planning: the cable statics against closed forms (bridles, the capstan), a symmetric
// net on a sphere, the rigging rules of every candidate pair, and whole plans that `validate`
// accepts — or, built to fail, are reported.
#include <gtest/gtest.h>

#include <cmath>

#include "intake/detail/shape_revolve.h"
#include "ropenet/core/errors.h"
#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/core/text.h"
#include "ropenet/hoist/cable_statics.h"
#include "ropenet/hoist/candidates.h"
#include "ropenet/hoist/materials.h"
#include "ropenet/hoist/plan.h"
#include "backends/qp/qp.h"
#include "ropenet/intake/shapes.h"
#include "ropenet/pipeline.h"
#include "ropenet/report/result_io.h"
#include "ropenet/report/validate.h"
#include "ropenet/tighten/tighten.h"
#include "support/test_support.h"

namespace ropenet {
namespace {

// A weight W hangs from a ring held by two slings to fixed points, at angles a1, a2 above the
// horizontal, on either side.
CableSolution bridle(double weight, double a1, double a2) {
  CableNetwork net;
  net.nodes.resize(3);
  net.nodes[0].load = Vec3(0, 0, -weight);
  net.nodes[1].fixed = net.nodes[2].fixed = true;
  const Vec3 u1(std::cos(a1), 0, std::sin(a1)), u2(-std::cos(a2), 0, std::sin(a2));
  net.members.push_back({0, 1, u1, -u1, 1.0});
  net.members.push_back({0, 2, u2, -u2, 1.5});
  return solve_cable_statics(net);
}

TEST(CableStatics, SymmetricBridleCarriesHalfTheWeightOverTheSineOfItsAngle) {
  for (double angle : {M_PI / 4, M_PI / 3, 1.2}) {
    const CableSolution s = bridle(1000, angle, angle);
    ASSERT_TRUE(s.feasible);
    EXPECT_NEAR(s.tension[0], 1000 / (2 * std::sin(angle)), 1e-5);
    EXPECT_NEAR(s.tension[1], 1000 / (2 * std::sin(angle)), 1e-5);
  }
}

TEST(CableStatics, UnequalLegsShareTheWeightByTheirAngles) {
  const double a1 = 0.9, a2 = 1.3, w = 500;
  const CableSolution s = bridle(w, a1, a2);
  ASSERT_TRUE(s.feasible);
  EXPECT_NEAR(s.tension[0], w * std::cos(a2) / std::sin(a1 + a2), 1e-6);
  EXPECT_NEAR(s.tension[1], w * std::cos(a1) / std::sin(a1 + a2), 1e-6);
  EXPECT_LE(s.max_residual, 1e-6 * w);
}

TEST(CableStatics, ARopeCannotPushSoAnUpwardLoadIsInfeasible) {
  const CableSolution s = bridle(-1000, M_PI / 4, M_PI / 4);
  EXPECT_FALSE(s.feasible);
}

// A rope over a half-turn of a drum of radius 1 (n nodes on the arc, each with a friction
// pyramid), held at one end, a weight W on the other: the held end needs at least W e^{−μπ}
// (the capstan equation), and the least-energy balance uses all of the friction.
double held_tension(double mu, int n, double weight) {
  CableNetwork net;
  const int arc = n + 1;  // nodes 1..arc on the arc, 0 the held end, arc+1 the weight
  net.nodes.resize(arc + 2);
  net.nodes[0].fixed = true;
  net.nodes[arc + 1].load = Vec3(0, 0, -weight);
  std::vector<Vec3> p(arc + 2);
  p[0] = Vec3(1, 0, -1);
  p[arc + 1] = Vec3(-1, 0, -1);
  for (int i = 0; i < arc; ++i) {
    const double t = M_PI * i / n;
    p[i + 1] = Vec3(std::cos(t), 0, std::sin(t));
    net.nodes[i + 1].reactions = friction_pyramid(p[i + 1], mu, Vec3(-std::sin(t), 0, std::cos(t)));
  }
  for (int i = 0; i + 1 < static_cast<int>(p.size()); ++i) {
    const Vec3 u = (p[i + 1] - p[i]).normalized();
    net.members.push_back({i, i + 1, u, -u, (p[i + 1] - p[i]).norm()});
  }
  const CableSolution s = solve_cable_statics(net);
  EXPECT_TRUE(s.feasible);
  EXPECT_LE(s.max_residual, 1e-6 * weight);
  return s.tension.front();
}

TEST(CableStatics, AHalfTurnHoldsATensionRatioOfAtMostEToTheMuPi) {
  EXPECT_NEAR(held_tension(0, 32, 100), 100, 1e-5);  // no friction: the same tension throughout
  for (double mu : {0.1, 0.3, 0.6}) {
    SCOPED_TRACE(mu);
    const double ratio = 100 / held_tension(mu, 64, 100);
    EXPECT_LE(ratio, std::exp(mu * M_PI) * 1.01);
    EXPECT_GE(ratio, std::exp(mu * M_PI) * 0.95);
  }
}

// Whether g is a non-negative combination of `rays` (a feasible QP).
bool in_cone(const Vec3& g, const std::vector<Vec3>& rays) {
  SparseQp qp;
  const int n = static_cast<int>(rays.size());
  qp.q = Eigen::VectorXd::Constant(n, 1e-6);
  qp.c = Eigen::VectorXd::Zero(n);
  qp.b = g;
  std::vector<Eigen::Triplet<double>> entries;
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < 3; ++k) entries.emplace_back(k, j, rays[j][k]);
  qp.A.resize(3, n);
  qp.A.setFromTriplets(entries.begin(), entries.end());
  return solve_qp(qp, QpOptions{}).status == QpStatus::kOptimal;
}

// A rope stretch bending over 0.6 rad bears on five faces: of their 20 pyramid generators only
// the edges of the cone they span are kept — every dropped one is inside it, no kept one is
// inside the others' cone. Opposite faces (a rope over a plate) span no pointed cone: all kept.
TEST(CableStatics, OnlyTheEdgesOfAContactConeAreKept) {
  std::vector<Vec3> rays;
  for (int i = 0; i < 5; ++i) {
    const double t = 0.15 * i;
    const std::vector<Vec3> p = friction_pyramid(Vec3(std::sin(t), 0, std::cos(t)), 0.3, Vec3(std::cos(t), 0, -std::sin(t)));
    rays.insert(rays.end(), p.begin(), p.end());
  }
  const std::vector<Vec3> kept = extreme_rays(rays);
  EXPECT_LT(kept.size(), rays.size());
  EXPECT_GE(kept.size(), 4u);
  for (const Vec3& g : rays) EXPECT_TRUE(in_cone(g, kept));
  for (size_t i = 0; i < kept.size(); ++i) {
    std::vector<Vec3> others = kept;
    others.erase(others.begin() + i);
    EXPECT_FALSE(in_cone(kept[i], others)) << i;
  }
  std::vector<Vec3> plate = friction_pyramid(Vec3::UnitZ(), 0.3, Vec3::UnitX());
  const std::vector<Vec3> below = friction_pyramid(-Vec3::UnitZ(), 0.3, Vec3::UnitX());
  plate.insert(plate.end(), below.begin(), below.end());
  EXPECT_EQ(extreme_rays(plate).size(), plate.size());
}

// A sphere of radius 0.5 revolved about z (the built-in shapes' own construction), mirror-
// symmetric in x and in y.
TriMesh uv_sphere(int segments) {
  intake_detail::ProfileBuilder profile(intake_detail::Vec2(0, -0.5), 0.5 * M_PI / 64);
  profile.arc(intake_detail::Vec2(0, 0), 0.5, -0.5 * M_PI, 0.5 * M_PI);
  return intake_detail::revolve_profile(profile.finish(), segments);
}

// Two knots at the poles of a sphere of radius 0.5 and four meridians between them, lying on it
// at rope radius 0.005.
RopeGraph meridian_net() {
  const double r = 0.5 + 0.005;
  RopeGraph net;
  net.nodes = {Vec3(0, 0, r), Vec3(0, 0, -r)};
  for (int m = 0; m < 4; ++m) {
    const double az = m * M_PI / 2;
    RopeEdge e;
    e.ends = {0, 1};
    for (int i = 0; i <= 200; ++i) {
      const double polar = M_PI * i / 200;
      e.polyline.push_back(r * Vec3(std::sin(polar) * std::cos(az), std::sin(polar) * std::sin(az), std::cos(polar)));
    }
    net.edges.push_back(e);
  }
  return net;
}

// Two knots at the poles of a sphere and four meridians between them; anchors on two opposite
// meridians at the same latitude. Everything is symmetric, and so must the tensions be.
TEST(HoistPlan, ASymmetricNetOnASphereHasSymmetricTensions) {
  const TriMesh sphere = uv_sphere(128);
  const double r = 0.5 + 0.005;  // radius 0.5, rope radius 0.005
  const RopeGraph net = meridian_net();
  // Anchors 60° from the pole, the hook at 0.8: each sling presses the rope onto the sphere (a
  // sling that pulled it off would need the net to stretch into a V there, which fixed-geometry
  // statics cannot give) and stands 51° above the horizontal.
  AnchorPair pair;
  const double polar = M_PI / 3, arc = r * polar;
  pair.anchors[0] = {r * Vec3(std::sin(polar), 0, std::cos(polar)), 0, arc};
  pair.anchors[1] = {r * Vec3(-std::sin(polar), 0, std::cos(polar)), 2, arc};
  const Vec3 lift(0, 0, 0.8), up(0, 0, 1);
  HoistOptions opt;
  opt.rope_radius = 0.005;
  const double weight = 1000;
  const PairStatics s = solve_pair_statics(sphere, net, pair, lift, up, weight, opt);
  ASSERT_TRUE(s.feasible);
  const double sling_angle = std::atan2(lift.z() - pair.anchors[0].position.z(), pair.anchors[0].position.x());
  EXPECT_NEAR(s.sling_tension[0], weight / (2 * std::sin(sling_angle)), 1e-6 * weight);
  EXPECT_NEAR(s.sling_tension[1], s.sling_tension[0], 1e-6 * weight);
  EXPECT_NEAR(s.edge_max_tension[0], s.edge_max_tension[2], 1e-4 * weight);
  EXPECT_NEAR(s.edge_max_tension[1], s.edge_max_tension[3], 1e-4 * weight);
  for (int end = 0; end < 2; ++end) EXPECT_NEAR(s.edge_tension[0][end], s.edge_tension[2][end], 1e-4 * weight);
  EXPECT_LE(s.max_residual, 1e-6 * weight);
  // The loaded meridians carry the weight down under the sphere; none is slack.
  EXPECT_GT(s.edge_max_tension[0], 0.1 * weight);
}

// Points on the sphere of radius r along the great circle from a to b (both on it).
void add_arc(Polyline& line, const Vec3& a, const Vec3& b, double r, int steps) {
  for (int i = line.empty() ? 0 : 1; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    line.push_back(r * ((1 - t) * a + t * b).normalized());
  }
}

// How far p is from the nearest point of the net's ropes.
double distance_to_net(const RopeGraph& net, const Vec3& p) {
  double d = 1e300;
  for (const RopeEdge& e : net.edges)
    for (const Vec3& q : e.polyline) d = std::min(d, (q - p).norm());
  return d;
}

// The symmetric net of the test above with every meridian kinked sideways at the equator, on a
// frictionless sphere: there each rope turns 40° along the surface, which nothing holds, and
// every anchor (above the centre of gravity) has a kinked rope below it. No pair can hold that
// net; the statics says so, and says where the largest imbalance is.
TEST(HoistPlan, ANetThatSlipsIsReportedWhereItSlips) {
  const TriMesh sphere = uv_sphere(128);
  const double r = 0.5 + 0.005;
  // The top knot a little off the pole, so that the ropes do not lie in vertical planes through
  // the centre of gravity (where the planner's plane crossings would be rounding).
  const Vec3 north = r * Vec3(0.1, 0.12, 1).normalized(), south(0, 0, -r);
  RopeGraph net;
  net.nodes = {north, south};
  for (int m = 0; m < 4; ++m) {
    const double az = m * M_PI / 2;
    RopeEdge e;
    e.ends = {0, 1};
    const Vec3 equator(r * std::cos(az), r * std::sin(az), 0), turned(r * std::cos(az + 0.7), r * std::sin(az + 0.7), 0);
    add_arc(e.polyline, north, equator, r, 100);
    add_arc(e.polyline, equator, turned, r, 20);
    add_arc(e.polyline, turned, south, r, 100);
    net.edges.push_back(e);
  }
  AnchorPair pair;
  for (int i = 0; i < 2; ++i) pair.anchors[i] = {point_at_arc_length(net.edges[2 * i].polyline, 0.4), 2 * i, 0.4};
  HoistOptions opt;
  opt.rope_radius = 0.005;
  opt.friction = 0;
  opt.form_finding = false;
  const double weight = 1000;
  const PairStatics s = solve_pair_statics(sphere, net, pair, Vec3(0, 0, 0.8), Vec3(0, 0, 1), weight, opt);
  EXPECT_FALSE(s.feasible);
  EXPECT_GT(s.max_residual, 1e-3 * weight);
  EXPECT_LT(distance_to_net(net, s.slip_point), 0.5 * opt.statics_spacing) << s.slip_point.transpose();
  // The whole planner: no pair holds, and the report names the closest one's residual and place.
  opt.form_finding = true;
  const HoistResult h = plan_hoist(sphere, net, Vec3::Zero(), Vec3(0, 0, 1), 100, opt);
  EXPECT_FALSE(h.plan.valid);
  EXPECT_GT(h.stats.solved_pairs, 0) << h.stats.samples << " " << h.stats.candidate_anchors << " " << h.stats.candidate_pairs;
  EXPECT_EQ(h.stats.feasible_pairs, 0);
  ASSERT_TRUE(h.stats.none_held);
  EXPECT_GT(h.stats.closest_residual, 1e-6);
  EXPECT_LT(distance_to_net(net, h.stats.closest_slip_point), 0.5 * opt.statics_spacing);
}

TEST(HoistPlan, MaterialsHaveSourcesAndAnUnknownOneIsRefused) {
  for (const char* name : {"nylon", "polyester", "hmpe", "aramid"}) {
    const MaterialSpec* m = find_material(name);
    ASSERT_NE(m, nullptr) << name;
    for (size_t i = 1; i < kStandardDiametersMm.size(); ++i)
      EXPECT_GT(m->breaking_force_n[i], m->breaking_force_n[i - 1]) << name << ": a thicker rope is stronger";
    EXPECT_GT(m->lambda_pa, 0);
    EXPECT_GT(m->youngs_modulus_pa, 0);
    EXPECT_GT(m->density_kg_m3, 0);
    EXPECT_FALSE(m->source.empty());
  }
  EXPECT_DOUBLE_EQ(find_material("nylon")->lambda_pa, 5.48e7);  // the paper's λ
  EXPECT_EQ(find_material("steel"), nullptr);
  RunOptions opt;
  opt.material = "steel";
  EXPECT_THROW(run_pipeline(load_input("shape:sphere"), "shape:sphere", opt), UsageError);
}

// Working load limit = minimum breaking force × knot efficiency / design factor; the table's
// figure at a standard diameter, between two in proportion to d².
TEST(HoistPlan, TheWorkingLoadLimitIsTheBreakingForceTimesTheKnotEfficiencyOverTheDesignFactor) {
  const MaterialSpec& nylon = *find_material("nylon");
  const RopeRating r10 = rate_rope(nylon, 0.010, 0.5, 5);
  EXPECT_DOUBLE_EQ(r10.minimum_breaking_force_n, 14.4e3);
  EXPECT_DOUBLE_EQ(r10.working_load_limit_n, 14.4e3 * 0.5 / 5);
  EXPECT_DOUBLE_EQ(rate_rope(nylon, 0.010, 0.75, 7).working_load_limit_n, 14.4e3 * 0.75 / 7);
  const double at11 = minimum_breaking_force_n(nylon, 0.011);
  EXPECT_NEAR(at11, 14.4e3 + (121.0 - 100) / (144 - 100) * (25.2e3 - 14.4e3), 1e-6);
  EXPECT_NEAR(minimum_breaking_force_n(nylon, 0.030), 98.9e3 * 900 / 576, 1e-6) << "beyond the table: as d²";
  EXPECT_EQ(smallest_standard_diameter_mm(nylon, 1.44e3, 0.5, 5), 10.0);
  EXPECT_EQ(smallest_standard_diameter_mm(nylon, 1.45e3, 0.5, 5), 12.0);
  EXPECT_FALSE(smallest_standard_diameter_mm(nylon, 98.9e3 * 0.1 + 1, 0.5, 5).has_value());
}

HoistResult plan_on_meridians(double mass_kg, double design_factor, double diameter_m = 0.01) {
  static const TriMesh sphere = uv_sphere(64);
  HoistOptions opt;
  opt.rope_radius = 0.005;
  opt.form_finding = false;  // the unmoved net: its tensions are in proportion to the weight
  opt.design_factor = design_factor;
  opt.rope_diameter_m = diameter_m;
  return plan_hoist(sphere, meridian_net(), Vec3::Zero(), Vec3::UnitZ(), mass_kg, opt);
}

// The verdict is taken at the working load limit, so the design factor decides it: a mass whose
// least-loaded plan pulls 80 % of the limit at design factor 5 is safe at 5 and not at 7
// (5/7 = 71 %); and every tension, slings included, is under the limit of a safe plan.
TEST(HoistPlan, TheDesignFactorDecidesTheVerdict) {
  const HoistResult least = plan_on_meridians(100, 1e6);  // no pair safe: the least-loaded one
  ASSERT_TRUE(least.found);
  ASSERT_FALSE(least.plan.valid);
  const double wll5 = rate_rope(*find_material("nylon"), 0.01, kDefaultKnotEfficiency, 5).working_load_limit_n;
  const double mass = 100 * 0.8 * wll5 / least.plan.max_tension_n;
  const HoistResult at5 = plan_on_meridians(mass, 5), at7 = plan_on_meridians(mass, 7);
  ASSERT_TRUE(at5.found && at7.found);
  EXPECT_TRUE(at5.plan.valid);
  EXPECT_FALSE(at7.plan.valid);
  EXPECT_LE(at5.plan.max_tension_n, at5.plan.material.working_load_limit_n);
  EXPECT_LE(std::max(at5.plan.sling_tension_n[0], at5.plan.sling_tension_n[1]), at5.plan.max_tension_n);
  for (const auto& t : at5.plan.edge_tension_n) EXPECT_LE(std::max(t[0], t[1]), at5.plan.max_tension_n);
  EXPECT_DOUBLE_EQ(at7.plan.material.working_load_limit_n, wll5 * 5 / 7);
}

// A rope too thin for its load names the smallest standard diameter that carries the best plan,
// and with that rope the plan is safe.
TEST(HoistPlan, ARopeTooThinForItsLoadGetsTheSmallestStandardDiameterThatCarriesIt) {
  const HoistResult thin = plan_on_meridians(400, 5);
  ASSERT_TRUE(thin.found);
  ASSERT_FALSE(thin.plan.valid);
  const MaterialSpec& nylon = *find_material("nylon");
  const double d = thin.plan.suggested_diameter_mm;
  ASSERT_GT(d, 10);
  const auto limit_at = [&](double mm) { return rate_rope(nylon, mm / 1000, kDefaultKnotEfficiency, 5).working_load_limit_n; };
  EXPECT_GE(limit_at(d), thin.plan.max_tension_n);
  const auto next = std::find(kStandardDiametersMm.begin(), kStandardDiametersMm.end(), d);
  ASSERT_NE(next, kStandardDiametersMm.end()) << "a standard diameter";
  if (next != kStandardDiametersMm.begin()) EXPECT_LT(limit_at(*(next - 1)), thin.plan.max_tension_n);
  const HoistResult thick = plan_on_meridians(400, 5, d / 1000);
  EXPECT_TRUE(thick.plan.valid);
  EXPECT_EQ(thick.plan.suggested_diameter_mm, 0);
  EXPECT_NE(overload_text(thin.plan).find(fixed(d, 0) + " mm"), std::string::npos) << overload_text(thin.plan);
  EXPECT_TRUE(overload_text(thick.plan).empty());
}

RunResult hoisted(const std::string& input, RunOptions opt = {}) {
  opt.stop_after = Stage::kHoist;
  return run_pipeline(load_input(input), input, opt);
}

TEST(HoistPlan, EveryCandidatePairMeetsTheRiggingRules) {
  RunOptions opt;
  opt.stop_after = Stage::kTighten;
  opt.repair_budget = 0;  // the longest net, with anchor pairs at the first lift height
  const RunResult r = run_pipeline(load_input("shape:sphere"), "shape:sphere", opt);
  const SurfaceDistance dist(r.intake.surface);
  const Vec3 up = r.intake.up, cog = r.intake.center_of_gravity;
  double top = -1e9;
  for (int v = 0; v < r.intake.surface.num_vertices(); ++v) top = std::max(top, r.intake.surface.vertex(v).dot(up));
  const Vec3 lift = cog + (top + 0.3 - cog.dot(up)) * up;
  const CandidateSet set = find_anchor_pairs(*r.net, dist.tree(), cog, lift, up);
  ASSERT_GT(set.pairs.size(), 0u);
  for (const AnchorPair& p : set.pairs) {
    std::array<Vec3, 2> s;
    for (int i = 0; i < 2; ++i) {
      const Vec3 a = p.anchors[i].position;
      EXPECT_GT((a - cog).dot(p.up), 0);
      EXPECT_LE(squared_distance_to_polyline(a, r.net->edges[p.anchors[i].edge].polyline), 1e-18);
      EXPECT_LE(std::acos(std::clamp(p.up.dot(up), -1.0, 1.0)), CandidateOptions{}.max_tilt + 1e-12);
      s[i] = (p.lift - a).normalized();
      const double angle = std::asin(s[i].dot(p.up));
      EXPECT_GE(angle, M_PI / 4 - 1e-12);
      EXPECT_LE(angle, M_PI / 3 + 1e-12);
      EXPECT_FALSE(dist.tree().first_intersection(a + 2e-3 * s[i], p.lift).has_value());
    }
    const double apex = std::acos(s[0].dot(s[1]));
    EXPECT_GE(apex, M_PI / 3 - 1e-12);
    EXPECT_LE(apex, M_PI / 2 + 1e-12);
    EXPECT_LE(std::abs(s[0].cross(s[1]).normalized().dot(p.up)), 1e-9);  // one plane with the vertical
  }
}

// A loop round a sphere in a vertical plane a little off its centre (as a cage's settled loop
// may be): the vertical plane through any of its points and the plumb line meets it nowhere on
// the far side, so no level pair exists. The object then hangs tilted, its centre of gravity in
// the slings' plane: every pair's hook is on its own vertical, the anchors, the hook and the
// centre of gravity are in one plane with it, and the tilt is the plane's offset seen from the
// centre of gravity.
TEST(HoistPlan, ALoopBesideThePlumbLineGivesPairsThatTiltTheObjectIntoTheSlingsPlane) {
  const TriMesh sphere = uv_sphere(128);
  const double r = 0.5 + 0.005, offset = 0.02, ring = std::sqrt(r * r - offset * offset);
  RopeGraph net;
  net.nodes = {Vec3(0, offset, ring), Vec3(0, offset, -ring)};
  for (int side = 0; side < 2; ++side) {
    RopeEdge e;
    e.ends = {0, 1};
    for (int i = 0; i <= 400; ++i) {
      const double polar = M_PI * i / 400;
      e.polyline.push_back(Vec3((side ? -1 : 1) * ring * std::sin(polar), offset, ring * std::cos(polar)));
    }
    net.edges.push_back(e);
  }
  const TriangleTree tree(sphere);
  const Vec3 cog = Vec3::Zero(), up(0, 0, 1), lift(0, 0, 0.8);
  CandidateOptions level_only;
  level_only.max_tilt = 0;
  EXPECT_TRUE(find_anchor_pairs(net, tree, cog, lift, up, level_only).pairs.empty());
  const CandidateSet set = find_anchor_pairs(net, tree, cog, lift, up);
  ASSERT_GT(set.pairs.size(), 0u);
  for (const AnchorPair& p : set.pairs) {
    EXPECT_GT(p.tilt, 0);
    EXPECT_LE(p.tilt, CandidateOptions{}.max_tilt);
    EXPECT_NEAR(std::acos(p.up.dot(up)), p.tilt, 1e-9);
    EXPECT_NEAR((p.lift - cog).dot(p.up), (lift - cog).dot(up), 1e-9);   // as far from the centre of gravity
    EXPECT_LE(((p.lift - cog) - (p.lift - cog).dot(p.up) * p.up).norm(), 1e-12);  // on its vertical
    const Vec3 a = p.anchors[0].position, b = p.anchors[1].position;
    const Vec3 normal = (a - cog).cross(b - cog).normalized();
    EXPECT_LE(std::abs(normal.dot(p.up)), 1e-9);           // the vertical in the anchors' plane
    EXPECT_LE(std::abs(normal.dot(p.lift - cog)), 1e-9);  // and the hook
    // The tilt is the loop's offset seen from the centre of gravity across the slings' plane:
    // no more than the offset over the lower anchor's height.
    const double low = std::min(a.z(), b.z());
    EXPECT_LE(p.tilt, std::atan(offset / low) + 1e-9);
    for (int i = 0; i < 2; ++i) {
      const Vec3 sling = (p.lift - p.anchors[i].position).normalized();
      const double angle = std::asin(sling.dot(p.up));
      EXPECT_GE(angle, M_PI / 4 - 1e-12);
      EXPECT_LE(angle, M_PI / 3 + 1e-12);
      EXPECT_FALSE(tree.first_intersection(p.anchors[i].position + 2e-3 * sling, p.lift).has_value());
    }
  }
}

// A closed rope round a sphere (radius r) in the plane through its centre with normal `normal`:
// one edge from a knot round to it.
RopeGraph ring_net(const Vec3& normal, double r) {
  const Vec3 a = normal.unitOrthogonal(), b = normal.normalized().cross(a);
  RopeGraph net;
  RopeEdge e;
  for (int i = 0; i <= 400; ++i) e.polyline.push_back(r * (std::cos(2 * M_PI * i / 400) * a + std::sin(2 * M_PI * i / 400) * b));
  e.ends = {0, 0};
  net.nodes = {e.polyline.front()};
  net.edges = {e};
  return net;
}

// Where a bridle can take a net (decision 054): a sphere's equator has no rope above its
// centre of gravity, a belt tipped 20° from level none where a 45–60° sling to a hook over the
// top clears the sphere; a ring over the top has a pair at one of the lift heights.
TEST(HoistPlan, OnlyANetWithRopeWhereSlingsReachOffersAnAnchorPair) {
  const TriMesh sphere = uv_sphere(128);
  const TriangleTree tree(sphere);
  const double r = 0.5 + 0.005, top = 0.5;
  const Vec3 cog = Vec3::Zero(), up(0, 0, 1);
  const std::vector<double> heights = {0.3, 0.2, 0.1, 0.05, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0};
  EXPECT_FALSE(offers_anchor_pair(ring_net(up, r), tree, cog, up, top, heights));
  EXPECT_FALSE(offers_anchor_pair(ring_net(Vec3(0, std::sin(M_PI / 9), std::cos(M_PI / 9)), r), tree, cog, up, top, heights));
  EXPECT_TRUE(offers_anchor_pair(ring_net(Vec3::UnitX(), r), tree, cog, up, top, heights));
  EXPECT_FALSE(offers_anchor_pair(ring_net(Vec3::UnitX(), r), tree, cog, up, top, {}));  // no height, no hook
}

// Where a net has no anchors on one side, reinforcement lays a loop over the object's top above
// its centre of gravity: on a sphere that is its pole; through a ring's hole the plumb line
// meets nothing.
TEST(HoistPlan, TheTopOverTheCentreOfGravityIsWhereThePlumbLineEnters) {
  const TriMesh sphere = make_shape("sphere");
  Vec3 centre = Vec3::Zero();
  for (int v = 0; v < sphere.num_vertices(); ++v) centre += sphere.vertex(v);
  centre /= sphere.num_vertices();
  double radius = 0;
  for (int v = 0; v < sphere.num_vertices(); ++v) radius = std::max(radius, (sphere.vertex(v) - centre).norm());
  const Vec3 up = Vec3(1, 2, 3).normalized();
  const std::optional<Vec3> top = top_on_plumb_line(sphere, centre, up);
  ASSERT_TRUE(top.has_value());
  EXPECT_NEAR((*top - centre).normalized().dot(up), 1.0, 1e-9);       // on the plumb line, above
  EXPECT_NEAR((*top - centre).norm(), radius, 0.01 * radius);         // on the surface

  const TriMesh torus = make_shape("torus");
  Vec3 hole = Vec3::Zero();
  for (int v = 0; v < torus.num_vertices(); ++v) hole += torus.vertex(v);
  hole /= torus.num_vertices();
  EXPECT_FALSE(top_on_plumb_line(torus, hole, Vec3::UnitZ()).has_value());
}

// A round object's written net (the cage of its great circles, which pass over its top on both
// sides of the plumb line) has pairs that hold, the knots balanced in the plan's statics, and the
// pairs that hold none safely are slid within the budget of slides. (This was the mug's test; its
// capped cage now offers no anchor pair, decision 062, which docs/benchmarks.md reports.)
TEST(HoistPlan, ARoundObjectsWrittenNetHasAPlanThatHoldsWithItsKnotsBalanced) {
  for (const char* input : {"shape:sphere", "shape:capsule"}) {
    RunOptions opt;
    opt.mass_kg = 100;
    const RunResult r = hoisted(input, opt);
    ASSERT_TRUE(r.hoist_stats.has_value()) << input;
    EXPECT_GT(r.hoist_stats->feasible_pairs, 0) << input;
    EXPECT_LE(r.hoist_stats->max_knot_residual, 1e-6) << input;
    EXPECT_LE(r.hoist_stats->slid_pairs, HoistOptions{}.max_slid_pairs) << input;
  }
}

TEST(HoistPlan, ThePlanDoesNotDependOnTheThreadCount) {
  RunOptions opt;
  opt.stop_after = Stage::kTighten;
  const RunResult r = run_pipeline(load_input("shape:dumbbell"), "shape:dumbbell", opt);
  HoistOptions ho;
  ho.rope_radius = rope_clearance_unit(r.intake, opt);
  std::vector<HoistResult> plans;
  for (int threads : {1, 2, 3}) {
    ho.threads = threads;
    plans.push_back(plan_hoist(r.intake.surface, *r.net, r.intake.center_of_gravity, r.intake.up, 100, ho));
  }
  ASSERT_TRUE(plans[0].found);
  for (const HoistResult& p : plans) {
    EXPECT_EQ(p.plan.anchors[0].position, plans[0].plan.anchors[0].position);
    EXPECT_EQ(p.plan.anchors[1].position, plans[0].plan.anchors[1].position);
    EXPECT_EQ(p.plan.edge_stress_pa, plans[0].plan.edge_stress_pa);
    EXPECT_EQ(p.stats.feasible_pairs, plans[0].stats.feasible_pairs);
  }
}

// Past a few dozen pairs, a height's pairs are solved coarse to fine: every 4th first, then the
// fine grid only around the best safe ones. On the sphere's net (421 candidate pairs) that
// finds the plan the whole fine grid finds, from well under half the statics.
TEST(HoistPlan, CoarseToFineFindsTheWholeGridsPlanFromFewerPairs) {
  RunOptions opt;
  opt.stop_after = Stage::kSelect;
  opt.repair_budget = 0;
  RunResult r = run_pipeline(load_input("shape:sphere"), "shape:sphere", opt);
  ASSERT_TRUE(r.net.has_value());
  // The longest net (the shortest has 6 knots), tied and tightened by knot moves alone: a net
  // with many anchor pairs. The search is what is compared here, not the tightening (the whole-
  // net steps let this net slide on the frictionless ball to less than half its length, and
  // then no pair meets the rigging rules). Frictionless: on the net tightened with friction on its
  // ropes the coarse grid finds no safe pair and the search solves every pair (issue [3/5]).
  TightenOptions to;
  to.rope_radius = rope_clearance_unit(r.intake, opt);
  to.friction = 0;
  r.net = tighten_net(r.intake.surface, *r.net, to).graph;
  HoistOptions ho;
  ho.rope_radius = rope_clearance_unit(r.intake, opt);
  ho.meters_per_unit = r.intake.meters_per_unit / r.intake.frame.scale;
  const auto plan = [&] { return plan_hoist(r.intake.surface, *r.net, r.intake.center_of_gravity, r.intake.up, 100, ho); };
  const HoistResult coarse = plan();
  ho.coarse_to_fine = false;
  const HoistResult every = plan();
  ASSERT_TRUE(every.plan.valid);
  ASSERT_TRUE(coarse.plan.valid);
  EXPECT_GT(every.stats.candidate_pairs, 200);
  EXPECT_LT(coarse.stats.solved_pairs, every.stats.solved_pairs / 2);
  EXPECT_NEAR(coarse.stats.stress_sum, every.stats.stress_sum, 1e-9 * every.stats.stress_sum);
  EXPECT_EQ(coarse.plan.anchors[0].position, every.plan.anchors[0].position);
  EXPECT_EQ(coarse.plan.anchors[1].position, every.plan.anchors[1].position);
}

TEST(HoistPlan, AHeavyObjectOnAThinRopeIsReportedWithExitFive) {
  const std::string dir = testing::scratch_dir("hoist") + "/heavy";
  const testing::CliRun run =
      testing::run_cli("run shape:sphere --stop-after hoist --mass-kg 1000 --rope-diameter-mm 6 -q -o " + dir);
  EXPECT_EQ(run.exit_code, 5) << run.err;
  const LoadedResult loaded = load_result_folder(dir);
  ASSERT_TRUE(loaded.hoist.has_value());
  EXPECT_FALSE(loaded.hoist->valid);
  // Either no pair held the net at all, or the least-loaded one is over the limit and a thicker
  // rope is named.
  EXPECT_TRUE(loaded.hoist->anchors[0].edge < 0 ||
              (loaded.hoist->max_tension_n > loaded.hoist->material.working_load_limit_n &&
               loaded.hoist->suggested_diameter_mm != 0));
  if (loaded.hoist->suggested_diameter_mm > 0)
    EXPECT_NE(run.err.find("--rope-diameter-mm " + fixed(loaded.hoist->suggested_diameter_mm, 0)), std::string::npos) << run.err;
}

}  // namespace
}  // namespace ropenet
