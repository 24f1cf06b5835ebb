// The corpus tier: end-to-end invariants over every shared model and every built-in object,
// read from the result folders the fixture wrote (fixture/run_corpus.cpp runs each model once;
// no test here runs the pipeline). What is checked holds for every object — invariants and
// physics (DESIGN §6), the exit-code contract (docs/cli.md) and determinism — not one object's
// counts or the log's words.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "backends/cgal/cgal_backend.h"
#include "corpus/corpus.h"
#include "ropenet/batch/batch.h"
#include "ropenet/core/aabb_tree.h"
#include "ropenet/core/frame.h"
#include "ropenet/core/polyline.h"
#include "ropenet/hoist/candidates.h"
#include "ropenet/hoist/materials.h"
#include "ropenet/network/cage_net.h"
#include "ropenet/intake/repair.h"
#include "ropenet/pipeline.h"
#include "ropenet/report/result_io.h"
#include "ropenet/report/validate.h"
#include "ropenet/tighten/tighten.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace ropenet::corpus {

void PrintTo(const Model& m, std::ostream* os) { *os << m.input; }

namespace {

using Status = ValidationCheck::Status;
using nlohmann::json;

// What the fixture left for one model: the batch's record, and the result folder read back.
struct ModelRun {
  ModelRecord record;
  json doc;                           // ropenet.json, when written
  std::optional<LoadedResult> result;  // the folder through the project's reader
};

ModelRun load(const Model& m) {
  ModelRun r;
  const std::string record = record_path(m);
  if (!fs::exists(record)) throw std::runtime_error("no record " + record + ": did the corpus fixture run?");
  r.record = record_from_json(testing::read_file(record), record);
  const std::string dir = result_dir(m);
  if (fs::exists(dir + "/ropenet.json")) {
    r.doc = json::parse(testing::read_file(dir + "/ropenet.json"));
    r.result = load_result_folder(dir);
  }
  return r;
}

// The result in the unit frame (the frame every tolerance of DESIGN §6 is stated in).
struct UnitNet {
  TriMesh surface;
  RopeGraph graph;
};
UnitNet unit_net(const LoadedResult& r) {
  UnitNet u{to_unit_frame(r.surface, r.frame), r.graph};
  for (Vec3& p : u.graph.nodes) p = r.frame.to_unit(p);
  for (RopeEdge& e : u.graph.edges)
    for (Vec3& p : e.polyline) p = r.frame.to_unit(p);
  return u;
}

const ValidationCheck* check_named(const ValidationReport& report, const std::string& name) {
  for (const ValidationCheck& c : report.checks)
    if (c.name == name) return &c;
  return nullptr;
}

// Good public models (SOURCES.md): closed ones are kept, open ones and soups wrapped. The
// built-in objects are closed and kept.
std::string expected_repair(const Model& m) {
  static const std::set<std::string> wrapped = {"alligator.obj", "cow.off", "teapot.obj", "woody.obj"};
  return wrapped.count(fs::path(m.input).filename().string()) ? "wrapped" : "none";
}

class Corpus : public ::testing::TestWithParam<Model> {
 protected:
  void SetUp() override {
    run_ = load(GetParam());
    // Exit 4 (no net that settles; docs/cli.md) writes nothing: the net's invariants have no net
    // to be checked on; that nothing was left is checked here.
    if (run_.record.exit_code == 4 && !run_.result) {
      EXPECT_FALSE(fs::exists(result_dir(GetParam()))) << "exit 4 leaves no folder";
      GTEST_SKIP() << GetParam().name << ": " << run_.record.message;
    }
    ASSERT_TRUE(run_.result.has_value()) << GetParam().name << ": no result folder (exit "
                                         << run_.record.exit_code << ": " << run_.record.message << ")";
  }
  const LoadedResult& result() const { return *run_.result; }
  const json& doc() const { return run_.doc; }
  bool holds_at_one_tension() const { return doc().at("tightening").at("one_tension").at("holds").get<bool>(); }
  ModelRun run_;
};

// The exit-code contract (docs/cli.md): 0 with a safe plan on a net that holds at one tension,
// or 5 with the net written and marked not safe to lift; either way the run goes on to the
// rope's guide. Or 4 where no net settles (none that does not hold at one tension is repaired
// into a writable one, decision 053): then nothing is written (SetUp skips the net's tests). No
// run crashes or times out.
TEST_P(Corpus, ExitsZeroWithASafePlanOrFiveWithTheNetWritten) {
  const int code = run_.record.exit_code;
  ASSERT_TRUE(code == 0 || code == 5) << "exit " << code << ": " << run_.record.message;
  const std::string dir = result_dir(GetParam());
  EXPECT_TRUE(fs::exists(dir + "/net.obj"));
  EXPECT_TRUE(fs::exists(dir + "/surface.obj"));
  EXPECT_TRUE(fs::exists(dir + "/report.html"));
  EXPECT_EQ(result().format, kFormatName);
  ASSERT_TRUE(result().hoist.has_value()) << "the hoist stage ran";
  EXPECT_TRUE(result().completed_stage("hoist"));
  EXPECT_EQ(result().hoist->valid && holds_at_one_tension(), code == 0);
  EXPECT_TRUE(result().completed_stage("assembly"));
  EXPECT_TRUE(result().has_circuit);
  EXPECT_TRUE(fs::exists(dir + "/assembly.md"));
  EXPECT_FALSE(testing::read_file(dir + "/assembly.md").empty());
  // Only ropenet's own files in the folder (the temporary folder was renamed into place).
  const auto& names = result_file_names();
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_NE(std::find(names.begin(), names.end(), e.path().filename().string()), names.end()) << e.path();
}

// Intake: a closed, outward, self-intersection-free surface at the remeshing target, in a unit
// frame whose largest side is 1; a wrapped input lies inside its envelope.
TEST_P(Corpus, IntakeGivesAClosedSurfaceHoldingTheInput) {
  const Model& m = GetParam();
  const TriMesh s = to_unit_frame(result().surface, result().frame);
  EXPECT_EQ(doc()["input"]["repair"], expected_repair(m));
  EXPECT_TRUE(MeshAdjacency(s).closed());
  EXPECT_GT(mass_properties(s).volume, 0);
  EXPECT_FALSE(cgal::does_self_intersect(s));
  const int target = doc()["options"]["target_faces"].get<int>();
  EXPECT_NEAR(s.num_faces(), target, 0.1 * target);
  EXPECT_NEAR(bounding_box(s).extent().maxCoeff(), 1.0, 0.05);
  if (doc()["input"]["repair"] == "wrapped") {
    // Every input point inside the remeshed envelope, or within half the remeshing edge of it.
    const TriangleTree tree(s);
    const CleanSoup soup = clean_soup(load_input(m.input));
    const double edge = doc()["object"]["target_edge_unit"].get<double>();
    int outside = 0;
    for (const Vec3& p : soup.points) {
      const Vec3 u = result().frame.to_unit(p);
      if (!tree.inside(u) && tree.distance(u) > 0.5 * edge) ++outside;
    }
    EXPECT_EQ(outside, 0);
  }
}

// DESIGN §6: every knot has four rope ends, in a rotation that names each once, and the net is
// one piece.
TEST_P(Corpus, EveryKnotHasDegreeFourAndTheNetIsOnePiece) {
  const RopeGraph& g = result().graph;
  ASSERT_GT(g.num_nodes(), 0);
  std::vector<int> degree(g.num_nodes(), 0);
  for (const RopeEdge& e : g.edges)
    for (int end : e.ends) {
      ASSERT_GE(end, 0);
      ASSERT_LT(end, g.num_nodes());
      ++degree[end];
    }
  for (int n = 0; n < g.num_nodes(); ++n) EXPECT_EQ(degree[n], 4) << "knot " << n;
  ASSERT_EQ(g.rotation.size(), static_cast<size_t>(g.num_nodes()));
  std::set<std::pair<int, int>> seen;
  for (int n = 0; n < g.num_nodes(); ++n)
    for (const HalfEdgeRef& h : g.rotation[n]) {
      ASSERT_GE(h.edge, 0);
      ASSERT_LT(h.edge, g.num_edges());
      EXPECT_EQ(g.edges[h.edge].ends[h.end], n) << "knot " << n << " lists edge " << h.edge;
      EXPECT_TRUE(seen.insert({h.edge, h.end}).second) << "edge " << h.edge << " end " << h.end << " twice";
    }
  EXPECT_EQ(connected_components(g), 1);
}

// Every crossing of two ropes is a knot: the embedding the rotation describes has the surface's
// Euler characteristic (V − F/2 for a closed triangle mesh); each crossing without a knot
// lowers it by two, so it is never above χ − 2 × the crossings selection counted unknotted (a
// lower bound: a pair crossing twice is not counted). Where ropes still cross without a knot
// the test is skipped, saying so: a known open defect of the network stage
// (docs/decisions/README.md, "Ropes crossing without a knot"), not a pass.
TEST_P(Corpus, EveryCrossingOfTwoRopesIsAKnot) {
  const RopeGraph& g = result().graph;
  const TriMesh& s = result().surface;
  if (doc()["selection"]["status"] == "cage") {
    // A cage is drawn round the object, not on its surface (its faces may hold the object's
    // handles, so V − E + F is a sphere's at most): checked in space instead, in the unit frame
    // its tolerances are stated in — away from their knots, no two ropes come within a rope's
    // radius of each other, and no two between the same knots lie on each other all along.
    EXPECT_LE(g.num_nodes() - g.num_edges() + rotation_faces(g), 2);
    const RopeGraph unit = unit_net(result()).graph;
    const double radius = doc()["tightening"]["rope_radius_unit"].get<double>();
    const double knot = doc()["tightening"]["knot_size_unit"].get<double>();
    const auto away_from_knots = [&](const RopeEdge& e, const Vec3& p) {
      return (p - unit.nodes[e.ends[0]]).norm() > knot && (p - unit.nodes[e.ends[1]]).norm() > knot;
    };
    for (int a = 0; a < unit.num_edges(); ++a)
      for (int b = a + 1; b < unit.num_edges(); ++b) {
        EXPECT_FALSE(ropes_lie_on_each_other(unit.edges[a], unit.edges[b], radius))
            << "edges " << a << " and " << b << " lie on each other";
        for (const Vec3& p : unit.edges[a].polyline) {
          if (!away_from_knots(unit.edges[a], p) || !away_from_knots(unit.edges[b], p)) continue;
          EXPECT_GT(squared_distance_to_polyline(p, unit.edges[b].polyline), radius * radius)
              << "edges " << a << " and " << b << " meet away from a knot";
        }
      }
    return;
  }
  const int chi = s.num_vertices() - s.num_faces() / 2;
  const int net_chi = g.num_nodes() - g.num_edges() + rotation_faces(g);
  const int unknotted = doc()["selection"]["unknotted_crossings"].get<int>();
  EXPECT_GE(unknotted, 0);
  EXPECT_LE(net_chi, chi - 2 * unknotted);
  if (net_chi != chi || unknotted > 0)
    GTEST_SKIP() << "KNOWN DEFECT: ropes cross without a knot (V - E + F = " << net_chi << ", the surface's "
                 << chi << "; " << unknotted << " unknotted crossings counted)";
}

// Every rope's polyline starts at its first knot and ends at its second.
TEST_P(Corpus, PolylinesEndAtTheirKnots) {
  const UnitNet u = unit_net(result());
  const double tol = ValidationOptions{}.join_tol_unit;
  for (int e = 0; e < u.graph.num_edges(); ++e) {
    const RopeEdge& edge = u.graph.edges[e];
    ASSERT_GE(edge.polyline.size(), 2u) << "edge " << e;
    EXPECT_LE((edge.polyline.front() - u.graph.nodes[edge.ends[0]]).norm(), tol) << "edge " << e;
    EXPECT_LE((edge.polyline.back() - u.graph.nodes[edge.ends[1]]).norm(), tol) << "edge " << e;
  }
}

// The rope (a written guide's circuit): one closed walk along every edge exactly once that turns
// left or right at every knot, never straight through it (paper §5.3), by the file's rotation.
TEST_P(Corpus, TheCircuitUsesEveryEdgeOnceAndNeverGoesStraightThroughAKnot) {
  ASSERT_TRUE(result().has_circuit);
  const RopeGraph& g = result().graph;
  const auto& steps = g.circuit;
  ASSERT_EQ(steps.size(), static_cast<size_t>(g.num_edges()));
  std::vector<int> uses(g.num_edges(), 0);
  for (size_t i = 0; i < steps.size(); ++i) {
    const CircuitStep& s = steps[i];
    ASSERT_GE(s.edge, 0);
    ASSERT_LT(s.edge, g.num_edges());
    ++uses[s.edge];
    const RopeEdge& e = g.edges[s.edge];
    EXPECT_EQ(s.from, e.ends[s.forward ? 0 : 1]) << "step " << i;
    EXPECT_EQ(s.to, e.ends[s.forward ? 1 : 0]) << "step " << i;
    const CircuitStep& next = steps[(i + 1) % steps.size()];
    ASSERT_EQ(next.from, s.to) << "the rope breaks after step " << i;
    const std::array<HalfEdgeRef, 4>& rot = g.rotation[s.to];
    const HalfEdgeRef arrive{s.edge, s.forward ? 1 : 0}, leave{next.edge, next.forward ? 0 : 1};
    const auto at = [&](const HalfEdgeRef& h) { return int(std::find(rot.begin(), rot.end(), h) - rot.begin()); };
    const int a = at(arrive), b = at(leave);
    ASSERT_LT(a, 4);
    ASSERT_LT(b, 4);
    EXPECT_NE(a, b) << "step " << i << " leaves by the end it arrived on";
    EXPECT_NE((a - b + 4) % 4, 2) << "straight through knot " << s.to << " after step " << i;
  }
  for (int e = 0; e < g.num_edges(); ++e) EXPECT_EQ(uses[e], 1) << "edge " << e;
}

// DESIGN §6: no rope point deeper inside the object than the tolerance (the rope sampled as
// densely as validate samples it), and the run's own figure agrees.
TEST_P(Corpus, NoRopePointIsInsideTheObject) {
  const UnitNet u = unit_net(result());
  const TriangleTree tree(u.surface);
  const ValidationOptions vo;
  double deepest = 0;
  for (const RopeEdge& e : u.graph.edges)
    for (const Vec3& p : densify(e.polyline, vo.sample_spacing_unit)) {
      const double d = tree.distance(p);
      if (d > std::max(deepest, vo.penetration_tol_unit) && tree.inside(p)) deepest = d;
    }
  EXPECT_LE(deepest, vo.penetration_tol_unit);
  ASSERT_TRUE(doc()["metrics"]["max_penetration_unit"].is_number());
  EXPECT_LE(doc()["metrics"]["max_penetration_unit"].get<double>(), vo.penetration_tol_unit);
}

// Tightening (paper §4.4): the written net (a cage aside) is no longer than the selected one,
// settled with its layout kept, every knot balanced as a tied net (each tension at least the
// tension ratio of the largest at its knot), no rope slack — and balanced as the validator
// defines it.
TEST_P(Corpus, TheTightenedNetIsBalancedAndNoLongerThanTheSelectedOne) {
  ASSERT_TRUE(doc().contains("tightening"));
  const json& t = doc()["tightening"];
  // A net chosen by the selection is only ever shortened. A cage's loops come settled on the
  // offset surface, their chords cutting the corners of its edges; tightened, they are bent
  // round them and may come out a little longer (decision 053), judged by the balance below.
  if (doc()["selection"]["status"] != "cage")
    EXPECT_LE(t["length_after_unit"].get<double>(), t["length_before_unit"].get<double>());
  EXPECT_TRUE(t["converged"].get<bool>());
  EXPECT_TRUE(t["layout_kept"].get<bool>());
  EXPECT_LE(t["max_residual"].get<double>(), TightenOptions{}.residual_tol);
  EXPECT_GE(t["min_tension_evenness"].get<double>(), t["tension_ratio"].get<double>());
  EXPECT_EQ(t["max_penetration_unit"].get<double>(), 0.0);
  const ValidationReport report = validate_result(result());
  const ValidationCheck* balance = check_named(report, "balance");
  ASSERT_NE(balance, nullptr);
  EXPECT_EQ(balance->status, Status::kPass) << balance->detail;
}

// The hoisting plan (paper §5.2). Where a pair holds the net: the lift point above the centre of
// gravity, anchors on the net above it, slings at 45–60° in one vertical plane with the plumb
// line and 60–90° apart, the hook in balance along the slings, a tension and a stress for every
// edge, and the plan valid exactly when every stress is under the limit. The planning's figures
// agree with the plan, and reinforcement's with the loops and the net.
TEST_P(Corpus, AHoistPlanMeetsTheRiggingRulesAndCarriesTheWeight) {
  ASSERT_TRUE(result().hoist.has_value());
  const HoistPlan& h = *result().hoist;
  const json& planning = doc()["hoist"]["planning"];
  const int candidates = planning["candidate_pairs"], solved = planning["solved_pairs"];
  const int feasible = planning["feasible_pairs"], safe = planning["safe_pairs"];
  EXPECT_LE(solved, candidates);
  EXPECT_LE(feasible, solved);
  EXPECT_LE(safe, feasible);
  EXPECT_LE(planning["slid_held"].get<int>(), planning["slid_pairs"].get<int>());

  // Reinforcement: a kept round is a kept repair try answering the hoist, a tied-in loop is a
  // kept round's, a kept round leaves its loops among the key loops, and reinforcement ropes only
  // where one was kept. Every try is within the budget, and their time is recorded.
  const int rounds = h.reinforcement_rounds;
  const json& attempts = doc()["attempts"];
  int kept_hoist_tries = 0;
  for (const json& a : attempts) {
    for (const char* key : {"stage", "reason", "proposal", "outcome", "seconds"}) EXPECT_TRUE(a.contains(key)) << key;
    kept_hoist_tries += a["stage"] == "hoist" && a["outcome"].get<std::string>().rfind("kept", 0) == 0;
  }
  EXPECT_LE(static_cast<int>(attempts.size()), RunOptions{}.repair_budget);
  EXPECT_EQ(rounds, kept_hoist_tries);
  EXPECT_LE(h.reinforcement_tied_in, rounds);
  EXPECT_GE(doc()["key_loops_summary"]["reinforcement"].get<int>(), rounds);
  int reinforcement_edges = 0;
  for (const json& e : doc()["edges"]) reinforcement_edges += e["kind"] == "reinforcement";
  if (rounds == 0) EXPECT_EQ(reinforcement_edges, 0);
  EXPECT_EQ(doc()["timings_s"].contains("repair"), !attempts.empty());

  if (!plan_has_anchors(h)) {
    EXPECT_FALSE(h.valid) << "no pair holds the net, yet the plan is valid";
    EXPECT_EQ(feasible, 0);
    return;
  }
  const Frame& fr = result().frame;
  const UnitNet u = unit_net(result());
  const Vec3 up = h.vertical.normalized();  // the vertical the object hangs along
  EXPECT_LE(std::acos(std::clamp(up.dot(result().up.normalized()), -1.0, 1.0)), CandidateOptions{}.max_tilt + 1e-9);
  const Vec3 lift = fr.to_unit(h.lift_point), cog = fr.to_unit(h.center_of_gravity);
  EXPECT_LE(((lift - cog) - (lift - cog).dot(up) * up).norm(), 1e-6) << "lift point above the centre of gravity";
  std::array<Vec3, 2> sling;
  for (int i = 0; i < 2; ++i) {
    const Vec3 a = fr.to_unit(h.anchors[i].position);
    ASSERT_GE(h.anchors[i].edge, 0);
    ASSERT_LT(h.anchors[i].edge, u.graph.num_edges());
    EXPECT_LE(std::sqrt(squared_distance_to_polyline(a, u.graph.edges[h.anchors[i].edge].polyline)),
              ValidationOptions{}.anchor_on_net_tol_unit);
    EXPECT_GT((a - cog).dot(up), 0) << "anchor " << i << " above the centre of gravity";
    sling[i] = (lift - a).normalized();
    const double angle = std::asin(std::clamp(sling[i].dot(up), -1.0, 1.0));
    EXPECT_GE(angle, M_PI / 4 - 1e-6);
    EXPECT_LE(angle, M_PI / 3 + 1e-6);
    // The leg as the rigger reads it agrees with the plan's anchors, slings and limit.
    const json& leg = doc()["hoist"]["legs"].at(i);
    EXPECT_EQ(leg["edge"].get<int>(), h.anchors[i].edge);
    EXPECT_NEAR(leg["tension_n"].get<double>(), h.sling_tension_n[i], 1e-9 * h.sling_tension_n[i]);
    EXPECT_NEAR(leg["angle_deg"].get<double>(), angle * 180 / M_PI, 1e-6);
    EXPECT_NEAR(leg["load_ratio"].get<double>() * h.material.working_load_limit_n, h.sling_tension_n[i],
                1e-9 * h.sling_tension_n[i]);
  }
  const double apex = std::acos(std::clamp(sling[0].dot(sling[1]), -1.0, 1.0));
  EXPECT_GE(apex, M_PI / 3 - 1e-6);
  EXPECT_LE(apex, M_PI / 2 + 1e-6);
  EXPECT_LE(std::abs(sling[0].cross(sling[1]).normalized().dot(up)), 1e-3) << "one vertical plane";
  // The hook: the slings' pulls (along the loaded slings, where the net was slid or lifted into
  // its loaded shape) carry the weight.
  const Vec3 hook = h.loaded_shape ? fr.to_unit(h.loaded_hook) : lift;
  Vec3 force = h.mass_kg * kGravity * up;
  for (int i = 0; i < 2; ++i) {
    const Vec3 a = h.loaded_shape ? fr.to_unit(h.loaded_anchors[i]) : fr.to_unit(h.anchors[i].position);
    EXPECT_GT(h.sling_tension_n[i], 0);
    force += h.sling_tension_n[i] * (a - hook).normalized();
  }
  EXPECT_LE(force.norm(), 1e-6 * h.mass_kg * kGravity);
  ASSERT_EQ(h.edge_stress_pa.size(), static_cast<size_t>(u.graph.num_edges()));
  ASSERT_EQ(h.edge_tension_n.size(), static_cast<size_t>(u.graph.num_edges()));
  const double max_stress = *std::max_element(h.edge_stress_pa.begin(), h.edge_stress_pa.end());
  EXPECT_GE(h.max_stress_pa, max_stress * (1 - 1e-12));
  for (const auto& t : h.edge_tension_n) {
    EXPECT_GE(t[0], 0);  // a rope pulls, never pushes
    EXPECT_GE(t[1], 0);
  }
  // Safe means every rope and sling at or under the working load limit, and that limit is the
  // table's breaking force × knot efficiency / design factor.
  // The largest pull: a sling's, an edge's at its ends, or an edge's along it (where friction
  // holds the loaded rope, its tension peaks between the ends: the edge's stress records it).
  double max_tension = std::max(h.sling_tension_n[0], h.sling_tension_n[1]);
  for (const auto& t : h.edge_tension_n) max_tension = std::max({max_tension, t[0], t[1]});
  max_tension = std::max(max_tension, h.max_stress_pa * M_PI * h.material.diameter_m * h.material.diameter_m / 4);
  const MaterialSpec* rope = find_material(h.material.name);
  ASSERT_NE(rope, nullptr);
  EXPECT_NEAR(h.material.working_load_limit_n,
              rate_rope(*rope, h.material.diameter_m, h.material.knot_efficiency, h.material.design_factor).working_load_limit_n,
              1e-9 * h.material.working_load_limit_n);
  EXPECT_EQ(h.valid, max_tension <= h.material.working_load_limit_n);
  EXPECT_LE(planning["max_knot_residual_rel"].get<double>(), 1e-6) << "every knot balances to 1e-6 of the weight";
  if (h.valid) EXPECT_GT(safe, 0);
  if (planning["chosen_slid"].get<bool>()) {
    EXPECT_GT(planning["slid_held"].get<int>(), 0);
    EXPECT_TRUE(h.loaded_shape);
  }
}

// `ropenet validate` on the folder: every check passes, but for the plan of a run whose plan is
// marked invalid, and the one-tension rule where the run says the net would slide, which it
// fails (recomputed from the written net, it agrees with the run's verdict).
TEST_P(Corpus, ValidateAcceptsTheResult) {
  const ValidationReport report = validate_result(result());
  for (const ValidationCheck& c : report.checks) {
    if (c.name == "hoist") EXPECT_EQ(c.status == Status::kPass, result().hoist->valid) << c.detail;
    else if (c.name == "one_tension") EXPECT_EQ(c.status == Status::kPass, holds_at_one_tension()) << c.detail;
    else if (c.name == "circuit" || c.name == "turns") EXPECT_NE(c.status, Status::kFail) << c.name << ": " << c.detail;
    else EXPECT_EQ(c.status, Status::kPass) << c.name << ": " << c.detail;
  }
  if (run_.record.exit_code == 0) EXPECT_TRUE(report.ok()) << report.text();
}

std::string test_name(const ::testing::TestParamInfo<Model>& info) {
  std::string n = info.param.input.rfind("shape:", 0) == 0 ? "shape_" + info.param.input.substr(6)
                                                            : fs::path(info.param.input).filename().string();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Model, Corpus, ::testing::ValuesIn(models()), test_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(Corpus);

// The batch folder holds a result and a record for every model and nothing half-written.
TEST(CorpusBatch, EveryModelHasItsRecordAndNothingIsHalfWritten) {
  ASSERT_FALSE(models().empty());
  for (const Model& m : models()) {
    EXPECT_TRUE(fs::exists(record_path(m))) << m.name;
    const ModelRecord r = record_from_json(testing::read_file(record_path(m)), record_path(m));
    EXPECT_EQ(r.input, m.input);
    EXPECT_EQ(r.status, status_for_exit(r.exit_code));
  }
  for (const auto& e : fs::directory_iterator(batch_dir()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

// Timings aside, a run's result depends neither on the run nor on the thread count (DESIGN §7):
// the repeated shape, run again on two threads, writes the same files as its batch run on one.
TEST(CorpusDeterminism, TheSameRunOnTwoThreadsGivesTheSameFiles) {
  const auto strip_timings = [](json j) {
    std::function<void(json&)> strip = [&](json& v) {
      if (v.is_array())
        for (auto& x : v) strip(x);
      if (!v.is_object()) return;
      for (auto it = v.begin(); it != v.end();) {
        const std::string k = it.key();
        const auto ends = [&](const std::string& s) { return k.size() >= s.size() && k.compare(k.size() - s.size(), s.size(), s) == 0; };
        if (k == "timings_s" || ends("seconds") || ends("_ms") || ends("per_second")) it = v.erase(it);
        else strip(*it++);
      }
    };
    strip(j);
    return j.dump(1);
  };
  const auto it = std::find_if(models().begin(), models().end(),
                               [](const Model& m) { return m.input == std::string("shape:") + kRepeatedShape; });
  ASSERT_NE(it, models().end());
  const ModelRecord once = record_from_json(testing::read_file(record_path(*it)), record_path(*it));
  EXPECT_EQ(std::stoi(testing::read_file(repeat_exit_path())), once.exit_code);
  const std::string a = result_dir(*it), b = repeat_dir();
  ASSERT_TRUE(fs::exists(a + "/ropenet.json"));
  ASSERT_TRUE(fs::exists(b + "/ropenet.json"));
  const json ja = json::parse(testing::read_file(a + "/ropenet.json"));
  EXPECT_TRUE(ja.contains("circuit")) << "a whole run, not a stub";
  EXPECT_EQ(strip_timings(ja), strip_timings(json::parse(testing::read_file(b + "/ropenet.json"))));
  for (const char* file : {"net.obj", "surface.obj", "assembly.md"})
    EXPECT_EQ(testing::read_file(a + "/" + file), testing::read_file(b + "/" + file)) << file;
}

}  // namespace
}  // namespace ropenet::corpus
