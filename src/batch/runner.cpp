// `ropenet batch`: runs each model as a child `ropenet run` process, `jobs` at a time, with a
// timeout; a crash or timeout is that model's record, never the batch's end.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "ropenet/batch/batch.h"
#include "ropenet/core/errors.h"
#include "ropenet/report/result_io.h"
#include "ropenet/report/validate.h"

extern char** environ;

namespace ropenet {
namespace fs = std::filesystem;

namespace {

std::atomic<int> g_stop_signal{0};
void on_stop_signal(int sig) { g_stop_signal = sig; }

// SIGINT and SIGTERM set a flag for the batch loop while it runs; the old handlers come back.
class StopSignals {
 public:
  StopSignals() {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Written whole or not at all: a temporary file renamed into place.
void write_file_atomically(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw OutputError("cannot write " + tmp.string());
  }
  fs::rename(tmp, p);
}

struct Running {
  BatchModel model;
  pid_t pid = -1;
  std::chrono::steady_clock::time_point start;
  bool terminated = false;  // sent SIGTERM (timeout or stop); SIGKILL follows after a grace
  std::chrono::steady_clock::time_point terminated_at;
  bool timed_out = false;
};

class BatchRunner {
 public:
  explicit BatchRunner(const BatchOptions& o) : opt_(o), out_(fs::absolute(o.out)), logs_(out_ / "logs") {}

