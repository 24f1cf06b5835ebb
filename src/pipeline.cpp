// Stage order, timing and stop-after (DESIGN §1, §5).
#include "ropenet/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

#include "ropenet/core/errors.h"
#include "ropenet/core/knot_geometry.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/hoist/materials.h"
#include "ropenet/hoist/reinforcement_loops.h"
#include "ropenet/intake/shapes.h"
#include "ropenet/network/tie_in_loop.h"
#include "ropenet/tighten/net_metrics.h"

namespace ropenet {
namespace {

IntakeOptions intake_options(const RunOptions& o) {
  IntakeOptions io;
  io.target_faces = o.target_faces;
  io.up = o.up;
  io.height_m = o.height_m;
  io.unit_m = o.unit_m;
  io.mass_kg = o.mass_kg;
  io.density_kg_m3 = o.density_kg_m3;
  io.repair.forced_alpha_unit = o.envelope;
  return io;
}

KeyLoopsOptions loops_options(const RunOptions& o) {
  KeyLoopsOptions lo;
  lo.sdf.threads = o.threads;
  lo.segmentation.clusters = o.sdf_clusters;
  lo.segmentation.smoothing = o.sdf_smoothing;
  return lo;
}

}  // namespace

double rope_radius_unit(const IntakeResult& intake, const RunOptions& options) {
  const double radius_m = options.rope_diameter_mm / 2000.0;
  return radius_m / intake.meters_per_unit * intake.frame.scale;
}

double rope_clearance_unit(const IntakeResult& intake, const RunOptions& options) {
  return std::max(rope_radius_unit(intake, options), kClearanceFloor * mean_edge_length(intake.surface));
}

namespace {

// Runs one stage, timing it; `body` does the work and fills `result`.
template <class Body>
void run_stage(Stage stage, RunResult& result, Progress* progress, Body&& body) {
  const auto start = std::chrono::steady_clock::now();
  if (progress) progress->stage_begin(stage_name(stage));
  body();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (progress) progress->stage_end(stage_name(stage), seconds);
  result.timings.push_back({stage_name(stage), seconds});
  result.completed.push_back(stage);
}

// Tightness (eq. 14) and penetration of the tightened net, into its stats.
void measure_tightened_net(const TriMesh& surface, TightenResult& t, const TightenOptions& used) {
  const SurfaceDistance distance(surface);
  TightnessOptions to;
  to.clearance = used.rope_radius;
  to.contact = used.rope_radius + 1e-3;
  to.spacing = mean_edge_length(surface);
  const Tightness tight = net_tightness(distance, t.graph, to);
  TightenStats& st = t.stats;
  st.tightness_max = tight.max;
  st.tightness_min = tight.min;
  st.tightness_mean = tight.mean;
  st.tightness_edges = tight.sampled_edges;
  st.tightness_step = to.step;
  st.max_penetration = max_penetration(distance, t.graph);
}

// Hoist planning (paper §5.2) on the tightened net.
void plan_hoist_stage(RunResult& result, const RunOptions& options, Progress* progress) {
  HoistOptions ho;
  ho.material = options.material;
  ho.rope_diameter_m = options.rope_diameter_mm / 1000.0;
  ho.design_factor = options.design_factor;
  ho.lift_height = options.lift_height;
  ho.friction = options.friction;
  ho.threads = options.threads;
  ho.rope_radius = rope_clearance_unit(result.intake, options);
  ho.meters_per_unit = result.intake.meters_per_unit / result.intake.frame.scale;
  HoistResult h = plan_hoist(result.intake.surface, *result.net, result.intake.center_of_gravity, result.intake.up,
                             result.intake.mass_kg, ho);
  const HoistStats& st = h.stats;
  if (progress)
    progress->note(std::to_string(st.candidate_pairs) + " candidate anchor pairs, " + std::to_string(st.solved_pairs) +
                   " solved, " + std::to_string(st.feasible_pairs) + " hold, " + std::to_string(st.safe_pairs) +
                   " under the limit; lift height " + std::to_string(st.lift_height).substr(0, 4) +
                   ", max stress " + std::to_string(st.max_stress_ratio).substr(0, 5) + " of the limit");
  if (progress && st.slid_pairs > 0)
    progress->note(std::to_string(st.slid_pairs) + " pairs slid on the object (no other statics held them), " +
                   std::to_string(st.slid_held) + " hold");
  if (progress && h.found) {
    const HoistPlan& p = h.plan;
    auto fixed = [](double x, int digits) {
      std::ostringstream o;
      o << std::fixed << std::setprecision(digits) << x;
      return o.str();
    };
    std::string note = "slings cut to " + fixed(p.sling_length_m[0], 3) + " m and " + fixed(p.sling_length_m[1], 3) + " m";
    if (p.unleveled_tilt_deg > 0)
      note += ", one shortened to level the object (it would hang " + fixed(p.unleveled_tilt_deg, 1) +
              "° off level); it hangs " + fixed(p.tilt_deg, 1) + "° off level across the slings' plane";
    else if (p.loaded_shape)
      note += "; it hangs " + fixed(p.tilt_deg, 1) + "° off level";
    progress->note(note);
  }
  if (progress) {
    progress->fact("candidate_pairs", st.candidate_pairs);
    progress->fact("feasible_pairs", st.feasible_pairs);
    if (st.feasible_pairs > 0) progress->fact("max_stress_ratio", st.max_stress_ratio);
    progress->fact("hoist_valid", h.plan.valid ? "yes" : "no");
  }
  result.hoist = h.plan;
  result.hoist_stats = st;
  if (h.plan.valid) result.metrics.stress_sum = st.stress_sum;
}

// The rope's circuit and the guide (paper §5.3), starting at the highest knot: the one a
// rigger working from above reaches first.
void assemble_stage(RunResult& result, const RunOptions& options, Progress* progress) {
  RopeGraph& net = *result.net;
  const CircuitResult circuit = rope_circuit(net, highest_knot(net, result.intake.up));
  net.circuit = circuit.steps;
  result.assembly = make_assembly_guide(net, circuit, result.intake.meters_per_unit / result.intake.frame.scale,
                                        options.rope_diameter_mm / 1000.0);
  if (progress)
    progress->note("one rope through " + std::to_string(circuit.steps.size()) + " edges from knot " +
                   std::to_string(circuit.start_knot) + " (" + std::to_string(circuit.switches) +
                   " pairings switched); cut " + std::to_string(result.assembly->cut_length_m).substr(0, 5) + " m");
}

// --- the stages: each reads what earlier stages left in `result` and adds its own ----------

void intake_stage(const RawMesh& input, const RunOptions& options, Progress* progress, RunResult& result) {
  result.intake = compute_intake(input, intake_options(options), progress);
  if (progress) {
    progress->fact("faces_in", result.intake.input_faces);
    progress->fact("repair", result.intake.repair);
    progress->fact("meters_per_unit_frame", result.intake.meters_per_unit / result.intake.frame.scale);
  }
}

void loops_stage(const RunOptions& options, Progress* progress, RunResult& result) {
  result.loops = compute_key_loops(result.intake.surface, loops_options(options));
  if (progress) {
    for (const std::string& note : result.loops->notes) progress->note(note);
    progress->fact("key_loops", result.loops->loops.size());
  }
}

void field_stage(Progress* progress, RunResult& result) {
  result.field = compute_cross_field(result.intake.surface, result.loops->loops);
  if (progress) progress->note(std::to_string(result.field->singularities.size()) + " singularities");
}

void curves_stage(const RunOptions& options, Progress* progress, RunResult& result) {
  TraceOptions to;
  to.threads = options.threads;
  result.curves = trace_assistant_curves(result.intake.surface, result.loops->loops, *result.field, to);
  if (progress)
    progress->note(std::to_string(result.curves->stats.kept) + " of " + std::to_string(result.curves->stats.traced) +
                   " assistant curves kept");
}

SelectOptions select_options(const RunOptions& options, const RunResult& result) {
  SelectOptions so;
  so.rope_radius = rope_clearance_unit(result.intake, options);
  so.k1 = options.k1;
  so.k2 = options.k2;
  so.seed = options.seed;
  so.node_limit = options.selection_node_limit;
  so.excluded_curves = result.excluded_curves;
  so.excluded_loops = result.excluded_loops;
  return so;
}

// The curve selection (eqs. 2–9) into `result`, and its figures to the log.
void select_net(const RunOptions& options, Progress* progress, RunResult& result) {
  SelectResult sel = select_rope_net(result.intake.surface, result.loops->loops, *result.curves,
                                     select_options(options, result));
  if (progress) {
    progress->note(std::to_string(sel.graph.num_nodes()) + " knots, " + std::to_string(sel.graph.num_edges()) +
                   " rope edges from " + std::to_string(sel.stats.selected) + " of " +
                   std::to_string(sel.stats.candidates) + " curves (" + std::to_string(sel.stats.rounds) + " solves)");
    for (const std::string& r : sel.stats.relaxations) progress->note("relaxed: " + r);
    progress->fact("knots", sel.graph.num_nodes());
    progress->fact("rope_length_unit", sel.graph.total_length());
  }
  result.net = std::move(sel.graph);
  result.selection = sel.stats;
  result.selected_curves = std::move(sel.selected);
}

void select_stage(const RunOptions& options, Progress* progress, RunResult& result) {
  select_net(options, progress, result);
}

// The tightened net and its figures into `result`.
void accept_tightened(RunResult& result, TightenResult& t, const TightenOptions& used, Progress* progress) {
  measure_tightened_net(result.intake.surface, t, used);
  result.net = std::move(t.graph);
  result.tightening = t.stats;
  result.metrics.max_knot_residual = t.stats.max_residual;
  result.metrics.max_penetration_unit = t.stats.max_penetration;
  if (t.stats.tightness_edges > 0) result.metrics.tightness = t.stats.tightness_max;
  if (progress) {
    progress->fact("max_penetration_unit", t.stats.max_penetration);
    if (t.stats.tightness_edges > 0) progress->fact("tightness", t.stats.tightness_max);
  }
}

// Why a tightened net may not be written (DESIGN §6: it keeps its layout and balances its
// knots); empty if it may.
std::string unwritable(const TightenStats& st, const TightenOptions& used) {
  if (!st.layout_kept) return "tightening changed the net's layout (a rope slid across a knot); not written";
  if (!st.converged)
    return "tightening stopped short of force balance (max knot residual " +
           std::to_string(st.max_residual).substr(0, 6) + " > " + std::to_string(used.residual_tol) +
           "); not written";
  if (st.bent_points > 0)
    return "tightening left " + std::to_string(st.bent_points) + " rope point(s) bending in mid-air; not written";
  return "";
}

// The selected assistant curves that pass within `reach` of one of `knots` (positions in the
// selected net, where the knots are the curves' crossings). A knot no curve passes (a cap's, or
// a crossing of key loops) stands for the knots its edges lead to.
std::vector<int> curves_through(const RunResult& result, const std::vector<int>& knots, double reach) {
  const RopeGraph& net = *result.net;
  const auto passes = [&](int c, int k) {
    return squared_distance_to_polyline(net.nodes[k], result.curves->curves[c].curve.polyline()) <= reach * reach;
  };
  const std::vector<std::vector<HalfEdgeRef>> incident = incident_halfedges(net);
  std::vector<int> through;
  const auto add = [&](int c) {
    if (std::find(through.begin(), through.end(), c) == through.end()) through.push_back(c);
  };
  for (int k : knots) {
    bool any = false;
    for (int c : result.selected_curves)
      if (passes(c, k)) add(c), any = true;
    if (any) continue;
    for (const HalfEdgeRef& h : incident[k])
      for (int c : result.selected_curves)
        if (passes(c, net.edges[h.edge].ends[1 - h.end])) add(c);
  }
  std::sort(through.begin(), through.end());
  return through;
}

// The key loops that cross at any of `knots`: two or more loops passing within `reach` of it.
std::vector<int> loops_crossing_at(const RunResult& result, const std::vector<int>& knots, double reach) {
  std::vector<int> crossing;
  for (int k : knots) {
    std::vector<int> here;
    for (int l = 0; l < static_cast<int>(result.loops->loops.size()); ++l)
      if (squared_distance_to_polyline(result.net->nodes[k], result.loops->loops[l].curve.polyline()) <= reach * reach)
        here.push_back(l);
    if (here.size() >= 2) crossing.insert(crossing.end(), here.begin(), here.end());
  }
  std::sort(crossing.begin(), crossing.end());
  crossing.erase(std::unique(crossing.begin(), crossing.end()), crossing.end());
  return crossing;
}

// The net selected again with `items` added to the left-out list `left_out` (the curves or the
// key loops of `result`); false (and nothing added) where that net cannot be built.
bool chosen_again_leaving_out(std::vector<int>& left_out, const std::vector<int>& items, const RunOptions& options,
                              Progress* progress, RunResult& result) {
  const size_t before = left_out.size();
  left_out.insert(left_out.end(), items.begin(), items.end());
  try {
    select_net(options, progress, result);
    return true;
  } catch (const NoNetError& e) {
    if (progress) progress->note(std::string("the net chosen again: ") + e.what());
    left_out.resize(before);
    return false;
  }
}

// Whether a net chosen again failed as the one before: the same worst residual at the same length.
bool comes_back_the_same(const TightenStats& now, const TightenStats& before) {
  return std::abs(now.max_residual - before.max_residual) <= 1e-6 * now.max_residual &&
         std::abs(now.length_after - before.length_after) <= 1e-3 * now.length_after;
}

// The net selected again without the first key loop that crosses another at one of `knots` and
// can be left out; false (nothing left out) where there is none.
bool chosen_again_without_a_crossing_loop(const std::vector<int>& knots, double reach, const RunOptions& options,
                                          Progress* progress, RunResult& result) {
  for (int l : loops_crossing_at(result, knots, reach))
    if (std::find(result.excluded_loops.begin(), result.excluded_loops.end(), l) == result.excluded_loops.end() &&
        chosen_again_leaving_out(result.excluded_loops, {l}, options, progress, result)) {
      if (progress) progress->note("the net chosen again failed as the one before at a crossing of key loops: loop " +
                                   std::to_string(l) + " left out");
      return true;
    }
  return false;
}

void tell_tightening(const TightenStats& st, Progress* progress) {
  if (!progress) return;
  progress->note("rope " + std::to_string(st.length_before).substr(0, 6) + " → " +
                 std::to_string(st.length_after).substr(0, 6) + " (unit frame), max knot residual " +
                 std::to_string(st.max_residual).substr(0, 6) + ", " + std::to_string(st.rounds) +
                 " rounds of knot moves");
  progress->fact("rope_length_unit", st.length_after);
  progress->fact("max_knot_residual", st.max_residual);
}

std::string after_reselections(int times) {
  return times == 0 ? "" : " (after choosing the net " + std::to_string(times) + " more time" + (times > 1 ? "s)" : ")");
}

// Tightening (paper §5.1). A net that does not settle — a knot out of its order or out of
// balance — is chosen again without the assistant curves through its unsettled knots, at most
// options.reselections times: the relaxation cannot mend a knot its curves' drawing makes
// one-sided or out of order (docs/design-notes.md, "A net chosen again"). Exclusions add up, so
// no net comes back.
void tighten_stage(const RunOptions& options, Progress* progress, RunResult& result) {
  TightenOptions to;
  to.rope_radius = rope_clearance_unit(result.intake, options);
  to.friction = options.friction;
  std::optional<TightenStats> before;
  const double reach = kKnotSizeRadii * to.rope_radius;  // of a knot: the curves and loops through it
  for (int attempt = 0;; ++attempt) {
    TightenResult t = tighten_net(result.intake.surface, *result.net, to);
    tell_tightening(t.stats, progress);
    const std::string failure = unwritable(t.stats, to);
    if (failure.empty()) {
      accept_tightened(result, t, to, progress);
      return;
    }
    // The same worst residual on a net of the same length: the curves left out were stand-ins
    // for others alike, and the same knot came back; choosing again would only repeat it. Where
    // that knot is a crossing of key loops, no choice of curves moves it, but the net without
    // one of those loops is another net.
    if (before && comes_back_the_same(t.stats, *before)) {
      if (attempt >= options.reselections ||
          !chosen_again_without_a_crossing_loop(t.stats.unsettled_knots, reach, options, progress, result)) {
        if (progress) progress->note("the net chosen again fails as the one before: not chosen again");
        throw NoNetError(failure + after_reselections(attempt));
      }
      before.reset();
      result.selection->reselections = attempt + 1;
      result.selection->excluded_curves = static_cast<int>(result.excluded_curves.size());
      continue;
    }
    before = t.stats;
    const std::vector<int> through = curves_through(result, t.stats.unsettled_knots, reach);
    if (attempt >= options.reselections || through.empty()) {
      if (progress && through.empty()) progress->note("no assistant curve passes the unsettled knots");
      throw NoNetError(failure + after_reselections(attempt));
    }
    if (progress)
      progress->note(failure.substr(0, failure.find(';')) + ": choosing the net again without the " +
                     std::to_string(through.size()) + " curves through its " +
                     std::to_string(t.stats.unsettled_knots.size()) + " unsettled knots");
    // Where the net chosen without them all cannot be built, without each alone (the first few).
    bool chosen = chosen_again_leaving_out(result.excluded_curves, through, options, progress, result);
    for (size_t i = 0; !chosen && through.size() > 1 && i < std::min<size_t>(through.size(), 3); ++i)
      chosen = chosen_again_leaving_out(result.excluded_curves, {through[i]}, options, progress, result);
    if (!chosen) throw NoNetError(failure + after_reselections(attempt));
    result.selection->reselections = attempt + 1;
    result.selection->excluded_curves = static_cast<int>(result.excluded_curves.size());
  }
}

void stage_body(Stage stage, const RawMesh& input, const RunOptions& options, Progress* progress, RunResult& result) {
  switch (stage) {
    case Stage::kIntake: return intake_stage(input, options, progress, result);
    case Stage::kLoops: return loops_stage(options, progress, result);
    case Stage::kField: return field_stage(progress, result);
    case Stage::kCurves: return curves_stage(options, progress, result);
    case Stage::kSelect: return select_stage(options, progress, result);
    case Stage::kTighten: return tighten_stage(options, progress, result);
    case Stage::kHoist: return plan_hoist_stage(result, options, progress);
    case Stage::kAssembly: return assemble_stage(result, options, progress);
    default: throw NotImplementedError(stage_name(stage));
  }
}

// The points at fraction `at` of their length of the edges whose stress in the plan found is
// over the limit.
std::vector<Vec3> overloaded_points(const RunResult& result, double at) {
  std::vector<Vec3> points;
  const HoistPlan& plan = *result.hoist;
  for (size_t e = 0; e < plan.edge_stress_pa.size() && e < result.net->edges.size(); ++e)
    if (plan.edge_stress_pa[e] > plan.material.yield_pa) {
      const Polyline& line = result.net->edges[e].polyline;
      points.push_back(point_at_arc_length(line, at * polyline_length(line)));
    }
  return points;
}

// Progress of a reinforcement round: its notes go through, its facts do not (a round that is
// not kept must not leave its knots or lengths in the log); the kept net's are told after.
class RoundProgress : public Progress {
 public:
  explicit RoundProgress(Progress* to) : to_(to) {}
  void note(const std::string& text) override {
    if (to_) to_->note(text);
  }

