// ropenet-1 writer and reader (DESIGN §4) and the atomic result folder.
#include "ropenet/report/result_io.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ropenet/core/errors.h"
#include "ropenet/intake/read_mesh.h"
#include "ropenet/report/viewer.h"
#include "report/result_json.h"

#ifndef ROPENET_VERSION
#define ROPENET_VERSION "0.0.0"
#endif

namespace fs = std::filesystem;
using nlohmann::json;

namespace ropenet {
namespace {

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

template <class T>
json optional_number(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

json polyline_json(const Polyline& line, const Frame& frame) {
  json out = json::array();
  for (const Vec3& p : line) out.push_back(vec(frame.to_model(p)));
  return out;
}

json input_json(const RunResult& r) {
  const IntakeResult& in = r.intake;
  json input = {{"path", r.input_path},
                {"vertices", in.input_vertices},
                {"faces", in.input_faces},
                {"repair", in.repair},
                {"repair_reasons", in.repair_reasons}};
  input["envelope"] = in.repair == "wrapped"
                          ? json{{"alpha_unit", in.envelope_alpha_unit},
                                 {"offset_unit", in.envelope_offset_unit}}
                          : json(nullptr);
  return input;
}

json object_json(const RunResult& r) {
  const IntakeResult& in = r.intake;
  return {{"surface_vertices", in.surface.num_vertices()},
          {"surface_faces", in.surface.num_faces()},
          {"target_edge_unit", in.target_edge_unit},
          {"volume_m3", in.volume_m3},
          {"mass_kg", in.mass_kg},
          {"mass_assumed", in.mass_assumed},
          {"center_of_gravity", vec(in.frame.to_model(in.center_of_gravity))}};
}

json options_json(const RunOptions& o) {
  // Thread count is left out on purpose: the result must not depend on it.
  return {{"seed", o.seed},
          {"k1", o.k1},
          {"k2", o.k2},
          {"material", o.material},
          {"rope_diameter_mm", o.rope_diameter_mm},
          {"design_factor", o.design_factor},
          {"knot_efficiency", o.knot_efficiency},
          {"lift_height_unit", o.lift_height},
          {"friction", o.friction},
          {"target_faces", o.target_faces},
          {"repair_budget", o.repair_budget},
          {"repair_work_budget", o.repair_work_budget},
          {"selection_work_budget", o.selection_work_budget},
          {"sdf_clusters", o.sdf_clusters},
          {"sdf_smoothing", o.sdf_smoothing},
          {"envelope", optional_number(o.envelope)},
          {"stop_after", stage_name(o.stop_after)},
          {"keep_intermediate", o.keep_intermediate}};
}

// The tight net judged at one tension (paper eq. 11; knot_balance.h): per knot, and whether
// any would slide.
json one_tension_json(const TightenStats& t) {
  json knots = json::array();
  for (size_t k = 0; k < t.one_tension.size(); ++k)
    knots.push_back({{"knot", k}, {"frictionless", t.one_tension[k].frictionless},
                     {"friction_held", t.one_tension[k].friction_held}});
  return {{"friction_used", kOneTensionFrictionShare * t.friction}, {"tolerance", t.residual_tol},
          {"max_frictionless", t.max_one_tension_frictionless}, {"max_friction_held", t.max_one_tension_friction_held},
          {"sliding_knots", t.sliding_knots}, {"holds", t.holds_at_one_tension}, {"knots", knots}};
}

void add_net_json(json& j, const RopeGraph& g, const Frame& frame) {
  for (int n = 0; n < g.num_nodes(); ++n)
    j["nodes"].push_back({{"id", n}, {"position", vec(frame.to_model(g.nodes[n]))}});
  for (int e = 0; e < g.num_edges(); ++e) {
    const RopeEdge& edge = g.edges[e];
    j["edges"].push_back({{"id", e},
                          {"ends", {edge.ends[0], edge.ends[1]}},
                          {"polyline", polyline_json(edge.polyline, frame)},
                          {"length", frame.length_to_model(polyline_length(edge.polyline))},
                          {"kind", edge_kind_name(edge.kind)}});
  }
  for (const auto& rot : g.rotation) {
    json knot = json::array();
    for (const HalfEdgeRef& h : rot) knot.push_back({h.edge, h.end});
    j["rotation"].push_back(knot);
  }
  if (!g.circuit.empty()) {
    j["circuit"] = json::array();
    for (const CircuitStep& s : g.circuit)
      j["circuit"].push_back(
          {{"edge", s.edge}, {"from", s.from}, {"to", s.to}, {"forward", s.forward}});
  }
}

// The bridle leg by leg, as a rigger reads it: where each sling is tied, how long it is cut, how
// hard it pulls and against the limit, and its angle to the horizontal as rigged (lift point to
// anchor, against the plan's vertical).
json legs_json(const HoistPlan& h) {
  json legs = json::array();
  const Vec3 up = h.vertical.normalized();
  for (size_t i = 0; i < h.anchors.size(); ++i) {
    const Vec3 sling = (h.lift_point - h.anchors[i].position).normalized();
    const double angle = std::asin(std::clamp(sling.dot(up), -1.0, 1.0)) * 180 / M_PI;
    const double wll = h.material.working_load_limit_n;
    legs.push_back({{"anchor", i},
                    {"edge", h.anchors[i].edge},
                    {"sling_length_m", h.sling_length_m[i]},
                    {"tension_n", h.sling_tension_n[i]},
                    {"load_ratio", wll > 0 ? h.sling_tension_n[i] / wll : 0.0},
                    {"angle_deg", angle}});
  }
  return legs;
}

json hoist_json(const HoistPlan& h, const Frame& frame) {
  json anchors = json::array();
  for (const HoistAnchor& a : h.anchors)
    anchors.push_back({{"position", vec(frame.to_model(a.position))}, {"edge", a.edge}});
  json tensions = json::array();
  for (const auto& t : h.edge_tension_n) tensions.push_back({t[0], t[1]});
  json out = {{"center_of_gravity", vec(frame.to_model(h.center_of_gravity))},
          {"mass_kg", h.mass_kg},
          {"anchors", anchors},
          {"sling_tension_n", {h.sling_tension_n[0], h.sling_tension_n[1]}},
          {"sling_lengths_m", {h.sling_length_m[0], h.sling_length_m[1]}},
          {"edge_tension_n", tensions},
          {"edge_stress_pa", h.edge_stress_pa},
          {"material",
           {{"name", h.material.name},
            {"diameter_m", h.material.diameter_m},
            {"minimum_breaking_force_n", h.material.minimum_breaking_force_n},
            {"knot_efficiency", h.material.knot_efficiency},
            {"design_factor", h.material.design_factor},
            {"working_load_limit_n", h.material.working_load_limit_n},
            {"lambda_pa", h.material.lambda_pa}}},
          {"max_stress_pa", h.max_stress_pa},
          {"max_tension_n", h.max_tension_n},
          {"valid", h.valid},
          {"reinforcement_rounds", h.reinforcement_rounds},
          {"reinforcement_tied_in", h.reinforcement_tied_in}};
  // Over the limit: the smallest standard diameter that carries the plan, null where none does.
  if (h.suggested_diameter_mm > 0) out["suggested_diameter_mm"] = h.suggested_diameter_mm;
  else if (h.suggested_diameter_mm < 0) out["suggested_diameter_mm"] = nullptr;
  // With no pair that holds there is no plan: no lift point to give (the anchors' edges are −1).
  if (plan_has_anchors(h)) {
    out["legs"] = legs_json(h);
    out["lift_point"] = vec(frame.to_model(h.lift_point));
    out["gravity_direction"] = vec(-h.vertical);
    out["tilt_deg"] = h.tilt_deg;
  }
  if (h.loaded_shape)
    out["loaded_shape"] = {{"hook", vec(frame.to_model(h.loaded_hook))},
                           {"anchors", {vec(frame.to_model(h.loaded_anchors[0])), vec(frame.to_model(h.loaded_anchors[1]))}},
                           {"tilt_deg", h.tilt_deg}};
  if (h.loaded_shape && h.unleveled_tilt_deg > 0) out["loaded_shape"]["unleveled_tilt_deg"] = h.unleveled_tilt_deg;
  return out;
}

json hoist_stats_json(const HoistStats& s, const Frame& frame) {
  json out = {{"heights_tried_unit", s.heights_tried},
          {"lift_height_unit", s.lift_height},
          {"samples", s.samples},
          {"candidate_anchors", s.candidate_anchors},
          {"candidate_pairs", s.candidate_pairs},
          {"solved_pairs", s.solved_pairs},
          {"form_found_pairs", s.form_found_pairs},
          {"refined_pairs", s.refined_pairs},
          {"slid_pairs", s.slid_pairs},
          {"slid_held", s.slid_held},
          {"chosen_slid", s.chosen_slid},
          {"feasible_pairs", s.feasible_pairs},
          {"safe_pairs", s.safe_pairs},
          {"median_pair_ms", s.median_pair_ms},
          {"pairs_per_second", s.pairs_per_second},
          {"lambda_pa", s.lambda_pa},
          {"working_load_n", s.working_load_n},
          {"max_load_ratio", s.max_load_ratio},
          {"max_lambda_ratio", s.max_lambda_ratio},
          {"max_knot_residual_rel", s.max_knot_residual},
          {"chosen_form_found", s.chosen_form_found},
          {"stress_sum_pa_m", s.stress_sum},
          {"seconds", s.seconds},
          {"phase_seconds",
           {{"unmoved", s.unmoved_seconds},
            {"lifted", s.lifted_seconds},
            {"refined", s.refined_seconds},
            {"slid", s.slid_seconds},
            {"leveled", s.leveled_seconds}}}};
  // Where no pair holds, where the closest comes nearest and what slips there.
  if (s.none_held)
    out["closest_unheld"] = {{"residual_rel", s.closest_residual},
                             {"slips_at", vec(frame.to_model(s.closest_slip_point))},
                             {"knot", s.closest_slip_knot}};
  return out;
}

json key_loops_json(const KeyLoopsResult& loops, const Frame& frame) {
  json out = json::array();
  for (size_t i = 0; i < loops.loops.size(); ++i) {
    const KeyLoop& l = loops.loops[i];
    out.push_back({{"id", i},
                   {"polyline", polyline_json(l.curve.points, frame)},
                   {"length_unit", l.length},
                   {"source", loop_source_name(l.source)}});
  }
  return out;
}

json key_loops_summary_json(const KeyLoopsResult& loops) {
  return {{"segments", loops.segment_count},
          {"boundary_cycles", loops.boundary_cycles},
          {"sdf", loops.count(LoopSource::kSdf)},
          {"fallback", loops.count(LoopSource::kFallback)},
          {"reinforcement", loops.count(LoopSource::kReinforcement)},
          {"notes", loops.notes}};
}

json cross_field_json(const CrossField& field, const Frame& frame) {
  json singular = json::array();
  for (const Singularity& s : field.singularities)
    singular.push_back({{"vertex", s.vertex}, {"position", vec(frame.to_model(s.position))}, {"index", s.index}});
  int constrained = 0;
  for (char c : field.constrained) constrained += c;
  return {{"energy", field.energy},
          {"constrained_faces", constrained},
          {"singularity_count", field.singularities.size()},
          {"singularities", singular}};
}

json assistant_curves_json(const TraceResult& tr, const Frame& frame) {
  json out = json::array();
  for (size_t i = 0; i < tr.curves.size(); ++i) {
    const AssistantCurve& c = tr.curves[i];
    out.push_back({{"id", i},
                   {"from_loop", c.from.loop},
                   {"from_side", c.from.side},
                   {"to_loop", c.to.loop},
                   {"to_side", c.to.side},
                   {"polyline", polyline_json(c.curve.points, frame)},
                   {"length_unit", c.length}});
  }
  return out;
}

json trace_summary_json(const TraceResult& tr) {
  const TraceStats& s = tr.stats;
  return {{"seeds", s.seeds},     {"traced", s.traced},
          {"kept", s.kept},       {"dropped_no_loop", s.no_loop},
          {"dropped_self_crossing", s.self_crossing},
          {"dropped_singularity", s.singularity},
          {"dropped_stuck", s.stuck}};
}

// Every repair try, in order (docs/output-format.md, "attempts").
json attempts_json(const std::vector<Attempt>& attempts) {
  json a = json::array();
  for (const Attempt& t : attempts)
    a.push_back({{"stage", t.stage}, {"reason", t.reason}, {"proposal", t.proposal}, {"outcome", t.outcome},
                 {"seconds", t.seconds}, {"work", t.work}});
  return a;
}

json selection_json(const SelectStats& s) {
  return {{"candidates", s.candidates},         {"selected", s.selected},
          {"ending_loops", s.ending_loops},     {"loop_nodes", s.loop_nodes},
          {"crossing_nodes", s.crossing_nodes}, {"loop_crossings", s.loop_crossings},
          {"clusters", s.clusters},             {"variables", s.variables},
          {"rows", s.rows},                     {"rounds", s.rounds},
          {"status", s.status},                 {"gap", s.gap},
          {"nodes", s.nodes},                   {"iterations", s.iterations},
          {"simplex_work", s.simplex_work},
          {"solve_seconds", s.solve_seconds},   {"cluster_seconds", s.cluster_seconds},
          {"relaxations", s.relaxations},       {"shortest", s.shortest},
          {"shared_cap_paths", s.shared_cap_paths},
          {"paired_caps", s.paired_caps},       {"unknotted_crossings", s.unknotted_crossings},
          {"contracted_digons", s.contracted_digons}, {"dropped_loops", s.dropped_loops},
          {"loops_left_out", s.loops_left_out},
          {"crowded_knot_rows", s.crowded_knot_rows}, {"one_sided_pairs", s.one_sided_pairs},
          {"one_sided_curves", s.one_sided_curves},
          {"length_before_tightening_unit", s.length_unit}};
}

json metrics_json(const RunResult& r) {
  const double length_unit = r.net ? r.net->total_length() : 0.0;
  const double m_per_unit_frame = r.intake.meters_per_unit / r.intake.frame.scale;
  return {{"node_count", r.net ? r.net->num_nodes() : 0},
          {"edge_count", r.net ? r.net->num_edges() : 0},
          {"rope_length_unit", length_unit},
          {"rope_length_m", length_unit * m_per_unit_frame},
          {"tightness", optional_number(r.metrics.tightness)},
          {"stress_sum", optional_number(r.metrics.stress_sum)},
          {"max_penetration_unit", optional_number(r.metrics.max_penetration_unit)},
          {"max_knot_residual", optional_number(r.metrics.max_knot_residual)}};
}

std::string format_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw OutputError("cannot write " + path.string());
}

std::string surface_obj(const TriMesh& unit_surface, const Frame& frame) {
  std::ostringstream out;
  out << "# ropenet surface: the closed surface the net was computed on (model units)\n";
  for (int v = 0; v < unit_surface.num_vertices(); ++v) {
    const Vec3 p = frame.to_model(unit_surface.vertex(v));
    out << "v " << format_number(p.x()) << ' ' << format_number(p.y()) << ' '
        << format_number(p.z()) << '\n';
  }
  for (int f = 0; f < unit_surface.num_faces(); ++f)
    out << "f " << unit_surface.F(f, 0) + 1 << ' ' << unit_surface.F(f, 1) + 1 << ' '
        << unit_surface.F(f, 2) + 1 << '\n';
  return out.str();
}

std::string net_obj(const RopeGraph& g, const Frame& frame) {
  std::ostringstream out;
  out << "# ropenet net: one polyline per rope edge (model units)\n";
  int next = 1;
  for (int e = 0; e < g.num_edges(); ++e) {
    const RopeEdge& edge = g.edges[e];
    out << "o edge_" << e << '_' << edge_kind_name(edge.kind) << '\n';
    for (const Vec3& u : edge.polyline) {
      const Vec3 p = frame.to_model(u);
      out << "v " << format_number(p.x()) << ' ' << format_number(p.y()) << ' '
          << format_number(p.z()) << '\n';
    }
    out << 'l';
    for (size_t i = 0; i < edge.polyline.size(); ++i) out << ' ' << next + int(i);
    out << '\n';
    next += static_cast<int>(edge.polyline.size());
  }
  return out.str();
}

// An existing target may be replaced only if nothing in it is the user's.
void check_replaceable(const fs::path& target) {
  if (!fs::exists(target)) return;
  if (!fs::is_directory(target))
    throw OutputError("output " + target.string() + " exists and is not a folder");
  const auto& ours = result_file_names();
  for (const auto& entry : fs::directory_iterator(target)) {
    const std::string name = entry.path().filename().string();
    if (std::find(ours.begin(), ours.end(), name) == ours.end())
      throw OutputError("output folder " + target.string() + " holds '" + name +
                        "', which ropenet did not write; choose another -o");
  }
}

// SIGINT/SIGTERM wait while the folder is swapped in, so an interrupt never leaves half of it.
class SignalsBlocked {
 public:
  SignalsBlocked() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~SignalsBlocked() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }

