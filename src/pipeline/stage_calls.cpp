// The stages as the pipeline calls them (stage_calls.h).
#include "pipeline/stage_calls.h"

#include "ropenet/core/text.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "ropenet/core/errors.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/core/work_meter.h"
#include "ropenet/hoist/candidates.h"
#include "ropenet/hoist/materials.h"
#include "ropenet/hoist/plan.h"
#include "ropenet/network/cage_net.h"
#include "ropenet/intake/rope_size.h"
#include "ropenet/tighten/net_metrics.h"

namespace ropenet {

// Levenberg–Marquardt steps that settle a cage's knots at one tension after its edges are
// shortened (TightenOptions::one_tension_steps): its loops are straight already, so few.
constexpr int kCageSettleSteps = 30;
// Newton steps of the whole net at once before the knot moves (TightenOptions::joint_steps),
// in the second tightening of a cage the knot moves alone do not settle at one tension.
constexpr int kJointSteps = 200;
namespace {

// Tightness (eq. 14) and penetration of the tightened net, into its stats.
void measure_tightened_net(const TriMesh& surface, TightenResult& t, double clearance) {
  const SurfaceDistance distance(surface);
  TightnessOptions to;
  to.clearance = clearance;
  to.contact = clearance + 1e-3;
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

// Why a tightened net may not be written (DESIGN §6: it keeps its layout and balances its
// knots); empty if it may.
std::string unwritable_reason(const TightenStats& st, const TightenOptions& used) {
  if (!st.layout_kept) return "tightening changed the net's layout (a rope slid across a knot); not written";
  if (!st.converged)
    return "tightening stopped short of force balance (max knot residual " +
           std::to_string(st.max_residual).substr(0, 6) + " > " + std::to_string(used.residual_tol) +
           "); not written";
  if (st.bent_points > 0)
    return "tightening left " + std::to_string(st.bent_points) + " rope point(s) bending in mid-air; not written";
  if (st.short_edges > 0)
    return "tightening left " + std::to_string(st.short_edges) +
           " edge(s) shorter than a knot (two knots closer than one is wide); not written";
  return "";
}

HoistOptions hoist_options(const IntakeResult& intake, const RunOptions& options) {
  HoistOptions ho;
  ho.material = options.material;
  ho.rope_diameter_m = options.rope_diameter_mm / 1000.0;
  ho.design_factor = options.design_factor;
  ho.knot_efficiency = options.knot_efficiency;
  ho.lift_height = options.lift_height;
  ho.friction = options.friction;
  ho.threads = options.threads;
  ho.rope_radius = rope_clearance_unit(intake, options);
  ho.meters_per_unit = intake.meters_per_unit / intake.frame.scale;
  return ho;
}

// The rigging rules of the hoist's candidates, sampled at a knot's size: whether a cage offers
// slings a pair needs only where its rope is, not every millimetre of it.
CandidateOptions sling_check_candidates(const HoistOptions& ho, double knot_size) {
  CandidateOptions c = ho.candidates;
  c.step = std::max(c.step, 0.5 * knot_size);
  return c;
}

void tell_hoist(const HoistResult& h, Progress* progress) {
  const HoistStats& st = h.stats;
  progress->note(std::to_string(st.candidate_pairs) + " candidate anchor pairs, " + std::to_string(st.solved_pairs) +
                 " solved, " + std::to_string(st.feasible_pairs) + " hold, " + std::to_string(st.safe_pairs) +
                 " under the working load limit; lift height " + std::to_string(st.lift_height).substr(0, 4) +
                 ", max load " + std::to_string(st.max_load_ratio).substr(0, 5) + " of the limit");
  if (st.slid_pairs > 0)
    progress->note(std::to_string(st.slid_pairs) + " pairs slid on the object (no other statics held them), " +
                   std::to_string(st.slid_held) + " hold");
  if (h.found) {
    const HoistPlan& p = h.plan;
    std::string note = "slings cut to " + fixed(p.sling_length_m[0], 3) + " m and " + fixed(p.sling_length_m[1], 3) + " m";
    if (p.unleveled_tilt_deg > 0)
      note += ", one shortened to level the object (it would hang " + fixed(p.unleveled_tilt_deg, 1) +
              "° off level); it hangs " + fixed(p.tilt_deg, 1) + "° off level across the slings' plane";
    else if (p.loaded_shape)
      note += "; it hangs " + fixed(p.tilt_deg, 1) + "° off level";
    progress->note(note);
  }
  progress->fact("candidate_pairs", st.candidate_pairs);
  progress->fact("feasible_pairs", st.feasible_pairs);
  if (st.feasible_pairs > 0) progress->fact("max_load_ratio", st.max_load_ratio);
  if (h.plan.suggested_diameter_mm > 0) progress->fact("suggested_diameter_mm", h.plan.suggested_diameter_mm);
  progress->fact("hoist_valid", h.plan.valid ? "yes" : "no");
}

}  // namespace

void check_run_options(const RunOptions& options, const RawMesh& input, const std::string& input_path) {
  if (options.k1 < 1 || options.k2 < options.k1) throw UsageError("--k1 and --k2 must satisfy 1 <= k1 <= k2");
  if (!(options.rope_diameter_mm > 0)) throw UsageError("--rope-diameter-mm must be positive");
  if (!find_material(options.material))
    throw UsageError("unknown --material '" + options.material + "' (known: " + material_names() + ")");
  if (!(options.lift_height > 0)) throw UsageError("--lift-height must be positive");
  if (!(options.friction >= 0 && options.friction <= 2)) throw UsageError("--friction must be between 0 and 2");
  if (!(options.design_factor >= 1)) throw UsageError("--design-factor must be at least 1");
  if (!(options.knot_efficiency > 0 && options.knot_efficiency <= 1))
    throw UsageError("--knot-efficiency must be above 0 and at most 1");
  if (options.sdf_clusters < 2 || options.sdf_clusters > 20) throw UsageError("--sdf-clusters must be between 2 and 20");
  if (!(options.sdf_smoothing >= 0 && options.sdf_smoothing <= 10))
    throw UsageError("--sdf-smoothing must be between 0 and 10");
  if (options.repair_budget < 0) throw UsageError("--repair-budget must not be negative");
  if (options.repair_work_budget < 0) throw UsageError("--repair-work must not be negative");
  if (options.selection_work_budget < 0) throw UsageError("--selection-work must not be negative");
  if (options.max_input_faces < 1) throw UsageError("--max-input-faces must be positive");
  if (static_cast<long>(input.polygons.size()) > options.max_input_faces)
    throw InputError(input.source.empty() ? input_path : input.source, 0,
                     std::to_string(input.polygons.size()) + " faces, over the limit of " +
                         std::to_string(options.max_input_faces) + " (--max-input-faces)");
}

IntakeResult call_intake(const RawMesh& input, const RunOptions& o, Progress* progress) {
  IntakeOptions io;
  io.target_faces = o.target_faces;
  io.up = o.up;
  io.height_m = o.height_m;
  io.unit_m = o.unit_m;
  io.mass_kg = o.mass_kg;
  io.density_kg_m3 = o.density_kg_m3;
  io.repair.forced_alpha_unit = o.envelope;
  IntakeResult intake = compute_intake(input, io, progress);
  if (progress) {
    progress->fact("faces_in", intake.input_faces);
    progress->fact("repair", intake.repair);
    progress->fact("meters_per_unit_frame", intake.meters_per_unit / intake.frame.scale);
  }
  return intake;
}

KeyLoopsResult call_key_loops(const IntakeResult& intake, const RunOptions& o, Progress* progress) {
  KeyLoopsOptions lo;
  lo.sdf.threads = o.threads;
  lo.segmentation.clusters = o.sdf_clusters;
  lo.segmentation.smoothing = o.sdf_smoothing;
  lo.knot_size = kKnotSizeRadii * rope_clearance_unit(intake, o);
  KeyLoopsResult loops = compute_key_loops(intake.surface, lo);
  if (progress) {
    for (const std::string& note : loops.notes) progress->note(note);
    progress->fact("key_loops", loops.loops.size());
  }
  return loops;
}

CrossField call_cross_field(const IntakeResult& intake, const std::vector<KeyLoop>& loops, Progress* progress) {
  CrossField field = compute_cross_field(intake.surface, loops);
  if (progress) progress->note(std::to_string(field.singularities.size()) + " singularities");
  return field;
}

TraceResult call_assistant_curves(const IntakeResult& intake, const std::vector<KeyLoop>& loops,
                                  const CrossField& field, const RunOptions& options, Progress* progress) {
  TraceOptions to;
  to.threads = options.threads;
  TraceResult curves = trace_assistant_curves(intake.surface, loops, field, to);
  if (progress)
    progress->note(std::to_string(curves.stats.kept) + " of " + std::to_string(curves.stats.traced) +
                   " assistant curves kept");
  return curves;
}

SelectResult call_selection(const IntakeResult& intake, const NetState& net, long node_limit, const RunOptions& options,
                            Progress* progress) {
  SelectOptions so;
  so.rope_radius = rope_clearance_unit(intake, options);
  so.knot_size = kKnotSizeRadii * so.rope_radius;
  so.k1 = options.k1;
  so.k2 = options.k2;
  so.seed = options.seed;
  so.node_limit = node_limit;
  so.max_simplex_work = options.selection_work_budget;
  so.minimize_length = net.shortest;
  so.relaxations_done = net.relaxations_done;
  so.dropped_loops = net.dropped_loops;
  SelectResult sel = select_rope_net(intake.surface, net.loops.loops, net.curves, so);
  if (progress) {
    progress->note(std::to_string(sel.graph.num_nodes()) + " knots, " + std::to_string(sel.graph.num_edges()) +
                   " rope edges from " + std::to_string(sel.stats.selected) + " of " +
                   std::to_string(sel.stats.candidates) + " curves (" + std::to_string(sel.stats.rounds) + " solves)");
    for (const std::string& r : sel.stats.relaxations) progress->note("relaxed: " + r);
    progress->fact("knots", sel.graph.num_nodes());
    progress->fact("rope_length_unit", sel.graph.total_length());
  }
  return sel;
}

namespace {

// One tightening of `net` with `to`; `unwritable` says why its result may not be written.
TightenResult tighten_once(const IntakeResult& intake, const RopeGraph& net, const TightenOptions& to,
                           Progress* progress, std::string& unwritable, bool one_tension) {
  TightenResult t = tighten_net(intake.surface, net, to);
  const TightenStats& st = t.stats;
  if (progress) {
    std::string how = std::to_string(st.rounds) + " rounds of knot moves";
    if (to.joint_steps > 0)
      how = std::to_string(st.joint_steps) + " whole-net steps (" + (st.joint_converged ? "settled" : "not settled") +
            "), " + how;
    progress->note("rope " + std::to_string(st.length_before).substr(0, 6) + " → " +
                   std::to_string(st.length_after).substr(0, 6) + " (unit frame), max knot residual " +
                   std::to_string(st.max_residual).substr(0, 6) + ", " + how);
  }
  unwritable = unwritable_reason(st, to);
  if (one_tension && unwritable.empty()) {  // a cage's edges were shortened one by one (network/cage_net.h)
    const auto meet = ropes_meeting_away_from_knots(t.graph, to.rope_radius, kKnotSizeRadii * to.rope_radius);
    if (meet)
      unwritable = "ropes " + std::to_string(meet->first) + " and " + std::to_string(meet->second) +
                   " of the cage cross without a knot once tightened; not written";
  }
  if (!unwritable.empty()) return t;
  measure_tightened_net(intake.surface, t, to.rope_radius);
  if (t.stats.max_penetration > kMaxPenetration)  // the shortening's segment checks missed it
    unwritable = "a rope lies " + std::to_string(t.stats.max_penetration).substr(0, 7) +
                 " (unit frame) inside the object once tightened; not written";
  return t;
}

}  // namespace

TightenResult call_tightening(const IntakeResult& intake, const RopeGraph& net, const RunOptions& options,
                              Progress* progress, std::string& unwritable, bool one_tension, long long max_work) {
  const long long work_start = surface_queries_made();
  TightenOptions to;
  to.max_work = max_work;
  to.rope_radius = rope_clearance_unit(intake, options);
  to.friction = options.friction;
  if (one_tension) {  // a cage's knots balance at one tension: settled as they are judged
    to.tension_ratio = 1;
    to.one_tension_steps = kCageSettleSteps;
  }
  TightenResult t = tighten_once(intake, net, to, progress, unwritable, one_tension);
  // A cage the knot moves do not settle at one tension is tightened again from the start, the
  // whole net at once (decision 057), and that is kept if it can be written and holds. Not a
  // field net: on the 52 real objects none held once its whole net was shortened, while each
  // retry costs as much as the first tightening.
  const long long left = max_work - (surface_queries_made() - work_start);
  if (one_tension && (!unwritable.empty() || !t.stats.holds_at_one_tension) && (max_work == 0 || left > 0)) {
    TightenOptions whole = to;
    whole.joint_steps = kJointSteps;
    whole.max_work = max_work == 0 ? 0 : left;
    std::string why;
    TightenResult j = tighten_once(intake, net, whole, progress, why, one_tension);
    if (why.empty() && j.stats.holds_at_one_tension) {
      t = std::move(j);
      unwritable.clear();
    } else if (progress) {
      progress->note("the whole net shortened at once is not kept either: " +
                     (why.empty() ? "it would slide at one tension (" + std::to_string(j.stats.sliding_knots) +
                                        " knots, worst " + std::to_string(j.stats.max_one_tension_friction_held).substr(0, 6) + ")"
                                  : why));
    }
  }
  if (progress) {
    progress->fact("rope_length_unit", t.stats.length_after);
    progress->fact("max_knot_residual", t.stats.max_residual);
    if (unwritable.empty()) {
      progress->fact("max_penetration_unit", t.stats.max_penetration);
      if (t.stats.tightness_edges > 0) progress->fact("tightness", t.stats.tightness_max);
    }
  }
  return t;
}

int folded_cage_loop(const TriMesh& surface, double clearance, double friction, const CageResult& cage) {
  TightenOptions to;
  to.rope_radius = clearance;
  to.friction = friction;
  to.move_knots = false;
  const TightenResult shortened = tighten_net(surface, cage.graph, to);
  std::vector<int> folds(cage.loops.size(), 0);
  for (int k : shortened.stats.layout_changed_knots) {
    const int l = more_bent_strand_at(shortened.graph, k, cage.edge_loops, shortened.stats.knot_size).loop;
    if (l >= 0) ++folds[l];
  }
  // A loop's two arcs between the same two knots drawn onto one path: folded at both.
  const std::vector<RopeEdge>& edges = shortened.graph.edges;
  for (size_t a = 0; a < edges.size(); ++a)
    for (size_t b = a + 1; b < edges.size(); ++b)
      if (cage.edge_loops[a] == cage.edge_loops[b] && ropes_lie_on_each_other(edges[a], edges[b], clearance))
        folds[cage.edge_loops[a]] += 2;
  int worst = -1;
  for (int l = 0; l < static_cast<int>(folds.size()); ++l)
    if (folds[l] > 0 && (worst < 0 || folds[l] > folds[worst] ||
                         (folds[l] == folds[worst] && cage.loops[l].max_pull > cage.loops[worst].max_pull)))
      worst = l;
  return worst;
}

bool same_cage(const RopeGraph& a, const RopeGraph& b, double tol) {
  if (a.num_nodes() != b.num_nodes() || a.num_edges() != b.num_edges()) return false;
  std::vector<int> match(a.num_nodes(), -1);  // a's knot -> b's
  std::vector<char> taken(b.num_nodes(), 0);
  for (int i = 0; i < a.num_nodes(); ++i) {
    for (int j = 0; j < b.num_nodes() && match[i] < 0; ++j)
      if (!taken[j] && (a.nodes[i] - b.nodes[j]).norm() <= tol) match[i] = j;
    if (match[i] < 0) return false;
    taken[match[i]] = 1;
  }
  const auto along = [&](const Polyline& from, const Polyline& to) {
    for (const Vec3& p : from)
      if (squared_distance_to_polyline(p, to) > tol * tol) return false;
    return true;
  };
  std::vector<char> used(b.num_edges(), 0);
  for (const RopeEdge& e : a.edges) {
    bool found = false;
    for (int f = 0; f < b.num_edges() && !found; ++f) {
      const RopeEdge& g = b.edges[f];
      const bool ends = (g.ends[0] == match[e.ends[0]] && g.ends[1] == match[e.ends[1]]) ||
                        (g.ends[1] == match[e.ends[0]] && g.ends[0] == match[e.ends[1]]);
      if (!used[f] && ends && along(e.polyline, g.polyline) && along(g.polyline, e.polyline)) {
        used[f] = 1;
        found = true;
      }
    }
    if (!found) return false;
  }
  return true;
}

SelectResult call_cage(const IntakeResult& intake, NetState& net, const RunOptions& options, Progress* progress,
                       CageMemo* memo) {
  CageOptions co;
  co.geodesic.clearance = rope_clearance_unit(intake, options);
  co.geodesic.spacing = mean_edge_length(intake.surface);
  co.knot_size = kKnotSizeRadii * co.geodesic.clearance;
  co.geodesic.reach = co.knot_size;
  co.geodesic.tol = 0.25 * TightenOptions{}.residual_tol;
  if (net.cage_max_loops > 0) co.max_loops = net.cage_max_loops;
  co.left_out = net.cage_left_out;
  std::vector<Polyline> starts = net.cage_starts;
  for (const KeyLoop& l : net.loops.loops)
    if (l.source == LoopSource::kReinforcement) starts.push_back(l.curve.points);
  const SurfaceDistance distance(intake.surface);
  // The lift heights the hoist will try, so that the cage carries rope where its slings reach.
  const HoistOptions ho = hoist_options(intake, options);
  const std::vector<double> heights = lift_heights(ho);
  const CandidateOptions rules = sling_check_candidates(ho, co.knot_size);
  const double top = top_along(intake.surface, intake.up);
  co.offers_slings = [&](const RopeGraph& loops) {
    return offers_anchor_pair(loops, distance.tree(), intake.center_of_gravity, intake.up, top, heights, rules);
  };
  // Each start as settled: the proposal's own first, then the memo's, else settled now.
  std::vector<ClosedGeodesicResult> settled = net.cage_settled;
  for (size_t s = settled.size(); memo && s < starts.size(); ++s) {
    const auto known = std::find_if(memo->settled.begin(), memo->settled.end(),
                                    [&](const auto& m) { return m.first == starts[s]; });
    if (known != memo->settled.end()) {
      settled.push_back(known->second);
      continue;
    }
    settled.push_back(closed_geodesic_near(distance, starts[s], co.geodesic));
    memo->settled.emplace_back(starts[s], settled.back());
  }
  CageResult cage = cage_net(distance, starts, co, settled);
  // A loop whose strand folds at a knot once the arcs are shortened between the knots slides
  // off there: the cage is grown again without it (decision 056), before any tightening.
  for (int folded; !cage.graph.nodes.empty() && (folded = folded_cage_loop(intake.surface, co.geodesic.clearance, options.friction, cage)) >= 0;) {
    if (progress)
      progress->note("cage loop " + std::to_string(folded) + " folds at a knot once shortened between its knots: left out");
    co.left_out.push_back(folded);
    net.cage_left_out.push_back(folded);
    cage = cage_net(distance, starts, co, cage.loops);
  }
  net.cage_settled = cage.loops;
  net.cage_chosen = cage.chosen;
  net.cage_knot_loops = cage.knot_loops;
  if (progress)
    for (size_t l = 0; l < cage.loops.size(); ++l)
      progress->note("loop " + std::to_string(l) + (cage.loops[l].settled ? " settled straight" : " not straight") +
                     " in " + std::to_string(cage.loops[l].steps) + " steps (pull " +
                     std::to_string(cage.loops[l].max_pull).substr(0, 6) + ", length " +
                     std::to_string(cage.loops[l].length).substr(0, 6) + ")");
  if (cage.graph.nodes.empty()) throw NoNetError("no cage of loops: " + cage.why_not);
  if (memo)
    for (const RopeGraph& known : memo->tightened)
      if (same_cage(cage.graph, known, 0.5 * co.knot_size))
        throw NoNetError("the same cage as an earlier try (" + std::to_string(cage.graph.num_nodes()) +
                         " knots), not tightened again");
  SelectResult sel;
  sel.graph = cage.graph;
  sel.active_loops.assign(net.loops.loops.size(), 1);
  sel.stats.loop_crossings = sel.graph.num_nodes();
  sel.stats.length_unit = sel.graph.total_length();
  sel.stats.shortest = false;  // not chosen by the length objective
  sel.stats.status = "cage";
  if (progress) {
    progress->note(std::to_string(sel.graph.num_nodes()) + " knots, " + std::to_string(sel.graph.num_edges()) +
                   " rope edges: a cage of " + std::to_string(cage.loops_in_net) + " loops");
    progress->fact("knots", sel.graph.num_nodes());
    progress->fact("rope_length_unit", sel.graph.total_length());
  }
  return sel;
}

HoistResult call_hoist(const IntakeResult& intake, const RopeGraph& net, const RunOptions& options, Progress* progress) {
  const HoistOptions ho = hoist_options(intake, options);
  HoistResult h = plan_hoist(intake.surface, net, intake.center_of_gravity, intake.up, intake.mass_kg, ho);
  if (progress) tell_hoist(h, progress);
  return h;
}

AssemblyGuide call_assembly(const IntakeResult& intake, RopeGraph& net, const RunOptions& options, Progress* progress) {
  // From the highest knot: the one a rigger working from above reaches first.
  const CircuitResult circuit = rope_circuit(net, highest_knot(net, intake.up));
  net.circuit = circuit.steps;
  AssemblyGuide guide = make_assembly_guide(net, circuit, intake.meters_per_unit / intake.frame.scale,
                                            options.rope_diameter_mm / 1000.0);
  if (progress)
    progress->note("one rope through " + std::to_string(circuit.steps.size()) + " edges from knot " +
                   std::to_string(circuit.start_knot) + " (" + std::to_string(circuit.switches) +
                   " pairings switched); cut " + std::to_string(guide.cut_length_m).substr(0, 5) + " m");
  return guide;
}

TieInOptions tie_in_options(const IntakeResult& intake, const RunOptions& options) {
  TieInOptions tie;
  tie.clearance = rope_clearance_unit(intake, options);
  tie.min_gap = kKnotSizeRadii * tie.clearance;
  tie.max_rise = tie.min_gap;
  return tie;
}

NetRepairOptions repair_options(const IntakeResult& intake, const RunOptions& options) {
  NetRepairOptions ro;
  ro.budget = options.repair_budget;
  ro.work_budget = options.repair_work_budget;
  ro.max_sling_angle = hoist_options(intake, options).candidates.max_sling_angle;
  return ro;
}

void tell_net_facts(const NetState& net, Progress* progress) {
  if (!progress) return;
  progress->fact("key_loops", net.loops.loops.size());
  const RopeGraph* graph = net.tightened ? &net.tightened->graph : net.selection ? &net.selection->graph : nullptr;
  if (graph) {
    progress->fact("knots", graph->num_nodes());
    progress->fact("rope_length_unit", graph->total_length());
  }
  if (net.tightened) {
    const TightenStats& st = net.tightened->stats;
    progress->fact("max_knot_residual", st.max_residual);
    if (net.unwritable.empty()) {
      progress->fact("max_penetration_unit", st.max_penetration);
      if (st.tightness_edges > 0) progress->fact("tightness", st.tightness_max);
    }
  }
  if (net.hoist) {
    progress->fact("candidate_pairs", net.hoist->stats.candidate_pairs);
    progress->fact("feasible_pairs", net.hoist->stats.feasible_pairs);
    if (net.hoist->stats.feasible_pairs > 0) progress->fact("max_load_ratio", net.hoist->stats.max_load_ratio);
    if (net.hoist->plan.suggested_diameter_mm > 0)
      progress->fact("suggested_diameter_mm", net.hoist->plan.suggested_diameter_mm);
    progress->fact("hoist_valid", net.hoist->plan.valid ? "yes" : "no");
  }
}

}  // namespace ropenet
