// ropenet command line (DESIGN §5): run, demo, shapes, validate, batch.
// Exit codes: 0 ok · 1 validate found a broken invariant · 2 usage · 3 bad input ·
// 4 no valid net (or a stage not implemented yet) · 5 net written but not safe to lift (no safe hoist
// plan, or the tight net would slide at one tension).
#include <CLI/CLI.hpp>
#include <sys/resource.h>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>
#include <thread>
#include <sstream>

#include "ropenet/batch/batch.h"
#include "ropenet/core/errors.h"
#include "ropenet/hoist/materials.h"
#include "ropenet/intake/shapes.h"
#include "ropenet/pipeline.h"
#include "ropenet/report/result_io.h"
#include "ropenet/report/validate.h"

namespace fs = std::filesystem;
using namespace ropenet;

namespace {

// Progress on stderr: a line per stage, or JSON lines with --json-log.
class ConsoleProgress : public Progress {
 public:
  ConsoleProgress(bool quiet, bool json) : quiet_(quiet), json_(json) {}
  void stage_begin(const std::string& stage) override {
    if (quiet_) return;
    if (json_) std::fprintf(stderr, "{\"event\":\"stage_begin\",\"stage\":\"%s\"}\n", stage.c_str());
    else std::fprintf(stderr, "[ropenet] %-9s ...\n", stage.c_str());
  }
  void stage_end(const std::string& stage, double seconds) override {
    if (quiet_) return;
    // The process's peak resident set so far: what each stage adds to it shows in a scaling run.
    struct rusage usage {};
    getrusage(RUSAGE_SELF, &usage);
    if (json_)
      std::fprintf(stderr, "{\"event\":\"stage_end\",\"stage\":\"%s\",\"seconds\":%.6f,\"peak_mb\":%.1f}\n",
                   stage.c_str(), seconds, usage.ru_maxrss / 1024.0);
    else std::fprintf(stderr, "[ropenet] %-9s done in %.2f s\n", stage.c_str(), seconds);
  }
  void note(const std::string& text) override {
    if (quiet_) return;
    if (json_) std::fprintf(stderr, "{\"event\":\"note\",\"text\":%s}\n", quoted(text).c_str());
    else std::fprintf(stderr, "[ropenet]   %s\n", text.c_str());
  }
  // Facts go to the JSON log only (ropenet batch reads them); the text log has the notes.
  void fact(const std::string& key, double value) override {
    if (json_ && !quiet_) std::fprintf(stderr, "{\"event\":\"fact\",\"key\":%s,\"value\":%.17g}\n", quoted(key).c_str(), value);
  }
  void fact(const std::string& key, const std::string& value) override {
    if (json_ && !quiet_)
      std::fprintf(stderr, "{\"event\":\"fact\",\"key\":%s,\"value\":%s}\n", quoted(key).c_str(), quoted(value).c_str());
  }

 private:
  static std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (char ch : s) {
      if (ch == '"' || ch == '\\') out += '\\';
      if (static_cast<unsigned char>(ch) >= 0x20) out += ch;
    }
    return out + "\"";
  }
  bool quiet_, json_;
};

struct RunArgs {
  std::string mesh;
  std::string out;
  std::string up = "z";
  std::string stop_after = "assembly";
  double height_m = 0, unit_m = 0, mass_kg = 0, envelope = 0;
  bool quiet = false, json_log = false;
  RunOptions options;
};

