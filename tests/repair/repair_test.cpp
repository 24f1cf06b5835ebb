// The repair policy on nets built in code: what it proposes for a net that does not settle, for
// one that slides at one tension and for a plan that is not safe, that the budget bounds it,
// and the plan comparison it keeps tries by.
#include <gtest/gtest.h>

#include "ropenet/intake/shapes.h"
#include "ropenet/repair/repair.h"

namespace ropenet {
namespace {

SurfaceCurve line(const Vec3& a, const Vec3& b, bool closed = false) {
  SurfaceCurve c;
  c.points = {a, b};
  if (closed) c.points.push_back(a);
  c.faces.assign(c.points.size() - 1, 0);
  c.closed = closed;
  return c;
}

// One knot at the origin of a net of one edge; assistant curves 0 (through the knot) and 1 (far
// from it) selected; key loops 0 and 1 through the knot, loop 2 far away. Tightened, its knot
// did not settle.
NetState unsettled_net() {
  NetState s;
  for (const Vec3& at : {Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(5, 5, 5)}) {
    KeyLoop l;
    l.curve = line(at + Vec3(-1, 0.001, 0), at + Vec3(1, 0.001, 0), true);
    s.loops.loops.push_back(l);
  }
  for (const Vec3& at : {Vec3(0, -1, 0), Vec3(3, 3, 3)}) {
    AssistantCurve c;
    c.curve = line(at, at + Vec3(0, 2, 0));
    s.curves.curves.push_back(c);
  }
  SelectResult sel;
  sel.graph.nodes = {Vec3(0, 0, 0), Vec3(3, 3, 4)};
  RopeEdge e;
  e.ends = {0, 1};
  e.polyline = {sel.graph.nodes[0], sel.graph.nodes[1]};
  sel.graph.edges = {e};
  sel.selected = {0, 1};
  s.selection = sel;
  TightenResult t;
  t.graph = sel.graph;
  t.stats.max_residual = 0.8;
  t.stats.length_after = 2.0;
  t.stats.unsettled_knots = {0};
  s.tightened = t;
  s.unwritable = "tightening stopped short of force balance; not written";
  return s;
}

NetRepairOptions options(int budget) {
  NetRepairOptions o;
  o.budget = budget;
  return o;
}

// A net that does not settle is not chosen again without the curves through its knots (that
// made nets that could be written but none that held at one tension): the cage is tried, from
// its three starts, and a try that makes no net is not kept; then nothing is left.
TEST(Repair, ANetThatDoesNotSettleGetsTheCageAndNothingElse) {
  const TriMesh sphere = make_shape("sphere");
  NetRepair repair(NetRepairScene{&sphere, Vec3::Zero(), Vec3::UnitZ()}, options(10));
  const NetState net = unsettled_net();
  NetState failed;
  failed.failure = "no cage of loops";
  int cages = 0;
  while (const std::optional<Proposal> p = repair.next(net)) {
    EXPECT_EQ(p->kind, Proposal::Kind::kCage);
    EXPECT_FALSE(repair.judge(net, failed, *p, 0.1));
    EXPECT_EQ(repair.attempts().back().outcome.rfind("not kept", 0), 0u);
    ASSERT_LE(++cages, 4);
  }
  // Three starts of at most three loops; the sections with as many as fit would make the first
  // start's cage again, as it did not reach the cap (no cage at all).
  EXPECT_EQ(cages, 3);
}

// The first start's cage again without the cap on its loops comes only where the cap cut that
// cage short (it reached three loops), after the other starts.
TEST(Repair, TheCapOnACagesLoopsIsLiftedOnlyWhereItCutTheFirstCageShort) {
  const TriMesh sphere = make_shape("sphere");
  const NetRepairScene scene{&sphere, Vec3::Zero(), Vec3::UnitZ()};
  for (int reached : {2, 3}) {
    NetRepair repair(scene, options(10));
    NetState none;
    none.loops.loops.resize(2);
    NetState made;  // a cage of `reached` loops that was not written (nothing to leave out then)
    made.failure = "no room";
    for (int l = 0; l < reached; ++l) made.cage_chosen.push_back(l);
    std::vector<Proposal> cages;
    for (std::optional<Proposal> p = repair.next(none); p && p->kind == Proposal::Kind::kCage; p = repair.next(none)) {
      cages.push_back(*p);
      EXPECT_FALSE(repair.judge(none, made, *p, 0.1, 100));
      ASSERT_LE(cages.size(), 4u);
    }
    ASSERT_EQ(cages.size(), reached == 3 ? 4u : 3u);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(cages[i].cage_max_loops, 3);
    if (reached == 3) {
      EXPECT_EQ(cages[3].cage_max_loops, 0);
      EXPECT_EQ(cages[3].cage_uncaps, cages[0].cage_id);
      EXPECT_EQ(cages[3].cage_starts.size(), cages[0].cage_starts.size());
    }
  }
}

TEST(Repair, TheBudgetBoundsEveryTry) {
  const TriMesh sphere = make_shape("sphere");
  for (int budget : {0, 1, 2}) {  // four cages could be tried
    NetRepair repair(NetRepairScene{&sphere, Vec3::Zero(), Vec3::UnitZ()}, options(budget));
    NetState net = unsettled_net();
    int tries = 0;
    while (std::optional<Proposal> p = repair.next(net)) {
      NetState tried = unsettled_net();
      tried.tightened->stats.max_residual *= 0.5 + 0.1 * tries;  // never the same failure twice
      if (repair.judge(net, tried, *p, 0)) net = tried;
      ++tries;
      ASSERT_LE(tries, 100);
    }
    EXPECT_LE(tries, budget);
    EXPECT_EQ(static_cast<int>(repair.attempts().size()), tries);
  }
}

// The work budget: once the tries have made that many surface queries, no try is begun, however
// many tries are left; the net stands and the repair says the budget ended.
TEST(Repair, TheWorkBudgetEndsTheTries) {
  const TriMesh sphere = make_shape("sphere");
  for (long long budget : {0LL, 100LL, 150LL}) {
    NetRepairOptions o = options(20);
    o.work_budget = budget;
    NetRepair repair(NetRepairScene{&sphere, Vec3::Zero(), Vec3::UnitZ()}, o);
    NetState net = unsettled_net();
    int tries = 0;
    while (std::optional<Proposal> p = repair.next(net)) {
      NetState tried = unsettled_net();
      tried.tightened->stats.max_residual *= 0.5 + 0.1 * tries;
      if (repair.judge(net, tried, *p, 0, 100)) net = tried;  // each try makes 100 queries
      ++tries;
      ASSERT_LE(tries, 100);
    }
    if (budget == 0) {
      EXPECT_FALSE(repair.work_budget_ended());
      EXPECT_GE(tries, 3);  // the three cages: the tries ran out by themselves
    } else {
      EXPECT_TRUE(repair.work_budget_ended());
      EXPECT_EQ(tries, (budget + 99) / 100);  // tries begun while work was left
      EXPECT_EQ(repair.work_spent(), 100LL * tries);
    }
  }
}

// Key loops from which no net can be made (the selection infeasible, say): the net is made
// again, once, around the fallback cross-sections instead; that try is kept if it gives a net.
TEST(Repair, KeyLoopsThatGiveNoNetAreReplacedByCrossSectionsOnce) {
  const TriMesh capsule = make_shape("capsule");
  NetRepair repair(NetRepairScene{&capsule, Vec3::Zero(), Vec3::UnitZ()}, options(10));
  NetState none;
  none.loops.loops.resize(1);  // one segmentation loop
  none.failure = "curve selection is infeasible";
  std::optional<Proposal> p = repair.next(none);
  for (int cages = 0; p && p->kind == Proposal::Kind::kCage && cages < 4; ++cages) {  // the cages first (tested below), here no better
    EXPECT_FALSE(repair.judge(none, none, *p, 0.1));
    p = repair.next(none);
  }
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->kind, Proposal::Kind::kRemakeAround);
  EXPECT_TRUE(p->replace_loops);
  EXPECT_EQ(p->first_stage(), Stage::kField);
  ASSERT_FALSE(p->add_loops.empty());
  for (const KeyLoop& l : p->add_loops) EXPECT_EQ(l.source, LoopSource::kFallback);
  NetState made;
  made.selection = SelectResult{};
  EXPECT_TRUE(repair.judge(none, made, *p, 0.1));
  NetState still_none = none;
  EXPECT_FALSE(repair.next(still_none).has_value());  // not a second time
}

// A written net whose knots would slide at one tension: the shortest net is tried once, and
// kept only if it holds at one tension; a better plan on a net that slides does not replace one
// that holds.
TEST(Repair, ANetThatSlidesAtOneTensionIsChosenAgainAsTheShortestOnce) {
  NetRepair repair(NetRepairScene{}, options(10));
  NetState slides = unsettled_net();
  slides.unwritable.clear();
  slides.tightened->stats.holds_at_one_tension = false;
  slides.tightened->stats.sliding_knots = 1;
  HoistResult safe;
  safe.plan.valid = true;
  slides.hoist = safe;
  const std::optional<Proposal> p = repair.next(slides);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->kind, Proposal::Kind::kShortest);
  EXPECT_EQ(p->first_stage(), Stage::kSelect);
  NetState still = slides;
  still.shortest = true;
  EXPECT_FALSE(repair.judge(slides, still, *p, 0.1));  // slides too: not kept
  EXPECT_FALSE(repair.next(slides).has_value());       // the plan is safe, nothing else to try
  NetRepair again(NetRepairScene{}, options(10));
  const Proposal q = *again.next(slides);
  NetState holds = still;
  holds.tightened->stats.holds_at_one_tension = true;
  EXPECT_TRUE(again.judge(slides, holds, q, 0.1));
}

