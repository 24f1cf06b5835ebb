// `ropenet batch` (DESIGN §5, §7): many models, each run as its own `ropenet run` process so a
// crash or a timeout of one never stops the others; one result folder per model, a record per
// model (what makes a batch resumable), summary.csv and summary.md.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace ropenet {

/// One model of a batch: its name (the result folder's) and what `ropenet run` is given.
struct BatchModel {
  std::string name;
  std::string input;  ///< a mesh file or shape:NAME
};

/// The models named by `paths`: mesh files (.obj .off .ply .stl), shape:NAME, and the mesh files
/// directly inside folders (not their subfolders), sorted by path within each folder. Names are
/// the file stems, made unique with -2, -3 … in that order. Throws UsageError for a path that
/// does not exist.
std::vector<BatchModel> batch_models(const std::vector<std::string>& paths);

/// What one model's run gave.
struct ModelRecord {
  std::string name, input;
  int exit_code = -1;                 ///< the run's exit code; -1 when it crashed or timed out
  std::string status;                 ///< ok · not safe to lift · no net · bad input · usage · crashed · timed out
  std::string message;                ///< the run's error line, or the signal that ended it
  bool valid = false;                 ///< written, `validate` passes and the hoist plan is safe
  std::map<std::string, double> numbers;      ///< facts from the run's JSON log
  std::map<std::string, std::string> words;   ///< facts that are text (repair, hoist_valid)
  std::vector<std::pair<std::string, double>> stage_seconds;  ///< in stage order
  double seconds = 0;                 ///< wall time of the whole process
  double peak_memory_mb = 0;          ///< the process's peak resident set
};

/// Fills the status, the message, the facts and the stage times of `record` from the run's
/// exit code and its `--json-log` stderr text (pure: no files, no processes).
void read_run_log(const std::string& log, ModelRecord& record);

/// Status word for an exit code.
std::string status_for_exit(int exit_code);

/// A record as JSON text, and back (throws InputError naming `source` if it is not one).
std::string record_to_json(const ModelRecord& record);
ModelRecord record_from_json(const std::string& text, const std::string& source);

/// The summary table, one row per record in the given order: CSV, and Markdown with medians.
std::string summary_csv(const std::vector<ModelRecord>& records);
std::string summary_markdown(const std::vector<ModelRecord>& records);

struct BatchOptions {
  std::vector<std::string> paths;
  std::string out;                     ///< the batch folder
  int jobs = 1;                        ///< models run at once
  double timeout_s = 900;              ///< a model still running after this is killed
  std::string program;                 ///< the ropenet executable the models run with
  std::vector<std::string> run_args;   ///< options passed on to every `ropenet run`
  bool quiet = false;
};

/// Runs the batch: skips models whose record exists (a finished model), runs the rest `jobs`
/// at a time, writes each record as its model ends and the summaries at the end. Returns the
/// records of all models in order. Interrupted (SIGINT, SIGTERM): stops the running models,
/// keeps the records of the finished ones and throws InterruptedError.
std::vector<ModelRecord> run_batch(const BatchOptions& options);

}  // namespace ropenet