void add_run_options(CLI::App* cmd, RunArgs& a) {
  cmd->add_option("-o,--out", a.out, "result folder (default out/<mesh name>)");
  cmd->add_option("--up", a.up, "vertical axis: x, y, z, -x, -y, -z or a,b,c")->capture_default_str();
  cmd->add_option("--height-m", a.height_m, "physical height along up, metres (default 1)");
  cmd->add_option("--unit-m", a.unit_m, "metres per model unit (instead of --height-m)");
  cmd->add_option("--mass-kg", a.mass_kg, "object mass, kg (default density x volume)");
  cmd->add_option("--density", a.options.density_kg_m3, "density, kg/m^3")->capture_default_str();
  cmd->add_option("--material", a.options.material, "rope material: " + material_names())->capture_default_str();
  cmd->add_option("--rope-diameter-mm", a.options.rope_diameter_mm, "rope diameter, mm")->capture_default_str();
  cmd->add_option("--design-factor", a.options.design_factor,
                  "working load limit = breaking force x knot efficiency / this (ASME B30.9: 5; EN 1492: 7)")
      ->capture_default_str();
  cmd->add_option("--knot-efficiency", a.options.knot_efficiency,
                  "share of the rope's breaking force a knot keeps (0-1]")
      ->capture_default_str();
  cmd->add_option("--lift-height", a.options.lift_height, "hook above the object's top, unit frame")
      ->capture_default_str();
  cmd->add_option("--friction", a.options.friction, "friction coefficient between rope and object")
      ->capture_default_str();
  cmd->add_option("--k1", a.options.k1, "min curves per ending-loop side (eq. 7)")->capture_default_str();
  cmd->add_option("--k2", a.options.k2, "max curves per ending-loop side (eq. 7)")->capture_default_str();
  cmd->add_option("--seed", a.options.seed, "random seed")->capture_default_str();
  cmd->add_option("--threads", a.options.threads, "worker threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--target-faces", a.options.target_faces, "remeshing target, faces")->capture_default_str();
  cmd->add_option("--repair-budget", a.options.repair_budget,
                  "repair tries in all: nets chosen again, reinforcement loops (0 = none)")->capture_default_str();
  cmd->add_option("--selection-work", a.options.selection_work_budget,
                  "one curve selection's solves together, simplex iterations x (variables + rows) (0 = no bound but nodes)")
      ->capture_default_str();
  cmd->add_option("--repair-work", a.options.repair_work_budget,
                  "surface queries the repair tries may make in all (0 = bounded by --repair-budget alone)")
      ->capture_default_str();
  cmd->add_option("--max-input-faces", a.options.max_input_faces, "larger inputs are refused")->capture_default_str();
  cmd->add_option("--sdf-clusters", a.options.sdf_clusters, "SDF levels k of the segmentation (paper 4.1)")->capture_default_str();
  cmd->add_option("--sdf-smoothing", a.options.sdf_smoothing, "graph-cut smoothing of the segmentation")->capture_default_str();
  cmd->add_option("--envelope", a.envelope, "force the alpha wrap with this alpha (unit frame)");
  cmd->add_option("--stop-after", a.stop_after,
                  "intake|loops|field|curves|select|tighten|hoist|assembly")->capture_default_str();
  cmd->add_flag("--keep-intermediate", a.options.keep_intermediate, "keep key loops and curves in the JSON");
  cmd->add_flag("-q,--quiet", a.quiet, "no progress on stderr");
  cmd->add_flag("--json-log", a.json_log, "progress as JSON lines on stderr");
}

RunOptions finish_options(const RunArgs& a, const CLI::App* cmd) {
  RunOptions o = a.options;
  o.up = parse_up(a.up);
  const auto stage = parse_stage(a.stop_after);
  if (!stage) throw UsageError("--stop-after: unknown stage '" + a.stop_after + "'");
  o.stop_after = *stage;
  if (cmd->count("--height-m")) o.height_m = a.height_m;
  if (cmd->count("--unit-m")) o.unit_m = a.unit_m;
  if (cmd->count("--mass-kg")) o.mass_kg = a.mass_kg;
  if (cmd->count("--envelope")) o.envelope = a.envelope;
  if (o.threads < 0) throw UsageError("--threads must be >= 0");
  return o;
}

std::string default_out(const std::string& mesh) {
  if (mesh.rfind("shape:", 0) == 0) return "out/" + mesh.substr(6);
  return "out/" + fs::path(mesh).stem().string();
}

