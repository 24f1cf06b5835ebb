// Form-finding of a lifted net: a rope pulled across its middle against the closed form of an
// elastic V, a tent lifted off the flat top of a box, and whole plans where the unmoved net's
// statics finds fewer pairs that hold.
#include <gtest/gtest.h>

#include <cmath>

#include "hoist/detail/form_finding.h"
#include "pipeline/stage_calls.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/hoist/cable_statics.h"
#include "ropenet/hoist/plan.h"
#include "ropenet/pipeline.h"
#include "support/test_support.h"

namespace ropenet {
namespace {

// The box [-0.5, 0.5]³, outward-oriented.
TriMesh unit_box() {
  TriMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) = Eigen::RowVector3d(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5);
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  return m;
}

void add_member(CableNetwork& net, std::vector<double>& rest, const std::vector<Vec3>& x, int a, int b) {
  CableMember m;
  m.a = a;
  m.b = b;
  m.compliance = (x[b] - x[a]).norm();
  net.members.push_back(m);
  rest.push_back((1 - 1e-5) * m.compliance);
}

// A straight rope of two pieces of length L between fixed ends, pulled across at its middle by
// P, sags into a V of half-angle β with P = 2 EA (1/cos β − 1) sin β — for small angles
// β³ = P / EA, the law the statics' V's use.
TEST(FormFinding, ARopePulledAcrossItsMiddleSagsAsTheElasticVDoes) {
  const SurfaceDistance far_away(unit_box());
  const double ea = 2e5, load = 800, half = 0.4;
  CableNetwork net;
  net.nodes.resize(3);
  net.nodes[0].fixed = net.nodes[2].fixed = true;
  net.nodes[1].load = Vec3(0, 0, load);
  std::vector<Vec3> x = {Vec3(50 - half, 0, 0), Vec3(50, 0, 0), Vec3(50 + half, 0, 0)};
  std::vector<double> rest;
  add_member(net, rest, x, 0, 1);
  add_member(net, rest, x, 1, 2);
  detail::FormFindingOptions opt;
  opt.axial_stiffness = ea;
  opt.clearance = 0.005;
  ASSERT_TRUE(detail::find_lifted_form(far_away, opt, rest, net, x));

  double lo = 0, hi = 1;  // β of the exact balance, by bisection
  for (int i = 0; i < 200; ++i) {
    const double b = 0.5 * (lo + hi);
    (2 * ea * (1 / std::cos(b) - 1) * std::sin(b) < load ? lo : hi) = b;
  }
  const double sag = x[1].z(), exact = half * std::tan(lo);
  EXPECT_NEAR(sag, exact, 1e-3 * exact);
  EXPECT_NEAR(std::atan(sag / half), std::cbrt(load / ea), 0.05 * std::cbrt(load / ea));
  EXPECT_TRUE(solve_cable_statics(net).feasible);
}

// A rope across the top of a box, down its sides to fixed ends, lifted at the middle of the top:
// the unmoved rope cannot hold (its middle has nothing to pull against), the form-found one
// stands as a tent on the box's edges, straight from the lifted point to each edge.
TEST(FormFinding, ARopeLiftedOffAFlatTopStandsAsATentOnItsEdges) {
  const TriMesh box = unit_box();
  const SurfaceDistance distance(box);
  const double c = 0.005, mu = 0.3;
  CableNetwork net;
  std::vector<Vec3> x;
  auto add_node = [&](const Vec3& p, const Vec3& normal, bool fixed) {
    CableNode node;
    node.fixed = fixed;
    if (normal.norm() > 0) node.reactions = friction_pyramid(normal, mu, Vec3::UnitX());
    net.nodes.push_back(node);
    x.push_back(p);
    return static_cast<int>(x.size()) - 1;
  };
  std::vector<int> chain;
  chain.push_back(add_node(Vec3(-0.5 - c, 0, -0.2), Vec3::Zero(), true));
  for (double z = -0.1; z < 0.45; z += 0.1) chain.push_back(add_node(Vec3(-0.5 - c, 0, z), -Vec3::UnitX(), false));
  const double r = c / std::sqrt(2.0);
  chain.push_back(add_node(Vec3(-0.5 - r, 0, 0.5 + r), Vec3(-1, 0, 1).normalized(), false));
  int middle = -1;
  for (int k = -4; k <= 4; ++k) {
    const int n = add_node(Vec3(0.1 * k, 0, 0.5 + c), k == 0 ? Vec3(Vec3::Zero()) : Vec3(Vec3::UnitZ()), false);
    if (k == 0) middle = n;
    chain.push_back(n);
  }
  chain.push_back(add_node(Vec3(0.5 + r, 0, 0.5 + r), Vec3(1, 0, 1).normalized(), false));
  for (double z = 0.4; z > -0.15; z -= 0.1) chain.push_back(add_node(Vec3(0.5 + c, 0, z), Vec3::UnitX(), false));
  chain.push_back(add_node(Vec3(0.5 + c, 0, -0.2), Vec3::Zero(), true));
  net.nodes[middle].load = Vec3(0, 0, 500);
  std::vector<double> rest;
  for (size_t i = 1; i < chain.size(); ++i) add_member(net, rest, x, chain[i - 1], chain[i]);
  for (CableMember& m : net.members) {
    m.direction_at_a = (x[m.b] - x[m.a]).normalized();
    m.direction_at_b = -m.direction_at_a;
  }
  EXPECT_FALSE(solve_cable_statics(net).feasible);

  detail::FormFindingOptions opt;
  opt.axial_stiffness = 2e5;
  opt.clearance = c;
  opt.friction = mu;
  detail::FormFindingStats stats;
  ASSERT_TRUE(detail::find_lifted_form(distance, opt, rest, net, x, &stats));
  EXPECT_GE(stats.freed, 8);  // every rope point on the top left it
  EXPECT_GT(x[middle].z(), 0.5 + 2 * c);
  // Straight from the lifted point to the edges, every point on the top in the air.
  for (int side : {-1, 1}) {
    const Vec3 edge = x[chain[side < 0 ? 7 : 17]], apex = x[middle];
    for (int k = 1; k <= 4; ++k) {
      const int n = chain[12 + side * k];
      EXPECT_TRUE(net.nodes[n].reactions.empty()) << n;
      const Vec3 p = x[n];
      const double off_line = ((p - apex).cross(edge - apex)).norm() / (edge - apex).norm();
      EXPECT_LT(off_line, 1e-4) << n;
    }
  }
  const CableSolution lifted = solve_cable_statics(net);
  EXPECT_TRUE(lifted.feasible);
  EXPECT_LE(lifted.max_residual, 1e-6 * 500);
}

// A loop round a box, in a vertical plane, lifted at the middle of its top by a sling to a hook
// that the weight pulls up. On a frictionless box the loop slides until it stands as a tent on
// the top's edges, the sling carries the weight, and the two ropes of the tent carry it at
// their angle: 2 t sin φ = W.
TEST(FormFinding, ALoopRoundABoxSlidesIntoATentWithOneTension) {
  const TriMesh box = unit_box();
  const SurfaceDistance distance(box);
  const double c = 0.005, r = c / std::sqrt(2.0), weight = 500;
  CableNetwork net;
  std::vector<Vec3> x;
  auto add_node = [&](const Vec3& p, const Vec3& normal) {
    CableNode node;
    if (normal.norm() > 0) node.reactions = friction_pyramid(normal.normalized(), 0.3, Vec3::UnitX());
    net.nodes.push_back(node);
    x.push_back(p);
    return static_cast<int>(x.size()) - 1;
  };
  // Round the box in the plane y = 0: top (left to right), right side, bottom, left side.
  std::vector<int> loop;
  for (int k = -4; k <= 4; ++k) loop.push_back(add_node(Vec3(0.1 * k, 0, 0.5 + c), Vec3::UnitZ()));
  loop.push_back(add_node(Vec3(0.5 + r, 0, 0.5 + r), Vec3(1, 0, 1)));
  for (int k = 4; k >= -4; --k) loop.push_back(add_node(Vec3(0.5 + c, 0, 0.1 * k), Vec3::UnitX()));
  loop.push_back(add_node(Vec3(0.5 + r, 0, -0.5 - r), Vec3(1, 0, -1)));
  for (int k = 4; k >= -4; --k) loop.push_back(add_node(Vec3(0.1 * k, 0, -0.5 - c), -Vec3::UnitZ()));
  loop.push_back(add_node(Vec3(-0.5 - r, 0, -0.5 - r), Vec3(-1, 0, -1)));
  for (int k = -4; k <= 4; ++k) loop.push_back(add_node(Vec3(-0.5 - c, 0, 0.1 * k), -Vec3::UnitX()));
  loop.push_back(add_node(Vec3(-0.5 - r, 0, 0.5 + r), Vec3(-1, 0, 1)));
  const int apex = loop[4];
  const int hook = add_node(Vec3(0, 0, 0.9), Vec3::Zero());
  net.nodes[hook].load = Vec3(0, 0, weight);
  std::vector<double> rest;
  for (size_t i = 0; i < loop.size(); ++i) add_member(net, rest, x, loop[i], loop[(i + 1) % loop.size()]);
  const size_t sling = net.members.size();
  add_member(net, rest, x, apex, hook);

  detail::FormFindingOptions opt;
  opt.axial_stiffness = 2e5;
  opt.clearance = c;
  opt.step = 0.05;
  opt.sliding = true;
  detail::FormFindingStats stats;
  ASSERT_TRUE(detail::find_lifted_form(distance, opt, rest, net, x, &stats));
  const CableSolution s = solve_cable_statics_of_form(net);
  ASSERT_TRUE(s.feasible);
  EXPECT_LE(s.max_residual, 1e-6 * weight);
  EXPECT_NEAR(s.tension[sling], weight, 1e-6 * weight);
  // The top's rope points have left it; the bottom edges bear on the box.
  EXPECT_GT(x[apex].z(), 0.5 + 10 * c);
  for (int k = 1; k <= 7; ++k) EXPECT_TRUE(net.nodes[loop[k]].reactions.empty()) << k;
  int pressing_below = 0;  // a straight rope on a flat face presses on nothing: the edges carry
  for (size_t i = 0; i < x.size(); ++i) pressing_below += x[i].z() < 0 && !net.nodes[i].reactions.empty();
  EXPECT_GE(pressing_below, 2);
  // The tent's two ropes carry the weight at their angle. Round the box the tension changes by
  // the friction the statics may use at the rope points (a capstan: no more than e^{μπ} over
  // the turn from the tent to the bottom) and by the chords that cut the box's edges between
  // rope points on two faces (the few per cent above the tent's, measured 17 %).
  const double t = s.tension[3];
  for (size_t m = 0; m < sling; ++m) {
    EXPECT_LE(s.tension[m], 1.25 * t) << m;
    EXPECT_GE(s.tension[m], std::exp(-0.3 * M_PI) * t) << m;
  }
  const Vec3 leg = (x[loop[3]] - x[apex]).normalized();
  EXPECT_NEAR(2 * t * -leg.z(), weight, 1e-4 * weight);
  // A symmetric tent: the same tension both sides, to rounding (they differ in the last bit).
  EXPECT_NEAR(s.tension[3], s.tension[4], 1e-12 * weight);
}

// A rope lying loose on the box's top, pulled up at its middle, is tied to nothing: on the
// frictionless box the slide carries it up after the hook and never balances. The slide says
// so, and at what residual it stalled (the floor the planner compares between slides).
TEST(FormFinding, ASlideThatCannotSettleSaysWhereItStalled) {
  const TriMesh box = unit_box();
  const SurfaceDistance distance(box);
  const double c = 0.005, weight = 500;
  CableNetwork net;
  std::vector<Vec3> x;
  for (int k = -4; k <= 4; ++k) {
    CableNode node;
    node.reactions = friction_pyramid(Vec3::UnitZ(), 0.3, Vec3::UnitX());
    net.nodes.push_back(node);
    x.push_back(Vec3(0.1 * k, 0, 0.5 + c));
  }
  CableNode hook;
  hook.load = Vec3(0, 0, weight);
  net.nodes.push_back(hook);
  x.push_back(Vec3(0, 0, 0.9));
  std::vector<double> rest;
  for (int k = 0; k + 1 < 9; ++k) add_member(net, rest, x, k, k + 1);
  add_member(net, rest, x, 4, 9);
  detail::FormFindingOptions opt;
  opt.axial_stiffness = 2e5;
  opt.clearance = c;
  opt.sliding = true;
  detail::FormFindingStats stats;
  EXPECT_FALSE(detail::find_lifted_form(distance, opt, rest, net, x, &stats));
  EXPECT_GT(stats.stalled_at, 0.0);
  EXPECT_TRUE(std::isfinite(stats.stalled_at));
}

// A model run up to tightening, and the hoist options its rope's clearance asks for.
struct TightenedModel {
  RunResult run;
  HoistOptions hoist;
  HoistResult plan(const HoistOptions& ho, double mass_kg = 100) const {
    return plan_hoist(run.intake.surface, *run.net, run.intake.center_of_gravity, run.intake.up, mass_kg, ho);
  }
};

// |Σ slings + weight| at the hook of a plan on a found form, along its loaded slings, the weight
// along the plan's own vertical.
double hook_imbalance(const HoistPlan& plan) {
  Vec3 force = plan.mass_kg * kGravity * plan.vertical.normalized();
  for (int i = 0; i < 2; ++i) force += plan.sling_tension_n[i] * (plan.loaded_anchors[i] - plan.loaded_hook).normalized();
  return force.norm();
}

// The net as selected and tightened, whatever the repair would choose and whether or not the
// pipeline would write it (the first nets of the hammer and the table have edges shorter than a
// knot): the statics these tests are about is the same on it.
TightenedModel tightened(const std::string& input) {
  RunOptions opt;
  opt.stop_after = Stage::kSelect;
  opt.repair_budget = 0;
  TightenedModel m{run_pipeline(load_input(input), input, opt), {}};
  std::string unwritable;
  m.run.net = call_tightening(m.run.intake, *m.run.net, opt, nullptr, unwritable).graph;
  m.hoist.rope_radius = rope_clearance_unit(m.run.intake, opt);
  return m;
}

// Slings peel a rope off the object: the unmoved net's statics finds pairs that hold, and with
// the tents form-found it finds more — on the capsule 17 → 18 at 100 kg when lifts ran everywhere (the
// alligator's net went 48 → 53 once, and holds 37 either way since its net changed with the
// layout rule for ropes rising into the air). (The hammer, used here first, holds all its pairs
// unmoved once the contact forces are regularised: its unmoved statics had ended on the
// iteration limit, not on a verdict.) Lifted forms are sought only where no pair the unmoved net
// holds is safe: here on a 3 mm rope, which every unmoved pair overloads; on the default 10 mm
// rope there are safe unmoved pairs and no lifts.
TEST(FormFinding, FindingTheLoadedShapeHoldsPairsTheUnmovedNetCannot) {
  const TightenedModel model = tightened("shape:capsule");
  ASSERT_TRUE(model.run.net.has_value());
  HoistOptions ho = model.hoist;
  const HoistResult usual = model.plan(ho);
  EXPECT_GT(usual.stats.safe_pairs, 0);
  EXPECT_EQ(usual.stats.form_found_pairs, 0);
  ho.rope_diameter_m = 0.003;
  std::array<HoistResult, 2> plans;
  for (int with : {0, 1}) {
    ho.form_finding = with;
    plans[with] = model.plan(ho);
  }
  EXPECT_EQ(plans[0].stats.safe_pairs, 0);
  EXPECT_EQ(plans[0].stats.form_found_pairs, 0);
  EXPECT_GT(plans[1].stats.form_found_pairs, 0);
  EXPECT_GT(plans[1].stats.feasible_pairs, plans[0].stats.feasible_pairs);
  ASSERT_TRUE(plans[1].found);
  EXPECT_LE(plans[1].stats.max_knot_residual, 1e-6);
}

// The unmoved net's V at an anchor comes from a closed-form law; the best pairs the unmoved net
// holds are judged on their form-found (loaded) shape too, where that holds. The hammer holds
// all its pairs unmoved; at 20 kg its best unmoved pair is under the 10 mm rope's working load
// limit, so the unmoved net alone gives a safe plan, and refining judges its leaders again.
TEST(FormFinding, TheBestPairsAreJudgedOnTheirLoadedShape) {
  const TightenedModel model = tightened(testing::mesh_path("hammer.obj"));
  ASSERT_TRUE(model.run.net.has_value());
  HoistOptions ho = model.hoist;
  std::array<HoistResult, 2> plans;
  for (int refined : {0, 1}) {
    ho.refined_pairs = refined ? 10 : 0;
    plans[refined] = model.plan(ho, 20);
    ASSERT_TRUE(plans[refined].found);
    EXPECT_LE(plans[refined].stats.max_knot_residual, 1e-6);
  }
  EXPECT_EQ(plans[0].stats.refined_pairs, 0);
  EXPECT_FALSE(plans[0].stats.chosen_form_found);
  EXPECT_GT(plans[1].stats.refined_pairs, 0);
  EXPECT_TRUE(plans[1].stats.chosen_form_found);
  // The slings are tied to a hook that the weight pulls up: it balances along them as loaded.
  EXPECT_TRUE(plans[1].plan.loaded_shape);
  EXPECT_LE(hook_imbalance(plans[1].plan), 1e-6 * 20 * kGravity);
  EXPECT_EQ(plans[1].stats.feasible_pairs, plans[0].stats.feasible_pairs)  // judged again, not added
      << plans[0].stats.safe_pairs << " " << plans[0].stats.max_load_ratio << " " << plans[0].stats.heights_tried.size()
      << " | " << plans[1].stats.safe_pairs << " " << plans[1].stats.max_load_ratio << " " << plans[1].stats.heights_tried.size();
}

// A net on a box lifted at two anchors on its top: the slings peel the top into a tent whose
// ropes pull the rims along the faces, which no friction holds with the net where it lay, so no
// pair holds on the unmoved or the lifted net. Slid on the frictionless box — the slings tied
// to a hook the weight pulls up — the net balances, and the plan is safe; the hook balances
// along the loaded slings. Slid, the box would hang a few degrees off level: one sling is cut
// shorter until the loaded hook is in the vertical plane through the centre of gravity across
// the anchors, so the tilt left is across the slings' plane, which their lengths cannot change.
TEST(FormFinding, ABoxHoldsOnceItsNetSlides) {
  const TightenedModel model = tightened("shape:cube");
  ASSERT_TRUE(model.run.net.has_value());
  HoistOptions ho = model.hoist;
  ho.slid_pairs = ho.max_slid_pairs = 0;  // no slides
  const HoistResult stuck = model.plan(ho);
  EXPECT_EQ(stuck.stats.feasible_pairs, 0);
  ho.slid_pairs = 8;
  ho.max_slid_pairs = 24;
  const HoistResult slid = model.plan(ho);
  ASSERT_TRUE(slid.found);
  EXPECT_TRUE(slid.plan.valid);
  EXPECT_GT(slid.stats.slid_held, 0);
  EXPECT_TRUE(slid.stats.chosen_slid);
  EXPECT_TRUE(slid.plan.loaded_shape);
  EXPECT_LE(slid.stats.max_knot_residual, 1e-6);
  EXPECT_LE(hook_imbalance(slid.plan), 1e-6 * 100 * kGravity);
  EXPECT_GT(slid.plan.tilt_deg, 0);
  EXPECT_LT(slid.plan.tilt_deg, 10);
  EXPECT_GT(slid.plan.unleveled_tilt_deg, slid.plan.tilt_deg);  // leveled
  const HoistPlan& p = slid.plan;
  const Vec3 up = p.vertical.normalized();
  Vec3 across = p.loaded_anchors[0] - p.loaded_anchors[1];
  across = (across - across.dot(up) * up).normalized();
  EXPECT_LE(std::abs((p.loaded_hook - p.center_of_gravity).dot(across)), 1e-3);  // in the plumb plane
  EXPECT_NE(p.sling_length_m[0], p.sling_length_m[1]);
  for (int i = 0; i < 2; ++i) {  // a sling under load is no shorter than it was cut
    const double loaded = (p.loaded_hook - p.loaded_anchors[i]).norm() * model.hoist.meters_per_unit;
    EXPECT_GE(loaded, p.sling_length_m[i] * (1 - 1e-9));
    EXPECT_LE(loaded, p.sling_length_m[i] * 1.05);
  }
}

// The built-in table: its top's tent pulls the rope along the slab's edge beyond friction, so no
// pair holds unmoved or lifted. Slides go on past the first two (at most two of a family, pairs
// on the same two edges, a round; a family given up once its first slides all stall far from
// balance) while the budget lasts, and never past it. Whatever a slide holds is chosen and
// balanced. (Since selection rules out one-sided knots, decision 058, no slide of the table's
// net holds within 24; on the net before it, one of the third to sixth did.)
TEST(FormFinding, WhereTheFirstSlidesFailTheNextAreSlidWithinTheBudget) {
  const TightenedModel model = tightened("shape:table");
  ASSERT_TRUE(model.run.net.has_value());
  HoistOptions ho = model.hoist;
  ho.max_slid_pairs = 2;  // the first two alone
  const HoistResult first = model.plan(ho);
  EXPECT_EQ(first.stats.feasible_pairs, 0);  // the case this test is for
  EXPECT_LE(first.stats.slid_pairs, ho.max_slid_pairs);
  ho.max_slid_pairs = 24;
  const HoistResult more = model.plan(ho);
  EXPECT_GT(more.stats.slid_pairs, first.stats.slid_pairs);
  EXPECT_LE(more.stats.slid_pairs, ho.max_slid_pairs);
  if (more.stats.slid_held > 0) {
    ASSERT_TRUE(more.found);
    EXPECT_TRUE(more.stats.chosen_slid);
    EXPECT_LE(more.stats.max_knot_residual, 1e-6);
    EXPECT_LE(hook_imbalance(more.plan), 1e-6 * 100 * kGravity);
  } else {
    EXPECT_FALSE(more.plan.valid);  // nothing held: no plan may be called safe
  }
}

}  // namespace
}  // namespace ropenet