TEST(Repair, ANetThatSlidesEvenAsTheShortestIsMadeAgainAsACageOnceFromSectionsHullsThirteenPlanesThenAllSections) {
  const TriMesh sphere = make_shape("sphere");
  const NetRepairScene scene{&sphere, Vec3::Zero(), Vec3::UnitZ()};
  NetRepair repair(scene, options(10));
  NetState slides = unsettled_net();
  slides.unwritable.clear();
  slides.tightened->stats.holds_at_one_tension = false;
  slides.tightened->stats.sliding_knots = 1;
  const Proposal shortest = *repair.next(slides);
  ASSERT_EQ(shortest.kind, Proposal::Kind::kShortest);
  NetState still = slides;
  still.shortest = true;
  ASSERT_FALSE(repair.judge(slides, still, shortest, 0.1));
  const std::optional<Proposal> p = repair.next(slides);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->kind, Proposal::Kind::kCage);
  EXPECT_EQ(p->first_stage(), Stage::kField);
  EXPECT_EQ(p->cage_starts.size(), 7u);  // a sphere's three sections through its centre, four lifting loops
  for (const Polyline& start : p->cage_starts) EXPECT_NEAR(polyline_length(start), 2 * M_PI * 0.5, 0.05);
  for (const KeyLoop& l : p->add_loops) EXPECT_EQ(l.source, LoopSource::kFallback);
  NetState cage_slides = slides;
  cage_slides.cage = true;
  NetState three_loops = cage_slides;  // the first start's cage reached the cap
  three_loops.cage_chosen = {0, 1, 2};
  three_loops.tightened.reset();       // and was not tightened (no loop to leave out)
  EXPECT_FALSE(repair.judge(slides, three_loops, *p, 0.1));  // kept only if it holds
  const Proposal hulls = *repair.next(slides);               // then from the sections' hulls
  EXPECT_EQ(hulls.kind, Proposal::Kind::kCage);
  EXPECT_EQ(hulls.cage_starts.size(), 7u);
  EXPECT_FALSE(repair.judge(slides, cage_slides, hulls, 0.1));
  const Proposal planes = *repair.next(slides);  // then from 13 planes: on a sphere, 13 great circles (and 4)
  EXPECT_EQ(planes.kind, Proposal::Kind::kCage);
  EXPECT_EQ(planes.cage_starts.size(), 17u);
  for (const Polyline& start : planes.cage_starts) EXPECT_NEAR(polyline_length(start), 2 * M_PI * 0.5, 0.05);
  EXPECT_FALSE(repair.judge(slides, cage_slides, planes, 0.1));
  for (const Proposal* first : {&*p, &hulls, &planes}) EXPECT_EQ(first->cage_max_loops, 3);  // a parcel's ribbons
  const Proposal all = *repair.next(slides);  // then the sections again, as many as cross cleanly
  EXPECT_EQ(all.kind, Proposal::Kind::kCage);
  EXPECT_EQ(all.cage_starts.size(), p->cage_starts.size());
  EXPECT_EQ(all.cage_max_loops, 0);
  EXPECT_FALSE(repair.judge(slides, cage_slides, all, 0.1));
  EXPECT_FALSE(repair.next(slides).has_value());  // once: nothing else for a net whose plan is not in question
  NetRepair again(scene, options(10));
  again.judge(slides, still, *again.next(slides), 0.1);
  const Proposal q = *again.next(slides);
  NetState holds = cage_slides;
  holds.tightened->stats.holds_at_one_tension = true;
  EXPECT_TRUE(again.judge(slides, holds, q, 0.1));
}