// Why the plan is invalid: no pair holds the net at all (and where the closest lets it slip),
// or every pair that holds overloads a rope.
std::string why_no_safe_plan(const RunResult& result) {
  const HoistStats* st = result.hoist_stats ? &*result.hoist_stats : nullptr;
  if (st && st->solved_pairs == 0)
    return "no anchor pair on the net meets the rigging rules at any lift height tried (two anchors across the "
           "plumb line through the centre of gravity, slings 45-60 degrees to the horizontal)";
  if (!st || !st->none_held) {
    const std::string over = overload_text(*result.hoist);
    return over.empty() ? "no hoisting plan keeps every rope and sling under " + rope_rating_text(result.hoist->material)
                        : over;
  }
  const Vec3 at = result.intake.frame.to_model(st->closest_slip_point);
  char where[160];
  std::snprintf(where, sizeof where, "%s at (%.4g, %.4g, %.4g)",
                st->closest_slip_knot >= 0 ? ("knot " + std::to_string(st->closest_slip_knot)).c_str() : "the rope",
                at.x(), at.y(), at.z());
  char text[400];
  std::snprintf(text, sizeof text,
                "no anchor pair holds the net: of the %d solved, the closest leaves %.2g %% of the weight unbalanced, "
                "the most at %s (the net would slip there)",
                st->solved_pairs, 100 * st->closest_residual, where);
  return text;
}

// Why the tightened net would not stay as written: knots its ropes would pull across the
// surface if the rope carried one tension, as a net tied from one rope and pulled tight does.
std::string why_not_tight(const TightenStats& t) {
  size_t worst = 0;
  for (size_t k = 0; k < t.one_tension.size(); ++k)
    if (t.one_tension[k].friction_held > t.one_tension[worst].friction_held) worst = k;
  char text[300];
  std::snprintf(text, sizeof text,
                "the tightened net would slide at one tension: %d of %zu knots are out of balance with friction %.3g "
                "(the most knot %zu, residual %.3g of the tension; %.3g frictionless)",
                t.sliding_knots, t.one_tension.size(), kOneTensionFrictionShare * t.friction, worst,
                t.one_tension.empty() ? 0.0 : t.one_tension[worst].friction_held,
                t.one_tension.empty() ? 0.0 : t.one_tension[worst].frictionless);
  return text;
}

int do_run(const RunArgs& a, const CLI::App* cmd) {
  const RunOptions options = finish_options(a, cmd);
  const std::string out = a.out.empty() ? default_out(a.mesh) : a.out;
  ConsoleProgress progress(a.quiet, a.json_log);
  const RawMesh raw = load_input(a.mesh);
  const RunResult result = run_pipeline(raw, a.mesh, options, &progress);
  write_result_folder(result, out);
  if (result.hoist && !result.hoist->valid) {
    std::fprintf(stderr, "ropenet: error: %s; net written to %s, plan marked invalid\n", why_no_safe_plan(result).c_str(),
                 out.c_str());
    return static_cast<int>(ExitCode::kNoSafeHoist);
  }
  if (result.tightening && !result.tightening->holds_at_one_tension) {
    std::fprintf(stderr, "ropenet: error: %s; net written to %s, marked as not holding\n",
                 why_not_tight(*result.tightening).c_str(), out.c_str());
    return static_cast<int>(ExitCode::kNoSafeHoist);
  }
  if (a.quiet) return 0;
  if (a.json_log)
    std::fprintf(stderr, "{\"event\":\"written\",\"seconds\":%.6f}\n", result.total_seconds);
  else std::fprintf(stderr, "[ropenet] wrote %s (%.2f s)\n", out.c_str(), result.total_seconds);
  return 0;
}

int do_shapes() {
  for (const ShapeInfo& s : list_shapes())
    std::printf("%-14s %s%s\n", s.name.c_str(), s.description.c_str(),
                s.name == demo_shape_name() ? " (demo)" : "");
  return 0;
}

int do_validate(const std::string& dir) {
  const LoadedResult loaded = load_result_folder(dir);
  const ValidationReport report = validate_result(loaded);
  std::fputs(report.text().c_str(), stdout);
  return report.ok() ? 0 : static_cast<int>(ExitCode::kInvalid);
}