 private:
  Progress* to_;
};

// The facts of the net and plan a run ends with.
void tell_net_facts(const RunResult& r, Progress* progress) {
  if (!progress) return;
  progress->fact("key_loops", r.loops->loops.size());
  progress->fact("knots", r.net->num_nodes());
  progress->fact("rope_length_unit", r.net->total_length());
  if (r.tightening) {
    progress->fact("max_knot_residual", r.tightening->max_residual);
    progress->fact("max_penetration_unit", r.tightening->max_penetration);
    if (r.tightening->tightness_edges > 0) progress->fact("tightness", r.tightening->tightness_max);
  }
  if (r.hoist_stats) {
    progress->fact("candidate_pairs", r.hoist_stats->candidate_pairs);
    progress->fact("feasible_pairs", r.hoist_stats->feasible_pairs);
    if (r.hoist_stats->feasible_pairs > 0) progress->fact("max_stress_ratio", r.hoist_stats->max_stress_ratio);
  }
  if (r.hoist) progress->fact("hoist_valid", r.hoist->valid ? "yes" : "no");
}

// A reinforced round is kept only if its plan is safe or less overloaded than the one before
// (any plan that holds is better than none).
bool plans_better(const RunResult& next, const RunResult& before, bool none_held_before) {
  return next.hoist->valid || (next.hoist_stats->feasible_pairs > 0 &&
                               (none_held_before || next.hoist->max_stress_pa < before.hoist->max_stress_pa));
}

// Paper §5.2: the loops join the key loops and the net is made again around them (field,
// curves, selection, tightening, plan). Throws NoNetError where that net cannot be made or
// tightened.
std::optional<RunResult> remade_around(const RawMesh& input, const RunOptions& options, Progress* progress,
                                       const RunResult& result, const std::vector<KeyLoop>& loops) {
  RunResult next = result;
  next.loops->loops.insert(next.loops->loops.end(), loops.begin(), loops.end());
  RunOptions round_options = options;
  round_options.selection_node_limit = options.reinforcement_node_limit;
  round_options.reselections = 0;
  next.excluded_curves.clear();  // indices into the curves traced before
  for (Stage stage : {Stage::kField, Stage::kCurves, Stage::kSelect, Stage::kTighten, Stage::kHoist})
    stage_body(stage, input, round_options, progress, next);
  return next;
}

// The loops tied into the tightened net as it stands, a knot wherever one crosses a rope
// (docs/design-notes.md, "Tying a loop into the net"); the net is tightened and planned again.
// None if no loop can be tied in; throws NoNetError where the net does not tighten.
std::optional<RunResult> tied_into_net(const RawMesh& input, const RunOptions& options, Progress* progress,
                                       const RunResult& result, const std::vector<KeyLoop>& loops) {
  const SurfaceDistance distance(result.intake.surface);
  TieInOptions tie;
  tie.clearance = rope_clearance_unit(result.intake, options);
  tie.min_gap = kKnotSizeRadii * tie.clearance;
  tie.max_rise = tie.min_gap;
  RunResult next = result;
  int tied = 0;
  for (size_t i = 0; i < loops.size(); ++i) {
    const TieInResult t = tie_in_loop(distance, *next.net, loops[i].curve, tie);
    if (!t.net) {
      if (progress) progress->note("loop " + std::to_string(i) + " not tied in: " + t.why_not);
      continue;
    }
    if (progress) progress->note("loop " + std::to_string(i) + " tied in at " + std::to_string(t.crossings) + " knots");
    next.net = *t.net;
    next.loops->loops.push_back(loops[i]);
    ++tied;
  }
  if (tied == 0) return std::nullopt;
  RunOptions round_options = options;
  round_options.reselections = 0;  // the net is the one it was tied into, not a new choice
  for (Stage stage : {Stage::kTighten, Stage::kHoist}) stage_body(stage, input, round_options, progress, next);
  return next;
}

// The points a round's loops go through: the midpoints of the edges over the limit or, where
// no pair holds (so none is overloaded: the net itself is short of anchors — all on one side of
// the plumb line, or none where the slings reach), where the plumb line enters the object from
// above: a loop over the top crosses the plumb line's vertical planes on both sides
// (docs/design-notes.md, "Reinforcing a net no pair can hold"). Empty: nothing to reinforce.
std::vector<Vec3> reinforcement_points(const RunResult& result, double at, Progress* progress) {
  std::vector<Vec3> through = overloaded_points(result, at);
  const bool none_held = result.hoist_stats->feasible_pairs == 0;
  if (through.empty() && none_held)
    if (const std::optional<Vec3> top =
            top_on_plumb_line(result.intake.surface, result.intake.center_of_gravity, result.intake.up)) {
      through.push_back(*top);
      if (progress) progress->note("reinforcement: no anchor pair holds the net: a loop over the top of the object");
    }
  if (through.empty() && progress)
    progress->note(none_held ? "reinforcement: no anchor pair holds the net and the plumb line misses the object: "
                               "nothing to reinforce"
                             : "reinforcement: no edge is over the limit: nothing to reinforce");
  return through;
}

// One round with the loops found: the paper's way first, the net made again around them; where
// that net cannot be made, does not tighten or plans no better, the loops tied into the net as
// it stands. Where no pair holds the net at all, the tie-in goes first: the net lacks anchors,
// not strength, and a rigger would add the rope to the net he has (and the net made again, a
// different net, is the slower and the less likely to help: on spot, the bunny and the table it
// never did). The round's result if one way plans better than `result` (`tied_in` says which).
std::optional<RunResult> reinforced(const RawMesh& input, const RunOptions& options, Progress* progress,
                                    const RunResult& result, const std::vector<KeyLoop>& loops, int round,
                                    bool& tied_in) {
  const std::string label = "reinforcement round " + std::to_string(round) + ": ";
  const bool none_held = result.hoist_stats->feasible_pairs == 0;
  RoundProgress round_progress(progress);
  for (const bool tie : none_held ? std::array<bool, 2>{true, false} : std::array<bool, 2>{false, true}) {
    std::string why_not;
    try {
      std::optional<RunResult> tried = tie ? tied_into_net(input, options, &round_progress, result, loops)
                                           : remade_around(input, options, &round_progress, result, loops);
      if (!tried) continue;  // no loop could be tied in (each said why)
      if (plans_better(*tried, result, none_held)) {
        tied_in = tie;
        return tried;
      }
      why_not = tried->hoist_stats->feasible_pairs == 0
                    ? "no anchor pair holds its net either"
                    : "max stress " + std::to_string(tried->hoist_stats->max_stress_ratio).substr(0, 5) +
                          " of the limit, no better than " + std::to_string(result.hoist_stats->max_stress_ratio).substr(0, 5);
    } catch (const NoNetError& e) {
      why_not = e.what();
    }
    if (progress) progress->note(label + (tie ? "tied in: " : "made again: ") + why_not);
  }
  if (progress) progress->note(label + "the net of round " + std::to_string(round - 1) + " is kept");
  return std::nullopt;
}

// Paper §5.2, loop reinforcement: while no plan keeps every rope under the limit, closed
// field-aligned loops through the overloaded edges (or over the top, where no pair holds) join
// the net, made again around them or tied into it (`reinforced`). A round that finds no loop, or
// whose net plans no better either way, ends the reinforcement with the last net kept. Its time
// is recorded as the pseudo-stage "reinforce".
void reinforce(const RawMesh& input, const RunOptions& options, Progress* progress, RunResult& result) {
  const auto start = std::chrono::steady_clock::now();
  bool ran = false;
  for (int round = 1; round <= options.reinforcement_rounds && result.hoist && !result.hoist->valid; ++round) {
    // The loops go through the overloaded edges' midpoints; where no net with them plans
    // better, through the points at a third and two thirds of those edges (a loop beside the
    // midpoint may tie in where the midpoint's would put a knot too close to one of the net's).
    bool tied_in = false;
    std::optional<RunResult> next;
    for (const double at : {0.5, 1.0 / 3, 2.0 / 3}) {
      const std::vector<Vec3> through = reinforcement_points(result, at, at == 0.5 ? progress : nullptr);
      if (through.empty()) break;
      if (!ran && progress) progress->stage_begin("reinforce");
      ran = true;
      if (at != 0.5 && progress)
        progress->note("reinforcement: loops through the overloaded edges at " + std::string(at < 0.5 ? "a third" : "two thirds") +
                       " of their length instead");
      const ReinforcementLoops added =
          reinforcement_loops(result.intake.surface, *result.field, result.loops->loops, through);
      if (progress)
        for (const std::string& note : added.notes) progress->note(note);
      if (!added.loops.empty()) next = reinforced(input, options, progress, result, added.loops, round, tied_in);
      if (next || result.hoist_stats->feasible_pairs == 0) break;  // the top (no pair held) is one point
    }
    if (!next) break;
    next->hoist->reinforcement_rounds = round;
    next->hoist->reinforcement_tied_in = result.hoist->reinforcement_tied_in + (tied_in ? 1 : 0);
    result = std::move(*next);
    if (progress) progress->fact("reinforcement_rounds", round);
  }
  if (!ran) return;
  tell_net_facts(result, progress);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (progress) progress->stage_end("reinforce", seconds);
  result.timings.push_back({"reinforce", seconds});
}

}  // namespace

RawMesh load_input(const std::string& path) {
  const std::string prefix = "shape:";
  if (path.rfind(prefix, 0) == 0) {
    const std::string name = path.substr(prefix.size());
    TriMesh mesh;
    try {
      mesh = make_shape(name);
    } catch (const std::invalid_argument& e) {
      throw InputError(path, 0, e.what());
    }
    RawMesh raw;
    raw.format = "shape";
    raw.source = path;
    for (int v = 0; v < mesh.num_vertices(); ++v) raw.points.push_back(mesh.vertex(v));
    for (int f = 0; f < mesh.num_faces(); ++f)
      raw.polygons.push_back({mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)});
    return raw;
  }
  RawMesh raw = read_mesh(path);
  raw.source = path;
  return raw;
}