TEST(Repair, WhereNoNetCanBeWrittenTheCageComesFirst) {
  const TriMesh sphere = make_shape("sphere");
  const NetRepairScene scene{&sphere, Vec3::Zero(), Vec3::UnitZ()};
  NetRepair unwritable(scene, options(10));
  EXPECT_EQ(unwritable.next(unsettled_net())->kind, Proposal::Kind::kCage);
  NetState none;
  none.failure = "curve selection infeasible";
  NetRepair no_net(scene, options(10));
  EXPECT_EQ(no_net.next(none)->kind, Proposal::Kind::kCage);
}

// A net that would slide at one tension is not safe to lift whatever its plan: once the shortest
// net (and the cage, where there is an object to make it on) were not kept, an overloaded plan
// on it is not reinforced.
TEST(Repair, ANetThatSlidesIsNotReinforced) {
  const TriMesh sphere = make_shape("sphere");
  NetRepair repair(NetRepairScene{&sphere, Vec3::Zero(), Vec3::UnitZ()}, options(20));
  NetState slides = unsettled_net();
  slides.unwritable.clear();
  slides.tightened->stats.holds_at_one_tension = false;
  slides.tightened->stats.sliding_knots = 1;
  HoistResult overloaded;
  overloaded.stats.feasible_pairs = 3;
  overloaded.plan.material.working_load_limit_n = 1;
  overloaded.plan.edge_tension_n = {{2, 2}};
  slides.hoist = overloaded;
  NetState still = slides;  // every try slides too
  int tries = 0;
  while (const std::optional<Proposal> p = repair.next(slides)) {
    EXPECT_TRUE(p->kind == Proposal::Kind::kShortest || p->kind == Proposal::Kind::kCage) << p->text;
    EXPECT_FALSE(repair.judge(slides, still, *p, 0.1));
    ASSERT_LE(++tries, 5);
  }
  EXPECT_EQ(tries, 4);  // the shortest net and the three cages (none reached the cap on its loops)
}

