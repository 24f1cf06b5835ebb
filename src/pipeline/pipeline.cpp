// The stages in order, timed, up to stop-after, and the one repair loop (DESIGN §1, §5).
#include "ropenet/pipeline.h"

#include <algorithm>
#include <chrono>

#include "pipeline/stage_calls.h"
#include "ropenet/core/errors.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/core/work_meter.h"
#include "ropenet/intake/rope_size.h"
#include "ropenet/intake/shapes.h"
#include "ropenet/network/tie_in_loop.h"

namespace ropenet {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Runs one stage, telling the progress log; its wall time.
template <class Body>
double timed(Stage stage, Progress* progress, Body&& body) {
  const auto start = Clock::now();
  if (progress) progress->stage_begin(stage_name(stage));
  body();
  const double seconds = seconds_since(start);
  if (progress) progress->stage_end(stage_name(stage), seconds);
  return seconds;
}

bool runs(Stage stage, const RunOptions& options) { return static_cast<int>(stage) <= static_cast<int>(options.stop_after); }

bool same_loops(const std::vector<KeyLoop>& a, const std::vector<KeyLoop>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].curve.points != b[i].curve.points) return false;
  return true;
}

// The net-making stages from `from` on (cross field, curves, selection, tightening, hoist),
// up to stop-after, into `net`. A stage that cannot make its part (NoNetError) or a tightened
// net that may not be written ends it. `stages` (null in repair tries) is told of each stage.
// `tighten_work`: surface queries the tightening may make (0: no bound but its step counts).
// `memo` (null outside the repair): what the run's cage tries share (stage_calls.h).
void make_net(NetState& net, Stage from, long node_limit, const IntakeResult& intake, const RunOptions& options,
              Progress* progress, Progress* stages, long long tighten_work = 0, CageMemo* memo = nullptr) {
  const auto stage = [&](Stage s, auto&& body) {
    if (static_cast<int>(s) < static_cast<int>(from) || !runs(s, options)) return;
    net.stage_seconds.emplace_back(s, timed(s, stages, body));
  };
  // Every cage try is made around the same sections: their field and curves are made once.
  const bool field_known = memo && net.cage && memo->field && same_loops(memo->field_loops, net.loops.loops);
  try {
    stage(Stage::kField, [&] {
      net.field = field_known ? *memo->field : call_cross_field(intake, net.loops.loops, progress);
    });
    stage(Stage::kCurves, [&] {
      net.curves = field_known ? memo->curves : call_assistant_curves(intake, net.loops.loops, net.field, options, progress);
    });
    if (memo && net.cage && !field_known && runs(Stage::kCurves, options) && static_cast<int>(from) <= static_cast<int>(Stage::kField)) {
      memo->field_loops = net.loops.loops;
      memo->field = net.field;
      memo->curves = net.curves;
    }
    stage(Stage::kSelect, [&] {
      net.selection = net.cage ? call_cage(intake, net, options, progress, memo)
                               : call_selection(intake, net, node_limit, options, progress);
    });
    stage(Stage::kTighten, [&] {
      net.tightened =
          call_tightening(intake, net.selection->graph, options, progress, net.unwritable, net.cage, tighten_work);
    });
    // A cage tightened to the end of its steps is not tightened again (one cut short by the
    // work budget may settle with more).
    if (memo && net.cage && net.tightened && !net.tightened->stats.work_ended)
      memo->tightened.push_back(net.selection->graph);
    if (!net.unwritable.empty()) return;
    stage(Stage::kHoist, [&] { net.hoist = call_hoist(intake, net.tightened->graph, options, progress); });
  } catch (const NoNetError& e) {
    net.failure = e.what();
  }
}