// The options given to `ropenet batch` that every `ropenet run` of it receives.
std::vector<std::string> forwarded_run_options(const CLI::App* batch) {
  static const std::set<std::string> batch_own = {"out", "jobs", "timeout-s", "quiet", "json-log", "help"};
  std::vector<std::string> args;
  for (const CLI::Option* opt : batch->get_options()) {
    if (opt->count() == 0 || opt->get_lnames().empty()) continue;
    const std::string name = opt->get_lnames().front();
    if (batch_own.count(name)) continue;
    if (opt->get_type_size() == 0) {
      args.push_back("--" + name);
      continue;
    }
    for (const std::string& value : opt->results()) {
      args.push_back("--" + name);
      args.push_back(value);
    }
  }
  return args;
}

int do_batch(BatchOptions opt, const RunArgs& a, const CLI::App* cmd) {
  finish_options(a, cmd);  // the same checks as a run, once, before any model starts
  opt.out = a.out;
  opt.quiet = a.quiet;
  opt.program = fs::read_symlink("/proc/self/exe").string();
  opt.run_args = forwarded_run_options(cmd);
  if (!cmd->count("--threads")) {
    // The cores shared out among the models that run at once.
    const int cores = std::max(1u, std::thread::hardware_concurrency());
    opt.run_args.push_back("--threads");
    opt.run_args.push_back(std::to_string(std::max(1, cores / std::max(1, opt.jobs))));
  }
  const std::vector<ModelRecord> records = run_batch(opt);
  int valid = 0;
  for (const ModelRecord& r : records) valid += r.valid;
  if (!a.quiet)
    std::fprintf(stderr, "[batch] %d of %zu models valid; summary in %s/summary.md\n", valid, records.size(),
                 opt.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ropenet — rope nets that wrap an object so a crane can lift it (Liu et al. 2021)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("ropenet ") + ROPENET_VERSION);

  RunArgs run_args;
  CLI::App* run = app.add_subcommand("run", "compute a rope net for a mesh file or shape:NAME");
  run->add_option("mesh", run_args.mesh, "mesh file (.obj .off .ply .stl) or shape:NAME")->required();
  add_run_options(run, run_args);

  RunArgs demo_args;
  CLI::App* demo = app.add_subcommand("demo", "run the built-in demo object");
  add_run_options(demo, demo_args);

  app.add_subcommand("shapes", "list the built-in objects");

  std::string validate_dir;
  CLI::App* validate = app.add_subcommand("validate", "re-check every invariant of a result folder");
  validate->add_option("dir", validate_dir, "result folder")->required();

  BatchOptions batch_opts;
  RunArgs batch_args;
  CLI::App* batch = app.add_subcommand("batch", "many models, one summary table");
  batch->add_option("paths", batch_opts.paths, "mesh files, folders of them, shape:NAME")->required();
  add_run_options(batch, batch_args);  // -o is the batch's folder; the other options go to every run
  batch->add_option("-j,--jobs", batch_opts.jobs, "models run at once")->capture_default_str();
  batch->add_option("--timeout-s", batch_opts.timeout_s, "a model still running after this is stopped")
      ->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the help text or the usage error; our exit code for bad usage is 2.
    return app.exit(e) == 0 ? 0 : static_cast<int>(ExitCode::kUsage);
  }
  try {
    if (run->parsed()) return do_run(run_args, run);
    if (demo->parsed()) {
      demo_args.mesh = "shape:" + demo_shape_name();
      if (demo_args.out.empty()) demo_args.out = "out/demo";
      return do_run(demo_args, demo);
    }
    if (app.got_subcommand("shapes")) return do_shapes();
    if (validate->parsed()) return do_validate(validate_dir);
    if (batch->parsed()) return do_batch(batch_opts, batch_args, batch);
  } catch (const Error& e) {
    std::fprintf(stderr, "ropenet: error: %s\n", e.what());
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ropenet: internal error: %s\n", e.what());
    return static_cast<int>(ExitCode::kInternal);
  }
  return 0;
}