// A cage of three loops that does not settle: the next try is the same cage without the loop
// through most of the knots that did not settle, its loops as settled (not settled again); a
// cage of two loops has none to leave out.
NetState failed_cage(int loops) {
  NetState s;
  s.cage = true;
  for (int l = 0; l < loops; ++l) {
    ClosedGeodesicResult g;
    g.max_pull = 0.1 * (l + 1);  // loop 2 the least straight
    s.cage_settled.push_back(g);
    s.cage_chosen.push_back(l);
  }
  s.cage_knot_loops = {{0, 1}, {0, 1}, {0, 2}, {1, 2}};
  TightenResult t;
  t.graph.nodes.resize(4, Vec3::Zero());
  t.stats.unsettled_knots = {0, 1, 3};  // loop 1 through all three, loop 0 through two
  s.tightened = t;
  s.unwritable = "tightening changed the net's layout";
  return s;
}

TEST(Repair, ACageThatDoesNotSettleIsMadeAgainWithoutTheLoopThroughMostOfItsUnsettledKnots) {
  const TriMesh sphere = make_shape("sphere");
  NetRepair repair(NetRepairScene{&sphere, Vec3::Zero(), Vec3::UnitZ()}, options(10));
  const NetState net = unsettled_net();
  const Proposal first = *repair.next(net);
  ASSERT_EQ(first.kind, Proposal::Kind::kCage);
  ASSERT_FALSE(repair.judge(net, failed_cage(3), first, 0.1));
  const Proposal again = *repair.next(net);
  EXPECT_EQ(again.kind, Proposal::Kind::kCage);
  EXPECT_EQ(again.cage_left_out, std::vector<int>{1});
  EXPECT_EQ(again.cage_max_loops, 2);  // the cage shrinks: no other loop takes the place
  EXPECT_EQ(again.cage_settled.size(), 3u);
  EXPECT_EQ(again.cage_starts.size(), first.cage_starts.size());  // the same starts
  // Of two loops, none is left out: the next try is the cage's next start.
  ASSERT_FALSE(repair.judge(net, failed_cage(2), again, 0.1));
  const Proposal next = *repair.next(net);
  EXPECT_TRUE(next.cage_left_out.empty());
  EXPECT_EQ(next.cage_max_loops, first.cage_max_loops);
  EXPECT_TRUE(next.cage_settled.empty());
}