 private:
  sigset_t old_;
};

}  // namespace

const std::vector<std::string>& result_file_names() {
  static const std::vector<std::string> names = {"ropenet.json", "surface.obj", "net.obj",
                                                 "assembly.md", "report.html", "report.png"};
  return names;
}

json result_json(const RunResult& r) {
  const Frame& frame = r.intake.frame;
  json j;
  j["format"] = kFormatName;
  j["tool"] = {{"name", "ropenet"}, {"version", ROPENET_VERSION}};
  j["input"] = input_json(r);
  j["up"] = vec(r.intake.up);
  j["units"] = {{"meters_per_unit", r.intake.meters_per_unit}};
  j["normalization"] = {{"center", vec(frame.center)}, {"scale", frame.scale}};
  j["surface"] = "surface.obj";
  j["object"] = object_json(r);
  j["options"] = options_json(r.options);
  json stages = json::array();
  for (Stage s : r.completed) stages.push_back(stage_name(s));
  j["completed_stages"] = stages;
  j["nodes"] = json::array();
  j["edges"] = json::array();
  j["rotation"] = json::array();
  if (r.net) add_net_json(j, *r.net, frame);
  if (r.hoist) {
    j["hoist"] = hoist_json(*r.hoist, frame);
    if (r.hoist_stats) j["hoist"]["planning"] = hoist_stats_json(*r.hoist_stats, frame);
  }
  j["metrics"] = metrics_json(r);
  j["attempts"] = attempts_json(r.attempts);
  if (r.loops) {
    j["key_loops"] = key_loops_json(*r.loops, frame);
    j["key_loops_summary"] = key_loops_summary_json(*r.loops);
  }
  if (r.field) j["cross_field"] = cross_field_json(*r.field, frame);
  if (r.selection) j["selection"] = selection_json(*r.selection);
  if (r.tightening) {
    const TightenStats& t = *r.tightening;
    j["tightening"] = {{"length_before_unit", t.length_before}, {"length_after_unit", t.length_after},
                       {"rounds", t.rounds},                    {"knot_moves", t.knot_moves},
                       {"rejected_moves", t.rejected_moves},    {"blocked_edges", t.blocked_edges},
                       {"uncrossed_knots", t.uncrossed_knots},  {"restored_knots", t.restored_knots},
                       {"straightened_points", t.straightened_points},
                       {"max_residual", t.max_residual},        {"mean_residual", t.mean_residual},
                       {"tension_ratio", t.tension_ratio},      {"min_tension_evenness", t.min_evenness},
                       {"mean_tension_evenness", t.mean_evenness},
                       {"min_edge_length_unit", t.min_edge_length}, {"touching_edges", t.touching_edges},
                       {"short_edges", t.short_edges},
                       {"friction", t.friction},                {"knot_size_unit", t.knot_size},
                       {"rope_radius_unit", rope_radius_unit(r.intake, r.options)},
                       {"clearance_unit", rope_clearance_unit(r.intake, r.options)},
                       {"converged", t.converged},              {"layout_kept", t.layout_kept},
                       {"tightness_max", t.tightness_max},      {"tightness_min", t.tightness_min},
                       {"tightness_mean", t.tightness_mean},    {"tightness_edges", t.tightness_edges},
                       {"tightness_step_unit", t.tightness_step}, {"max_penetration_unit", t.max_penetration}};
    j["tightening"]["one_tension"] = one_tension_json(t);
  }
  if (r.curves) {
    j["trace_summary"] = trace_summary_json(*r.curves);
    if (r.options.stop_after == Stage::kCurves || r.options.keep_intermediate)
      j["assistant_curves"] = assistant_curves_json(*r.curves, frame);
  }
  json timings = json::object();
  for (const StageTiming& t : r.timings) timings[t.stage] = t.seconds;
  timings["total"] = r.total_seconds;
  j["timings_s"] = timings;
  return j;
}

