// The orchestrator: stage order, stop-after, and honest refusal of stages not built yet.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "ropenet/core/errors.h"
#include "ropenet/pipeline.h"
#include "ropenet/report/result_io.h"
#include "ropenet/report/validate.h"
#include "support/test_support.h"

namespace ropenet {
namespace {

// Writes `r` to a scratch folder and checks that validate accepts what was written.
void expect_written_result_valid(const RunResult& r, const std::string& name) {
  const std::string dir = testing::scratch_dir("pipeline") + "/" + name;
  write_result_folder(r, dir);
  const ValidationReport report = validate_result(load_result_folder(dir));
  EXPECT_TRUE(report.ok()) << report.text();
}

TEST(Pipeline, StopAfterIntakeRunsOnlyIntake) {
  RunOptions opt;
  opt.stop_after = Stage::kIntake;
  opt.target_faces = 2000;
  const RunResult r = run_pipeline(load_input("shape:capsule"), "shape:capsule", opt);
  ASSERT_EQ(r.completed.size(), 1u);
  EXPECT_EQ(r.completed[0], Stage::kIntake);
  ASSERT_EQ(r.timings.size(), 1u);
  EXPECT_EQ(r.timings[0].stage, "intake");
  EXPECT_GE(r.total_seconds, r.timings[0].seconds);
  EXPECT_FALSE(r.net.has_value());
}

TEST(Pipeline, AFullRunEndsWithTheRopesCircuitAndGuide) {
  RunOptions opt;  // the sphere's net tightens and, at 100 kg, hoists
  opt.mass_kg = 100;
  const RunResult r = run_pipeline(load_input("shape:sphere"), "shape:sphere", opt);
  ASSERT_EQ(r.completed.size(), kAllStages.size());
  ASSERT_TRUE(r.net && r.assembly && r.hoist);
  EXPECT_TRUE(r.hoist->valid);
  EXPECT_EQ(r.net->circuit.size(), r.net->edges.size());
  EXPECT_EQ(r.assembly->steps.size(), r.net->edges.size());
  EXPECT_GT(r.assembly->cut_length_m, r.assembly->net_length_m);
  int tied = 0;
  for (const AssemblyStep& s : r.assembly->steps) tied += s.ties_knot;
  EXPECT_EQ(tied, r.net->num_nodes());  // every knot tied once (the start at its middle pass)
}

// Paper §5.2: at 250 kg the dumbbell's net has no plan under the nylon limit (its best is about
// 1.05 λ); a reinforcement loop through the overloaded edge, a new net around it, and the plan
// is safe (about 0.89 λ). Without the reinforcement the same run stays unsafe.
TEST(Pipeline, AnOverloadedNetIsReinforcedUntilItsPlanIsSafe) {
  RunOptions opt;
  opt.mass_kg = 250;
  opt.stop_after = Stage::kHoist;
  const RawMesh dumbbell = load_input("shape:dumbbell");
  opt.repair_budget = 0;
  const RunResult plain = run_pipeline(dumbbell, "shape:dumbbell", opt);
  ASSERT_TRUE(plain.hoist.has_value());
  EXPECT_FALSE(plain.hoist->valid);
  EXPECT_EQ(plain.loops->count(LoopSource::kReinforcement), 0);

  opt.repair_budget = RunOptions{}.repair_budget;
  const RunResult reinforced = run_pipeline(dumbbell, "shape:dumbbell", opt);
  ASSERT_TRUE(reinforced.hoist.has_value());
  EXPECT_TRUE(reinforced.hoist->valid);
  EXPECT_GE(reinforced.hoist->reinforcement_rounds, 1);
  EXPECT_GE(reinforced.loops->count(LoopSource::kReinforcement), 1);
  EXPECT_LE(reinforced.hoist->max_stress_pa, reinforced.hoist->material.yield_pa);
  EXPECT_GT(reinforced.net->num_edges(), 0);
  bool timed = false;
  for (const StageTiming& t : reinforced.timings) timed |= t.stage == "repair";
  EXPECT_TRUE(timed);
}

// Spot at 100 kg: its net holds on no anchor pair (no edge is overloaded, there is nothing to
// reinforce through), so the round's loop goes over the top above the centre of gravity. Tied
// into the net as it stands (tried first where no pair holds; the net made again around it does
// not tighten), a knot wherever it crosses a rope, it makes a net that tightens and holds, with
// a safe plan (docs/design-notes.md, "Tying a loop into the net"). The written result passes
// validate.
TEST(Pipeline, ANetNoPairHoldsGetsALoopOverTheTopTiedIn) {
  RunOptions opt;
  opt.mass_kg = 100;
  opt.stop_after = Stage::kHoist;
  const std::string spot = testing::mesh_path("spot.obj");
  const RunResult r = run_pipeline(load_input(spot), spot, opt);
  ASSERT_TRUE(r.hoist.has_value());
  EXPECT_TRUE(r.hoist->valid);
  EXPECT_EQ(r.hoist->reinforcement_rounds, 1);
  EXPECT_EQ(r.hoist->reinforcement_tied_in, 1);
  EXPECT_EQ(r.loops->count(LoopSource::kReinforcement), 1);
  int loop_edges = 0;
  for (const RopeEdge& e : r.net->edges) loop_edges += e.kind == EdgeKind::kReinforcement;
  EXPECT_GE(loop_edges, 2);
  expect_written_result_valid(r, "tied");
}

// The built-in watering can's first net does not settle: two knots leave their order when it
// is tightened (a knot with a loop and two parallel edges). Chosen again without the assistant
// curves through those knots, its net tightens, balanced with the layout kept, and none of the
// curves left out is in it; the written result passes validate. Without choosing again the run
// stops (exit 4).
TEST(Pipeline, ANetThatDoesNotSettleIsChosenAgainWithoutTheCurvesThroughItsKnots) {
  RunOptions opt;
  opt.stop_after = Stage::kTighten;
  const RawMesh can = load_input("shape:watering_can");
  const RunResult r = run_pipeline(can, "shape:watering_can", opt);
  ASSERT_TRUE(r.tightening && r.selection);
  EXPECT_TRUE(r.tightening->converged);
  EXPECT_TRUE(r.tightening->layout_kept);
  EXPECT_GE(r.selection->reselections, 1);
  // Every try is recorded, within the budget; the kept ones are the nets chosen again.
  ASSERT_FALSE(r.attempts.empty());
  EXPECT_LE(static_cast<int>(r.attempts.size()), opt.repair_budget);
  EXPECT_EQ(r.attempts.front().stage, "tighten");
  int kept = 0;
  for (const Attempt& a : r.attempts) {
    EXPECT_FALSE(a.reason.empty());
    EXPECT_FALSE(a.proposal.empty());
    kept += a.outcome.rfind("kept", 0) == 0;
  }
  EXPECT_EQ(kept, r.selection->reselections);
  EXPECT_EQ(r.selection->excluded_curves, static_cast<int>(r.excluded_curves.size()));
  ASSERT_FALSE(r.excluded_curves.empty());
  for (int c : r.excluded_curves)
    EXPECT_EQ(std::count(r.selected_curves.begin(), r.selected_curves.end(), c), 0) << "curve " << c;
  expect_written_result_valid(r, "chosen_again");

  opt.repair_budget = 0;
  EXPECT_THROW(run_pipeline(can, "shape:watering_can", opt), NoNetError);
}

// A progress that keeps the last value of every fact.
class LastFacts : public Progress {
 public:
  void fact(const std::string& key, double value) override { numbers[key] = value; }
  void note(const std::string& text) override { notes += text + "\n"; }
  std::map<std::string, double> numbers;
  std::string notes;
};

// The built-in torus at 600 kg: its best plan is just over the limit (1.11 λ, measured); the
// reinforced net's is no better, so the first net is kept — and the facts the log
// ends with are that net's.
TEST(Pipeline, AReinforcementRoundThatIsNotKeptLeavesNoFactsBehind) {
  RunOptions opt;
  opt.mass_kg = 600;
  opt.stop_after = Stage::kHoist;
  LastFacts facts;
  const RunResult r = run_pipeline(load_input("shape:torus"), "shape:torus", opt, &facts);
  ASSERT_TRUE(r.hoist.has_value());
  ASSERT_FALSE(r.hoist->valid);
  ASSERT_FALSE(r.attempts.empty());  // reinforcement was tried, and none of it kept
  for (const Attempt& a : r.attempts) {
    EXPECT_EQ(a.stage, "hoist");
    EXPECT_EQ(a.outcome.rfind("not kept", 0), 0u) << a.outcome;
  }
  EXPECT_EQ(r.hoist->reinforcement_rounds, 0);
  EXPECT_EQ(r.loops->count(LoopSource::kReinforcement), 0);
  EXPECT_EQ(facts.numbers.at("knots"), r.net->num_nodes());
  EXPECT_DOUBLE_EQ(facts.numbers.at("rope_length_unit"), r.net->total_length());
}

// The built-in mug at 100 kg: its best plan is just over the limit (1.031 λ). The loop through
// the overloaded edge's midpoint neither ties in (a knot too close to one of the net's) nor makes
// a net that holds; the loops beside it, at a third and at two thirds of the edge, are tried
// next, and the net made again around the latter holds a safe plan, which validate accepts.
TEST(Pipeline, ALoopBesideTheOverloadedMidpointIsTriedWhereTheMidpointsFails) {
  RunOptions opt;
  opt.mass_kg = 100;
  opt.stop_after = Stage::kHoist;
  LastFacts facts;
  const RunResult r = run_pipeline(load_input("shape:mug"), "shape:mug", opt, &facts);
  ASSERT_TRUE(r.hoist.has_value());
  // The midpoint's loop was tried first, both ways, and not kept; a later try was.
  ASSERT_GE(r.attempts.size(), 3u);
  EXPECT_EQ(r.attempts[0].outcome.rfind("not kept", 0), 0u);
  EXPECT_EQ(r.attempts[1].outcome.rfind("not kept", 0), 0u);
  EXPECT_EQ(r.attempts.back().outcome.rfind("kept", 0), 0u);
  EXPECT_TRUE(r.hoist->valid);
  EXPECT_EQ(r.hoist->reinforcement_rounds, 1);
  EXPECT_LE(r.hoist->max_stress_pa, r.hoist->material.yield_pa);
  expect_written_result_valid(r, "beside");
}

// The built-in table at 100 kg: no pair holds its net unmoved or lifted (the top's tent pulls
// the rope along the slab's edge beyond friction) and its two pairs closest to balance do not
// hold slid; slid on in fours, one of the next does, safe, with the slings tied to the hook as
// loaded — the plan validate accepts, with no reinforcement needed.
TEST(Pipeline, TheTableIsHoistedFromItsSlidNet) {
  RunOptions opt;
  opt.mass_kg = 100;
  opt.stop_after = Stage::kHoist;
  const RunResult r = run_pipeline(load_input("shape:table"), "shape:table", opt);
  ASSERT_TRUE(r.hoist.has_value() && r.hoist_stats.has_value());
  EXPECT_TRUE(r.hoist->valid);
  EXPECT_TRUE(r.hoist_stats->chosen_slid);
  EXPECT_GT(r.hoist_stats->slid_pairs, 2);
  EXPECT_EQ(r.hoist->reinforcement_rounds, 0);
  EXPECT_LE(r.hoist->max_stress_pa, r.hoist->material.yield_pa);
  expect_written_result_valid(r, "table");
}

// Woody's net stops short of balance at a one-sided knot where two key loops cross; chosen
// again without the curves near it, the same knot comes back (near-copies of the curves take
// their place): the second net fails with the same residual at the same length. No choice of
// curves moves a crossing of key loops, so the net is chosen again without one of them, and
// that net balances and is written, which validate accepts.
TEST(Pipeline, ANetThatComesBackTheSameAtACrossingOfKeyLoopsIsChosenWithoutOne) {
  RunOptions opt;
  opt.stop_after = Stage::kTighten;
  const std::string woody = testing::mesh_path("woody.obj");
  LastFacts facts;
  const RunResult r = run_pipeline(load_input(woody), woody, opt, &facts);
  // Two nets alike, then the net without the loop: both chosen again, so both tries kept.
  int kept = 0;
  for (const Attempt& a : r.attempts) kept += a.outcome.rfind("kept", 0) == 0;
  EXPECT_GE(kept, 2);
  ASSERT_TRUE(r.selection.has_value());
  EXPECT_EQ(r.selection->reselections, kept);
  ASSERT_EQ(r.excluded_loops.size(), 1u);
  ASSERT_TRUE(r.selection.has_value());
  EXPECT_GE(r.selection->loops_left_out, 1);
  ASSERT_TRUE(r.tightening.has_value());
  EXPECT_TRUE(r.tightening->converged);
  EXPECT_TRUE(r.tightening->layout_kept);
  EXPECT_EQ(r.tightening->bent_points, 0);
  expect_written_result_valid(r, "woody");
}

TEST(Pipeline, StageNamesRoundTrip) {
  for (Stage s : kAllStages) EXPECT_EQ(parse_stage(stage_name(s)), s);
  EXPECT_FALSE(parse_stage("loop").has_value());
}

TEST(Pipeline, InconsistentOptionsAreUsageErrors) {
  RunOptions opt;
  opt.k1 = 3;
  opt.k2 = 2;
  EXPECT_THROW(run_pipeline(load_input("shape:cube"), "shape:cube", opt), UsageError);
}

}  // namespace
}  // namespace ropenet