// `current` changed as `p` proposes, ready to be made again from p.first_stage().
NetState proposed(const NetState& current, const Proposal& p, const IntakeResult& intake, const RunOptions& options,
                  Progress* progress) {
  NetState next;
  next.loops = current.loops;
  next.field = current.field;
  next.curves = current.curves;
  next.reinforcement_rounds = current.reinforcement_rounds;
  next.tied_in = current.tied_in;
  next.shortest = current.shortest;
  next.cage = current.cage;
  next.cage_starts = current.cage_starts;
  next.cage_max_loops = current.cage_max_loops;
  for (const auto& [stage, seconds] : current.stage_seconds)
    if (static_cast<int>(stage) < static_cast<int>(p.first_stage())) next.stage_seconds.emplace_back(stage, seconds);
  switch (p.kind) {
    case Proposal::Kind::kShortest:
      next.shortest = true;
      if (current.selection) {  // what its selection needed stands (select_curves.h)
        next.relaxations_done = current.selection->relaxations_done;
        for (size_t l = 0; l < current.selection->active_loops.size(); ++l)
          if (!current.selection->active_loops[l]) next.dropped_loops.push_back(static_cast<int>(l));
      }
      break;
    case Proposal::Kind::kCage:
      next.loops.loops = p.add_loops;
      next.cage = true;
      next.cage_starts = p.cage_starts;
      next.cage_max_loops = p.cage_max_loops;
      next.cage_left_out = p.cage_left_out;
      next.cage_settled = p.cage_settled;
      break;
    case Proposal::Kind::kPaper:  // from the key loops the run began with, which `current` holds
      break;
    case Proposal::Kind::kRemakeAround:
      if (p.replace_loops)
        next.loops.loops = p.add_loops;
      else
        next.loops.loops.insert(next.loops.loops.end(), p.add_loops.begin(), p.add_loops.end());
      if (!p.replace_loops) ++next.reinforcement_rounds;
      break;
    case Proposal::Kind::kTieIn: {  // tightened again as tied: the selection stands, with the loops in it
      next.selection = current.selection;
      next.selection->graph = current.tightened->graph;
      const SurfaceDistance distance(intake.surface);
      int tied = 0;
      for (size_t i = 0; i < p.add_loops.size(); ++i) {
        const TieInResult t = tie_in_loop(distance, next.selection->graph, p.add_loops[i].curve, tie_in_options(intake, options));
        if (progress)
          progress->note("loop " + std::to_string(i) + (t.net ? " tied in at " + std::to_string(t.crossings) + " knots"
                                                              : " not tied in: " + t.why_not));
        if (!t.net) continue;
        next.selection->graph = *t.net;
        next.loops.loops.push_back(p.add_loops[i]);
        ++tied;
      }
      if (tied == 0) next.failure = "no loop could be tied in";
      ++next.reinforcement_rounds;
      ++next.tied_in;
      break;
    }
  }
  return next;
}

// The repair loop (docs/method/repair.md): while the repair proposes a try, the net is made
// again from the try's first stage, and the repair judges whether it replaces the current one.
std::vector<Attempt> repaired(NetState& net, const IntakeResult& intake, const RunOptions& options, Progress* progress,
                              double& repair_seconds, bool& work_ended) {
  NetRepairScene scene{&intake.surface, intake.center_of_gravity, intake.up,
                       kKnotSizeRadii * rope_clearance_unit(intake, options)};
  NetRepair repair(scene, repair_options(intake, options));
  NotesOnly quiet(progress);
  CageMemo memo;
  const auto start = Clock::now();
  std::vector<std::string> notes;
  while (std::optional<Proposal> p = repair.next(net, &notes)) {
    if (repair.attempts().empty() && progress) progress->stage_begin("repair");
    for (const std::string& n : notes) quiet.note(n);
    notes.clear();
    quiet.note("repair: " + p->reason + ": " + p->text);
    const auto try_start = Clock::now();
    const long long work_before = surface_queries_made();
    NetState tried = proposed(net, *p, intake, options, &quiet);
    const long node_limit =
        p->kind == Proposal::Kind::kRemakeAround || p->kind == Proposal::Kind::kCage ? options.reinforcement_node_limit : options.selection_node_limit;
    // A try may spend its share of what is left of the work budget: an equal part with the
    // tries queued behind it, so one that does not settle cannot starve them (decision 064);
    // what it leaves passes on. At least one query: 0 means no bound. The paper's net is
    // bounded as a run's first net is, by its step counts alone.
    const long long work_left =
        options.repair_work_budget > 0 && p->kind != Proposal::Kind::kPaper
            ? std::max(1LL, (options.repair_work_budget - repair.work_spent()) / (1 + repair.tries_queued()))
            : 0;
    if (tried.failure.empty())
      make_net(tried, p->first_stage(), node_limit, intake, options, &quiet, nullptr, work_left, &memo);
    if (repair.judge(net, tried, *p, seconds_since(try_start), surface_queries_made() - work_before))
      net = std::move(tried);
    const Attempt& done = repair.attempts().back();
    quiet.note("repair: " + done.outcome + " (" + std::to_string(done.seconds).substr(0, 5) + " s, " +
               std::to_string(done.work) + " surface queries)");
  }
  for (const std::string& n : notes) quiet.note(n);
  work_ended = repair.work_budget_ended();
  if (repair.attempts().empty()) return {};
  const double seconds = seconds_since(start);
  tell_net_facts(net, progress);
  if (progress) progress->stage_end("repair", seconds);
  repair_seconds = seconds;
  return repair.attempts();
}