// Before any net is made: the cage from its three starts, and where none holds, the paper's
// net — even once the budget is spent, and only once; it is not a repair try, so what follows on
// its net has the whole budget (decision 062).
TEST(Repair, BeforeAnyNetTheCageComesFirstThenThePapersNetWhateverTheBudget) {
  const TriMesh sphere = make_shape("sphere");
  const NetRepairScene scene{&sphere, Vec3::Zero(), Vec3::UnitZ()};
  for (int budget : {1, 10}) {
    NetRepair repair(scene, options(budget));
    NetState none;
    none.loops.loops.resize(2);  // the key loops the run began with
    ASSERT_TRUE(nothing_made(none));
    NetState failed;
    failed.failure = "no cage of loops";
    int cages = 0;
    std::optional<Proposal> p = repair.next(none);
    for (; p && p->kind == Proposal::Kind::kCage; p = repair.next(none)) {
      EXPECT_FALSE(repair.judge(none, failed, *p, 0.1, 100));
      ASSERT_LE(++cages, 4);
    }
    EXPECT_EQ(cages, std::min(budget, 3));  // no cage: none reached the cap on its loops
    ASSERT_TRUE(p.has_value());
    EXPECT_EQ(p->kind, Proposal::Kind::kPaper);
    EXPECT_EQ(p->first_stage(), Stage::kField);
    NetState slides = unsettled_net();  // the paper's net: kept, whatever it is
    slides.unwritable.clear();
    slides.tightened->stats.holds_at_one_tension = false;
    slides.tightened->stats.sliding_knots = 1;
    EXPECT_TRUE(repair.judge(none, slides, *p, 0.1, 1000));
    EXPECT_EQ(repair.work_spent(), 100LL * cages);  // its queries are not the repair's
    EXPECT_EQ(repair.tries_left(), budget - cages);
    const std::optional<Proposal> after = repair.next(slides);
    if (budget > cages) {  // it slides: the shortest net, and no cage again
      ASSERT_TRUE(after.has_value());
      EXPECT_EQ(after->kind, Proposal::Kind::kShortest);
    } else {
      EXPECT_FALSE(after.has_value());
    }
  }
}