std::string result_to_json(const RunResult& r) { return result_json(r).dump(1) + "\n"; }

void write_result_folder(const RunResult& r, const std::string& dir) {
  const fs::path target = fs::absolute(fs::path(dir)).lexically_normal();
  const fs::path parent = target.parent_path();
  const std::string name = target.filename().string();
  if (name.empty() || name == "." || name == "..") throw OutputError("bad output folder: " + dir);
  check_replaceable(target);
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw OutputError("cannot create " + parent.string() + ": " + ec.message());

  const std::string tag = std::to_string(getpid());
  const fs::path tmp = parent / ("." + name + ".tmp-" + tag);
  const fs::path old = parent / ("." + name + ".old-" + tag);
  SignalsBlocked quiet;
  fs::remove_all(tmp, ec);
  try {
    fs::create_directory(tmp);
    write_text(tmp / "ropenet.json", result_to_json(r));
    write_text(tmp / "surface.obj", surface_obj(r.intake.surface, r.intake.frame));
    if (r.net) write_text(tmp / "net.obj", net_obj(*r.net, r.intake.frame));
    if (r.assembly) write_text(tmp / "assembly.md", assembly_markdown(*r.assembly, r.input_path, r.hoist));
    if (r.net) write_text(tmp / "report.html", report_html(r));
    const bool replacing = fs::exists(target);
    if (replacing) fs::rename(target, old);
    try {
      fs::rename(tmp, target);
    } catch (...) {
      if (replacing) fs::rename(old, target);
      throw;
    }
    if (replacing) fs::remove_all(old, ec);
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(tmp, ec);
    throw OutputError(std::string("cannot write the result: ") + e.what());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

// ---------------------------------------------------------------------------------------------
// Reading a result back.

namespace {

Vec3 read_vec(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw std::runtime_error(what + " is not a 3-vector");
  Vec3 v(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  if (!v.allFinite()) throw std::runtime_error(what + " is not finite");
  return v;
}

void read_net(const json& j, LoadedResult& out) {
  RopeGraph& g = out.graph;
  for (const json& n : j.at("nodes")) g.nodes.push_back(read_vec(n.at("position"), "node position"));
  for (const json& e : j.at("edges")) {
    RopeEdge edge;
    edge.ends = {e.at("ends").at(0).get<int>(), e.at("ends").at(1).get<int>()};
    for (const json& p : e.at("polyline")) edge.polyline.push_back(read_vec(p, "polyline point"));
    const auto kind = parse_edge_kind(e.value("kind", std::string("assistant")));
    if (!kind) throw std::runtime_error("unknown edge kind");
    edge.kind = *kind;
    g.edges.push_back(std::move(edge));
  }
  if (j.contains("rotation")) {
    for (const json& knot : j.at("rotation")) {
      if (!knot.is_array() || knot.size() != 4)
        throw std::runtime_error("a rotation entry does not list 4 half-edges");
      std::array<HalfEdgeRef, 4> rot;
      for (int i = 0; i < 4; ++i) rot[i] = {knot[i].at(0).get<int>(), knot[i].at(1).get<int>()};
      g.rotation.push_back(rot);
    }
    out.has_rotation = !g.rotation.empty() || g.nodes.empty();
  }
  if (j.contains("circuit")) {
    out.has_circuit = true;
    for (const json& s : j.at("circuit")) {
      CircuitStep step{s.at("edge").get<int>(), s.at("from").get<int>(), s.at("to").get<int>(), true};
      if (s.contains("forward")) {
        step.forward = s.at("forward").get<bool>();
      } else if (step.edge >= 0 && step.edge < g.num_edges()) {
        // `forward` may be left out: from/to say which way an edge is walked, except on an edge
        // whose two ends are one knot, where validate reports the step.
        const std::array<int, 2>& ends = g.edges[step.edge].ends;
        if (ends[0] == ends[1]) out.undirected_loop_steps.push_back(static_cast<int>(g.circuit.size()));
        else step.forward = !(step.from == ends[1] && step.to == ends[0]);
      }
      g.circuit.push_back(step);
    }
  }
}

HoistPlan read_hoist(const json& h) {
  HoistPlan plan;
  if (h.contains("lift_point")) plan.lift_point = read_vec(h.at("lift_point"), "lift_point");
  if (h.contains("gravity_direction")) plan.vertical = -read_vec(h.at("gravity_direction"), "gravity_direction").normalized();
  plan.tilt_deg = h.value("tilt_deg", 0.0);
  plan.center_of_gravity = read_vec(h.at("center_of_gravity"), "center_of_gravity");
  plan.mass_kg = h.at("mass_kg").get<double>();
  for (int i = 0; i < 2; ++i) {
    plan.anchors[i].position = read_vec(h.at("anchors").at(i).at("position"), "anchor");
    plan.anchors[i].edge = h.at("anchors").at(i).at("edge").get<int>();
    plan.sling_tension_n[i] = h.at("sling_tension_n").at(i).get<double>();
    if (h.contains("sling_lengths_m")) plan.sling_length_m[i] = h.at("sling_lengths_m").at(i).get<double>();
  }
  for (const json& t : h.at("edge_tension_n"))
    plan.edge_tension_n.push_back({t.at(0).get<double>(), t.at(1).get<double>()});
  plan.edge_stress_pa = h.at("edge_stress_pa").get<std::vector<double>>();
  plan.material.name = h.at("material").at("name").get<std::string>();
  plan.material.diameter_m = h.at("material").at("diameter_m").get<double>();
  const json& m = h.at("material");
  plan.material.minimum_breaking_force_n = m.value("minimum_breaking_force_n", 0.0);
  plan.material.knot_efficiency = m.value("knot_efficiency", 0.0);
  plan.material.design_factor = m.value("design_factor", 0.0);
  plan.material.working_load_limit_n = m.value("working_load_limit_n", 0.0);
  plan.material.lambda_pa = m.value("lambda_pa", m.value("yield_pa", 0.0));  // yield_pa: files before the limit
  plan.max_stress_pa = h.at("max_stress_pa").get<double>();
  plan.max_tension_n = h.value("max_tension_n", 0.0);
  if (h.contains("suggested_diameter_mm"))
    plan.suggested_diameter_mm = h.at("suggested_diameter_mm").is_null() ? -1 : h.at("suggested_diameter_mm").get<double>();
  plan.valid = h.at("valid").get<bool>();
  plan.reinforcement_rounds = h.value("reinforcement_rounds", 0);
  plan.reinforcement_tied_in = h.value("reinforcement_tied_in", 0);
  if (h.contains("loaded_shape")) {
    const json& l = h.at("loaded_shape");
    plan.loaded_shape = true;
    plan.loaded_hook = read_vec(l.at("hook"), "loaded_shape.hook");
    for (int i = 0; i < 2; ++i) plan.loaded_anchors[i] = read_vec(l.at("anchors").at(i), "loaded_shape.anchors");
    plan.tilt_deg = l.value("tilt_deg", 0.0);
    plan.unleveled_tilt_deg = l.value("unleveled_tilt_deg", 0.0);
  }
  return plan;
}

TriMesh read_surface(const std::string& path) {
  const RawMesh raw = read_mesh(path);
  TriMesh mesh;
  mesh.V.resize(static_cast<int>(raw.points.size()), 3);
  for (size_t i = 0; i < raw.points.size(); ++i) mesh.V.row(i) = raw.points[i].transpose();
  mesh.F.resize(static_cast<int>(raw.polygons.size()), 3);
  for (size_t f = 0; f < raw.polygons.size(); ++f) {
    if (raw.polygons[f].size() != 3) throw InputError(path, 0, "surface face is not a triangle");
    mesh.F.row(f) << raw.polygons[f][0], raw.polygons[f][1], raw.polygons[f][2];
  }
  return mesh;
}

}  // namespace

bool LoadedResult::completed_stage(const std::string& stage) const {
  return std::find(completed.begin(), completed.end(), stage) != completed.end();
}

LoadedResult load_result_folder(const std::string& dir) {
  LoadedResult out;
  out.dir = dir;
  const std::string json_path = (fs::path(dir) / "ropenet.json").string();
  std::ifstream in(json_path, std::ios::binary);
  if (!in) throw InputError(json_path, 0, "cannot open (is this a ropenet result folder?)");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(json_path, 0, std::string("not valid JSON: ") + e.what());
  }
  try {
    out.format = j.at("format").get<std::string>();
    if (out.format != kFormatName)
      throw std::runtime_error("format is '" + out.format + "', expected " + kFormatName);
    out.completed = j.value("completed_stages", std::vector<std::string>{});
    out.frame.center = read_vec(j.at("normalization").at("center"), "normalization.center");
    out.frame.scale = j.at("normalization").at("scale").get<double>();
    if (!(out.frame.scale > 0)) throw std::runtime_error("normalization.scale is not positive");
    out.up = read_vec(j.at("up"), "up");
    out.meters_per_unit = j.at("units").at("meters_per_unit").get<double>();
    read_net(j, out);
    if (j.contains("hoist") && !j["hoist"].is_null()) {
      out.hoist = read_hoist(j["hoist"]);
      if (!j["hoist"].contains("gravity_direction")) out.hoist->vertical = out.up.normalized();  // a level plan
      out.rope_diameter_m = out.hoist->material.diameter_m;
    } else if (j.contains("options") && j["options"].contains("rope_diameter_mm")) {
      out.rope_diameter_m = j["options"]["rope_diameter_mm"].get<double>() / 1000.0;
    }
    if (j.contains("tightening")) {
      out.friction = j["tightening"].value("friction", 0.0);
      out.knot_size_unit = j["tightening"].value("knot_size_unit", 0.0);
      out.tension_ratio = j["tightening"].value("tension_ratio", 1.0);
      out.min_edge_length_unit = j["tightening"].value("min_edge_length_unit", 0.0);
      out.rope_radius_unit = j["tightening"].value("rope_radius_unit", 0.0);
      out.clearance_unit = j["tightening"].value("clearance_unit", out.rope_radius_unit);
    }
    const std::string surface = j.value("surface", std::string("surface.obj"));
    out.surface = read_surface((fs::path(dir) / surface).string());
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(json_path, 0, e.what());
  }
  return out;
}

}  // namespace ropenet