// The final net's parts into the run's result; throws NoNetError where there is none to write.
void keep_net(NetState& net, const RunOptions& options, RunResult& result) {
  if (!net.failure.empty()) throw NoNetError(net.failure);
  if (!net.unwritable.empty()) throw NoNetError(net.unwritable);
  for (const auto& [stage, seconds] : net.stage_seconds) {
    result.timings.push_back({stage_name(stage), seconds});
    result.completed.push_back(stage);
  }
  result.loops = std::move(net.loops);
  if (runs(Stage::kField, options)) result.field = std::move(net.field);
  if (runs(Stage::kCurves, options)) result.curves = std::move(net.curves);
  if (!net.selection) return;
  result.selection = net.selection->stats;
  result.selected_curves = net.selection->selected;
  result.net = net.selection->graph;
  if (!net.tightened) return;
  const TightenStats& st = net.tightened->stats;
  result.net = std::move(net.tightened->graph);
  result.tightening = st;
  result.metrics.max_knot_residual = st.max_residual;
  result.metrics.max_penetration_unit = st.max_penetration;
  if (st.tightness_edges > 0) result.metrics.tightness = st.tightness_max;
  if (!net.hoist) return;
  result.hoist = net.hoist->plan;
  result.hoist->reinforcement_rounds = net.reinforcement_rounds;
  result.hoist->reinforcement_tied_in = net.tied_in;
  result.hoist_stats = net.hoist->stats;
  if (result.hoist->valid) result.metrics.stress_sum = net.hoist->stats.stress_sum;
}

}  // namespace

RawMesh load_input(const std::string& path) {
  const std::string prefix = "shape:";
  if (path.rfind(prefix, 0) != 0) {
    RawMesh raw = read_mesh(path);
    raw.source = path;
    return raw;
  }
  TriMesh mesh;
  try {
    mesh = make_shape(path.substr(prefix.size()));
  } catch (const std::invalid_argument& e) {
    throw InputError(path, 0, e.what());
  }
  RawMesh raw;
  raw.format = "shape";
  raw.source = path;
  for (int v = 0; v < mesh.num_vertices(); ++v) raw.points.push_back(mesh.vertex(v));
  for (int f = 0; f < mesh.num_faces(); ++f) raw.polygons.push_back({mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)});
  return raw;
}

RunResult run_pipeline(const RawMesh& input, const std::string& input_path, const RunOptions& options,
                       Progress* progress) {
  check_run_options(options, input, input_path);
  const auto start = Clock::now();
  RunResult result;
  result.input_path = input_path;
  result.options = options;
  const auto first = [&](Stage stage, auto&& body) {
    result.timings.push_back({stage_name(stage), timed(stage, progress, body)});
    result.completed.push_back(stage);
  };
  first(Stage::kIntake, [&] { result.intake = call_intake(input, options, progress); });
  if (!runs(Stage::kLoops, options)) return result.total_seconds = seconds_since(start), result;

  NetState net;
  first(Stage::kLoops, [&] { net.loops = call_key_loops(result.intake, options, progress); });
  // The cage leads where its tightening is run and repairs are allowed (decision 062): the
  // repair makes the first net. Else the paper's net, as the stages asked for.
  const bool cage_first = runs(Stage::kTighten, options) && options.repair_budget > 0;
  if (!cage_first)
    make_net(net, Stage::kField, options.selection_node_limit, result.intake, options, progress, progress);
  double repair_seconds = 0;
  bool work_ended = false;
  if (cage_first || !nothing_made(net))  // a run stopped before selection has nothing to repair
    result.attempts = repaired(net, result.intake, options, progress, repair_seconds, work_ended);
  if (work_ended) {  // the reason there is no net says the search was cut short
    const std::string ended = " (the repair's work budget ended after " + std::to_string(result.attempts.size()) + " tries)";
    if (!net.failure.empty()) net.failure += ended;
    else if (!net.unwritable.empty()) net.unwritable += ended;
  }
  keep_net(net, options, result);
  if (!result.attempts.empty()) result.timings.push_back({"repair", repair_seconds});

  if (runs(Stage::kAssembly, options) && result.net)
    first(Stage::kAssembly, [&] { result.assembly = call_assembly(result.intake, *result.net, options, progress); });
  result.total_seconds = seconds_since(start);
  return result;
}

}  // namespace ropenet