RunResult run_pipeline(const RawMesh& input, const std::string& input_path,
                       const RunOptions& options, Progress* progress) {
  if (options.k1 < 1 || options.k2 < options.k1)
    throw UsageError("--k1 and --k2 must satisfy 1 <= k1 <= k2");
  if (!(options.rope_diameter_mm > 0)) throw UsageError("--rope-diameter-mm must be positive");
  if (!find_material(options.material))
    throw UsageError("unknown --material '" + options.material + "' (known: " + material_names() + ")");
  if (!(options.lift_height > 0)) throw UsageError("--lift-height must be positive");
  if (!(options.friction >= 0 && options.friction <= 2)) throw UsageError("--friction must be between 0 and 2");
  if (!(options.design_factor >= 1)) throw UsageError("--design-factor must be at least 1");
  if (options.sdf_clusters < 2 || options.sdf_clusters > 20)
    throw UsageError("--sdf-clusters must be between 2 and 20");
  if (!(options.sdf_smoothing >= 0 && options.sdf_smoothing <= 10))
    throw UsageError("--sdf-smoothing must be between 0 and 10");
  if (options.max_input_faces < 1) throw UsageError("--max-input-faces must be positive");
  if (static_cast<long>(input.polygons.size()) > options.max_input_faces)
    throw InputError(input.source.empty() ? input_path : input.source, 0,
                     std::to_string(input.polygons.size()) + " faces, over the limit of " +
                         std::to_string(options.max_input_faces) + " (--max-input-faces)");
  const auto start = std::chrono::steady_clock::now();
  RunResult result;
  result.input_path = input_path;
  result.options = options;

  for (Stage stage : kAllStages) {
    run_stage(stage, result, progress, [&] { stage_body(stage, input, options, progress, result); });
    if (stage == Stage::kHoist) reinforce(input, options, progress, result);
    if (stage == options.stop_after) break;
  }
  result.total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace ropenet