// A cage that holds at one tension but has no safe plan does not end the cage's starts where
// two slings of this rope could carry the weight: once it is reinforced (here nothing is over
// the limit to reinforce), the next start's cage is tried, and kept if it plans better; where
// the rope is too weak whatever the net, the first cage that holds ends them (decision 063).
NetState holding_cage(bool safe_plan, double mass_kg) {
  NetState s = failed_cage(2);
  s.unwritable.clear();
  s.tightened->stats.unsettled_knots.clear();
  s.tightened->stats.holds_at_one_tension = true;
  HoistResult h;
  h.plan.valid = safe_plan;
  h.plan.mass_kg = mass_kg;
  h.plan.material.working_load_limit_n = 1000;
  h.stats.feasible_pairs = 1;  // it holds: over the limit, with no edge to reinforce
  h.plan.max_tension_n = safe_plan ? 500 : 2000;
  s.hoist = h;
  return s;
}

TEST(Repair, ACageThatHoldsWithoutASafePlanLetsTheNextStartTryWhereTheRopeCouldCarryTheWeight) {
  const TriMesh sphere = make_shape("sphere");
  const NetRepairScene scene{&sphere, Vec3::Zero(), Vec3::UnitZ()};
  NetState none;
  none.loops.loops.resize(2);
  {  // 10 kg: two slings of a 1 kN rope carry it
    NetRepair repair(scene, options(10));
    const Proposal first = *repair.next(none);
    ASSERT_EQ(first.kind, Proposal::Kind::kCage);
    const NetState unlifted = holding_cage(false, 10);
    ASSERT_TRUE(repair.judge(none, unlifted, first, 0.1, 100));
    const std::optional<Proposal> second = repair.next(unlifted);
    ASSERT_TRUE(second.has_value());
    EXPECT_EQ(second->kind, Proposal::Kind::kCage);
    EXPECT_NE(second->text, first.text);  // the next start, not the same cage again
    EXPECT_FALSE(repair.judge(unlifted, unlifted, *second, 0.1, 100));  // no better: the first stands
    const std::optional<Proposal> third = repair.next(unlifted);
    ASSERT_TRUE(third.has_value());
    EXPECT_EQ(third->kind, Proposal::Kind::kCage);
    const NetState lifted = holding_cage(true, 10);
    EXPECT_TRUE(repair.judge(unlifted, lifted, *third, 0.1, 100));  // a safe plan: kept, and the end
    EXPECT_FALSE(repair.next(lifted).has_value());
  }
  {  // 1 t: each of two slings pulls over 5 kN, whatever the net
    NetRepair repair(scene, options(10));
    const Proposal first = *repair.next(none);
    const NetState heavy = holding_cage(false, 1000);
    ASSERT_TRUE(repair.judge(none, heavy, first, 0.1, 100));
    const std::optional<Proposal> after = repair.next(heavy);
    EXPECT_TRUE(!after.has_value() || after->kind != Proposal::Kind::kCage);
  }
}

TEST(Repair, ASettledNetWithASafePlanNeedsNoRepair) {
  NetRepair repair(NetRepairScene{}, options(10));
  NetState net = unsettled_net();
  net.unwritable.clear();
  net.tightened->stats.holds_at_one_tension = true;
  HoistResult h;
  h.plan.valid = true;
  net.hoist = h;
  EXPECT_FALSE(repair.next(net).has_value());
}

TEST(Repair, APlanIsBetterWhenSafeOrHoldingWhereTheOtherDoesNotOrLessLoaded) {
  HoistResult none, held, less, safe;
  none.stats.feasible_pairs = 0;
  held.stats.feasible_pairs = 3;
  held.plan.max_tension_n = 2e4;
  less.stats.feasible_pairs = 1;
  less.plan.max_tension_n = 1e4;
  safe.plan.valid = true;
  EXPECT_TRUE(plans_better(held, none));
  EXPECT_TRUE(plans_better(less, held));
  EXPECT_FALSE(plans_better(held, less));
  EXPECT_FALSE(plans_better(none, held));
  EXPECT_TRUE(plans_better(safe, less));
}

}  // namespace
}  // namespace ropenet
