// The orchestrator: stage order, stop-after, and honest refusal of stages not built yet.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "ropenet/core/errors.h"
#include "ropenet/pipeline.h"
#include "ropenet/repair/repair.h"
#include "ropenet/report/result_io.h"
#include "ropenet/report/validate.h"
#include "support/test_support.h"

namespace ropenet {
namespace {

// Writes `r` to a scratch folder and checks that validate accepts what was written, but for
// the one-tension rule where the run says its net would slide.
void expect_written_result_valid(const RunResult& r, const std::string& name) {
  const std::string dir = testing::scratch_dir("pipeline") + "/" + name;
  write_result_folder(r, dir);
  const ValidationReport report = validate_result(load_result_folder(dir));
  testing::expect_valid_but_for_one_tension(report, !r.tightening || r.tightening->holds_at_one_tension);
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

// The dumbbell's first net would slide at one tension; the repair makes nets until one holds at
// one tension, with a plan under the 10 mm nylon rope's working load limit at 150 kg.
TEST(Pipeline, AnOverloadedNetIsRepairedUntilItHoldsAtOneTensionWithASafePlan) {
  RunOptions opt;
  opt.mass_kg = 150;
  opt.stop_after = Stage::kHoist;
  const RawMesh dumbbell = load_input("shape:dumbbell");
  opt.repair_budget = 0;
  const RunResult plain = run_pipeline(dumbbell, "shape:dumbbell", opt);
  ASSERT_TRUE(plain.hoist.has_value());
  EXPECT_FALSE(plain.tightening->holds_at_one_tension);

  opt.repair_budget = RunOptions{}.repair_budget;
  const RunResult reinforced = run_pipeline(dumbbell, "shape:dumbbell", opt);
  ASSERT_TRUE(reinforced.hoist.has_value());
  EXPECT_TRUE(reinforced.hoist->valid);
  EXPECT_TRUE(reinforced.tightening->holds_at_one_tension);
  EXPECT_LE(reinforced.hoist->max_tension_n, reinforced.hoist->material.working_load_limit_n);
  EXPECT_GT(reinforced.net->num_edges(), 0);
  int kept = 0;
  for (const Attempt& a : reinforced.attempts) kept += a.outcome.rfind("kept", 0) == 0;
  EXPECT_GE(kept, 1);  // the net written is one a repair made
  bool timed = false;
  for (const StageTiming& t : reinforced.timings) timed |= t.stage == "repair";
  EXPECT_TRUE(timed);
}

// A progress that keeps the last value of every fact.
class LastFacts : public Progress {
 public:
  void fact(const std::string& key, double value) override { numbers[key] = value; }
  std::map<std::string, double> numbers;
};

// Spot at 100 kg: its net holds at one tension, but its plan is not safe; rounds of
// reinforcement are tried (the run times them), and where the reinforced net's plan is no
// better the net before it is kept — and the facts the log ends with are that net's.
TEST(Pipeline, AReinforcementRoundThatIsNotKeptLeavesNoFactsBehind) {
  RunOptions opt;
  opt.mass_kg = 100;
  opt.stop_after = Stage::kHoist;
  LastFacts facts;
  const std::string spot = testing::mesh_path("spot.obj");
  const RunResult r = run_pipeline(load_input(spot), spot, opt, &facts);
  ASSERT_TRUE(r.hoist.has_value());
  ASSERT_FALSE(r.hoist->valid);
  ASSERT_LT(least_sling_tension(*r.hoist, M_PI / 3), r.hoist->material.working_load_limit_n);
  // Reinforcement was tried, and none of it kept (whatever net the repairs of tightening chose).
  int reinforcements = 0;
  for (const Attempt& a : r.attempts) {
    if (a.stage != "hoist") continue;
    ++reinforcements;
    EXPECT_EQ(a.outcome.rfind("not kept", 0), 0u) << a.outcome;
  }
  EXPECT_GT(reinforcements, 0);
  EXPECT_EQ(r.hoist->reinforcement_rounds, 0);
  // The result is the first net's: no reinforcement loop in it or among its loops.
  EXPECT_EQ(r.loops->count(LoopSource::kReinforcement), 0);
  for (const RopeEdge& e : r.net->edges) EXPECT_NE(e.kind, EdgeKind::kReinforcement);
  EXPECT_EQ(facts.numbers.at("knots"), r.net->num_nodes());
  EXPECT_DOUBLE_EQ(facts.numbers.at("rope_length_unit"), r.net->total_length());
}

// At 1200 kg each of a two-leg bridle's slings pulls at least W / (2 sin 60°) = 6.8 kN, over the
// 10 mm nylon rope's 1.44 kN: no loop in the net can help, so none is tried, and the run names a
// rope that carries the plan.
TEST(Pipeline, ALoadNoTwoSlingsOfThisRopeCarryIsNotReinforced) {
  RunOptions opt;
  opt.mass_kg = 1200;
  opt.stop_after = Stage::kHoist;
  const RunResult r = run_pipeline(load_input("shape:dumbbell"), "shape:dumbbell", opt);
  ASSERT_TRUE(r.hoist.has_value());
  EXPECT_FALSE(r.hoist->valid);
  EXPECT_GT(least_sling_tension(*r.hoist, M_PI / 3), r.hoist->material.working_load_limit_n);
  for (const Attempt& a : r.attempts) EXPECT_NE(a.stage, "hoist") << a.proposal;
  if (plan_has_anchors(*r.hoist)) EXPECT_NE(r.hoist->suggested_diameter_mm, 0);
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