  std::vector<ModelRecord> run() {
    const std::vector<BatchModel> models = batch_models(opt_.paths);
    std::error_code ec;
    fs::create_directories(logs_, ec);
    if (ec) throw OutputError("cannot create " + logs_.string() + ": " + ec.message());
    std::deque<BatchModel> todo;
    for (const BatchModel& m : models)
      if (!fs::exists(record_path(m))) todo.push_back(m);
    say(std::to_string(models.size()) + " models, " + std::to_string(models.size() - todo.size()) +
        " already done, " + std::to_string(opt_.jobs) + " at a time");
    done_ = static_cast<int>(models.size() - todo.size());
    total_ = static_cast<int>(models.size());
    {
      StopSignals signals;
      std::vector<Running> running;
      while (!todo.empty() || !running.empty()) {
        if (g_stop_signal) stop_all(running);
        while (!g_stop_signal && !todo.empty() && static_cast<int>(running.size()) < opt_.jobs) {
          running.push_back(start(todo.front()));
          todo.pop_front();
        }
        if (g_stop_signal && todo.size()) todo.clear();
        reap(running);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    std::vector<ModelRecord> records;
    for (const BatchModel& m : models)
      if (fs::exists(record_path(m))) records.push_back(record_from_json(read_file(record_path(m)), record_path(m).string()));
    write_file_atomically(out_ / "summary.csv", summary_csv(records));
    write_file_atomically(out_ / "summary.md", summary_markdown(records));
    if (g_stop_signal) {
      const int sig = g_stop_signal.exchange(0);
      throw InterruptedError(std::string("batch stopped by ") + strsignal(sig) + "; " + std::to_string(records.size()) +
                             " of " + std::to_string(models.size()) + " models finished (run it again to resume)");
    }
    return records;
  }

 private:
  fs::path record_path(const BatchModel& m) const { return logs_ / (m.name + ".record.json"); }
  fs::path log_path(const BatchModel& m) const { return logs_ / (m.name + ".log"); }
  fs::path result_dir(const BatchModel& m) const { return out_ / m.name; }

  void say(const std::string& line) const {
    if (!opt_.quiet) std::fprintf(stderr, "[batch] %s\n", line.c_str());
  }

  // `ropenet run MODEL -o DIR/NAME --json-log …`, its stdout and stderr into the model's log,
  // in a process group of its own (so a stop reaches it and everything it started).
  Running start(const BatchModel& m) {
    std::vector<std::string> args = {opt_.program, "run", m.input, "-o", result_dir(m).string(), "--json-log"};
    args.insert(args.end(), opt_.run_args.begin(), opt_.run_args.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    const std::string log = log_path(m).string();
    posix_spawn_file_actions_addopen(&files, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&files, 2, 1);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attr, 0);
    Running r;
    r.model = m;
    r.start = std::chrono::steady_clock::now();
    const int err = posix_spawn(&r.pid, opt_.program.c_str(), &files, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&files);
    posix_spawnattr_destroy(&attr);
    if (err != 0) throw OutputError("cannot start " + opt_.program + ": " + std::strerror(err));
    return r;
  }

  void terminate(Running& r) {
    if (r.terminated) return;
    kill(-r.pid, SIGTERM);
    r.terminated = true;
    r.terminated_at = std::chrono::steady_clock::now();
  }

  void stop_all(std::vector<Running>& running) {
    for (Running& r : running) terminate(r);
  }

  // Collects the models that ended; stops the ones past their time (SIGTERM, then SIGKILL
  // five seconds later: a run blocks signals only while it renames its result into place).
  void reap(std::vector<Running>& running) {
    const auto now = std::chrono::steady_clock::now();
    for (size_t i = 0; i < running.size();) {
      Running& r = running[i];
      const double elapsed = std::chrono::duration<double>(now - r.start).count();
      if (!r.terminated && elapsed > opt_.timeout_s) {
        r.timed_out = true;
        terminate(r);
      }
      if (r.terminated && std::chrono::duration<double>(now - r.terminated_at).count() > 5) kill(-r.pid, SIGKILL);
      int status = 0;
      struct rusage usage {};
      const pid_t got = wait4(r.pid, &status, WNOHANG, &usage);
      if (got != r.pid) {
        ++i;
        continue;
      }
      finish(r, status, usage, elapsed);
      running.erase(running.begin() + i);
    }
  }

  void finish(const Running& r, int status, const struct rusage& usage, double elapsed) {
    kill(-r.pid, SIGKILL);  // anything the run left behind in its group
    remove_leftovers(r.model);
    const bool stopped_by_us = r.terminated && !r.timed_out;
    if (stopped_by_us) return;  // no record: the model runs again when the batch resumes
    ModelRecord rec;
    rec.name = r.model.name;
    rec.input = r.model.input;
    rec.seconds = elapsed;
    rec.peak_memory_mb = usage.ru_maxrss / 1024.0;  // Linux: kilobytes
    if (WIFEXITED(status)) rec.exit_code = WEXITSTATUS(status);
    read_run_log(read_file(log_path(r.model)), rec);
    written_stage_times(r.model, rec);
    if (r.timed_out) {
      rec.exit_code = -1;
      rec.status = "timed out";
      rec.message = "stopped after " + std::to_string(static_cast<int>(opt_.timeout_s)) + " s (--timeout-s)";
    } else if (WIFSIGNALED(status)) {
      rec.status = "crashed";
      rec.message = std::string("killed by ") + strsignal(WTERMSIG(status));
    }
    rec.valid = rec.exit_code == 0 && validates(r.model, rec);
    write_file_atomically(record_path(r.model), record_to_json(rec));
    ++done_;
    say("[" + std::to_string(done_) + "/" + std::to_string(total_) + "] " + rec.name + ": " + rec.status +
        (rec.message.empty() ? "" : " (" + rec.message + ")") + ", " + std::to_string(rec.seconds).substr(0, 5) + " s");
  }

  // Where the run wrote its result, the stage times of the net it wrote (the log's are the first
  // pass's; a repair try's stages run quietly) and the repair's, from its ropenet.json.
  void written_stage_times(const BatchModel& m, ModelRecord& rec) const {
    const fs::path json_path = result_dir(m) / "ropenet.json";
    if (!fs::exists(json_path)) return;
    const nlohmann::json j = nlohmann::json::parse(read_file(json_path.string()), nullptr, false);
    if (j.is_discarded() || !j.contains("timings_s") || !j["timings_s"].is_object()) return;
    rec.stage_seconds.clear();
    for (const auto& [stage, seconds] : j["timings_s"].items())
      if (stage != "total" && seconds.is_number()) rec.stage_seconds.emplace_back(stage, seconds.get<double>());
  }

  // `ropenet validate` on a written result; its failures go into the record's message.
  bool validates(const BatchModel& m, ModelRecord& rec) const {
    try {
      const ValidationReport report = validate_result(load_result_folder(result_dir(m).string()));
      if (!report.ok()) rec.message = "validate: " + report.text();
      return report.ok();
    } catch (const Error& e) {
      rec.message = std::string("validate: ") + e.what();
      return false;
    }
  }

  // A killed run may leave its temporary folders (.NAME.tmp-PID, .NAME.old-PID) behind.
  void remove_leftovers(const BatchModel& m) const {
    std::error_code ec;
    const std::string prefix = "." + m.name + ".";
    for (const auto& entry : fs::directory_iterator(out_, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(prefix + "tmp-", 0) == 0 || name.rfind(prefix + "old-", 0) == 0) fs::remove_all(entry.path(), ec);
    }
  }

  const BatchOptions& opt_;
  const fs::path out_, logs_;
  int done_ = 0, total_ = 0;
};

}  // namespace

std::vector<ModelRecord> run_batch(const BatchOptions& options) {
  if (options.jobs < 1) throw UsageError("--jobs must be at least 1");
  if (!(options.timeout_s > 0)) throw UsageError("--timeout-s must be positive");
  if (options.out.empty()) throw UsageError("batch: -o DIR is required");
  return BatchRunner(options).run();
}

}  // namespace ropenet
