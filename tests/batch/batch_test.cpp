// `ropenet batch`: every model gets a record and a row whatever happens to the others; a second
// run resumes; crashes, timeouts and interruptions are recorded or undone, never half-written.
#include <gtest/gtest.h>

#include <map>
#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "ropenet/batch/batch.h"
#include "ropenet/core/errors.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using namespace ropenet;
using ropenet::testing::count_lines;
using ropenet::testing::mesh_path;
using ropenet::testing::read_file;
using ropenet::testing::run_cli;
using ropenet::testing::scratch_dir;

namespace {

// A stand-in for `ropenet run` that does what `body` says (a shell script).
std::string fake_program(const std::string& dir, const std::string& body) {
  const std::string path = dir + "/fake-ropenet.sh";
  std::ofstream(path) << "#!/bin/sh\n" << body << "\n";
  chmod(path.c_str(), 0755);
  return path;
}

bool has_leftover_temp_folder(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

TEST(BatchModels, FilesFoldersAndShapesInOrderWithUniqueNames) {
  const std::string dir = scratch_dir("batch-models");
  fs::create_directories(dir + "/a");
  fs::create_directories(dir + "/a/sub");
  for (const char* f : {"/a/zeta.obj", "/a/alpha.OFF", "/a/notes.txt", "/a/sub/deep.obj", "/alpha.stl"})
    std::ofstream(dir + f) << "x";
  const auto models = batch_models({dir + "/a", "shape:cube", dir + "/alpha.stl"});
  ASSERT_EQ(models.size(), 4u);  // not notes.txt, not the subfolder's mesh
  EXPECT_EQ(models[0].name, "alpha");
  EXPECT_EQ(models[1].name, "zeta");
  EXPECT_EQ(models[2].name, "cube");
  EXPECT_EQ(models[2].input, "shape:cube");
  EXPECT_EQ(models[3].name, "alpha-2");
  EXPECT_THROW(batch_models({dir + "/missing.obj"}), UsageError);
}

TEST(BatchLog, FactsStageTimesAndTheErrorLineAreRead) {
  ModelRecord r;
  r.exit_code = 4;
  read_run_log(
      "{\"event\":\"stage_begin\",\"stage\":\"intake\"}\n"
      "{\"event\":\"fact\",\"key\":\"faces_in\",\"value\":5120}\n"
      "{\"event\":\"fact\",\"key\":\"repair\",\"value\":\"wrapped\"}\n"
      "{\"event\":\"stage_end\",\"stage\":\"intake\",\"seconds\":0.5}\n"
      "{\"event\":\"fact\",\"key\":\"knots\",\"value\":14}\n"
      "{\"event\":\"stage_end\",\"stage\":\"select\",\"seconds\":1.25}\n"
      "{not json\n"
      "ropenet: error: tightening changed the net's layout; not written\n",
      r);
  EXPECT_EQ(r.status, "no net");
  EXPECT_EQ(r.message, "tightening changed the net's layout; not written");
  EXPECT_EQ(r.numbers.at("faces_in"), 5120);
  EXPECT_EQ(r.numbers.at("knots"), 14);
  EXPECT_EQ(r.words.at("repair"), "wrapped");
  ASSERT_EQ(r.stage_seconds.size(), 2u);
  EXPECT_EQ(r.stage_seconds[1].first, "select");
  EXPECT_DOUBLE_EQ(r.stage_seconds[1].second, 1.25);
  // A record survives its JSON round trip.
  const ModelRecord back = record_from_json(record_to_json(r), "record");
  EXPECT_EQ(back.message, r.message);
  EXPECT_EQ(back.numbers, r.numbers);
  EXPECT_EQ(back.stage_seconds, r.stage_seconds);
  EXPECT_THROW(record_from_json("{}", "record"), InputError);
}

TEST(BatchSummary, OneRowPerModelAndMediansOfWhatExists) {
  ModelRecord a, b;
  a.name = "a", b.name = "b, with comma";
  a.exit_code = 0, b.exit_code = 4;
  a.numbers = {{"knots", 10}, {"rope_length_unit", 2}, {"meters_per_unit_frame", 1.5}};
  b.numbers = {{"knots", 20}};
  const std::string csv = summary_csv({a, b});
  EXPECT_EQ(count_lines(csv), 3);
  EXPECT_NE(csv.find("\"b, with comma\""), std::string::npos);
  EXPECT_NE(csv.find(",3.00,"), std::string::npos);  // rope in metres = 2 × 1.5
  const std::string md = summary_markdown({a, b});
  EXPECT_NE(md.find("| **median** |"), std::string::npos);
  EXPECT_NE(md.find(" 15 |"), std::string::npos);  // median knots
}

// Two real runs and a broken file: each its row, folder or not, and a second batch skips them.
TEST(BatchCli, RunsEveryModelSummarisesAndResumes) {
  const std::string out = scratch_dir("batch-cli") + "/b";
  const std::string models = "shape:cube '" + mesh_path("bad/notenoughindices.obj") + "' shape:sphere";
  const auto r = run_cli("batch " + models + " -o '" + out + "' --jobs 2 --stop-after intake --target-faces 3000");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_file(out + "/summary.csv");
  EXPECT_EQ(count_lines(csv), 4) << csv;
  EXPECT_NE(csv.find("cube,0,ok,yes"), std::string::npos) << csv;
  EXPECT_NE(csv.find("notenoughindices,3,bad input,no"), std::string::npos) << csv;
  EXPECT_NE(csv.find("face with fewer than 3 vertices"), std::string::npos) << csv;
  EXPECT_TRUE(fs::exists(out + "/cube/ropenet.json"));
  EXPECT_TRUE(fs::exists(out + "/sphere/ropenet.json"));
  EXPECT_FALSE(fs::exists(out + "/notenoughindices"));
  EXPECT_TRUE(fs::exists(out + "/summary.md"));

  // Resumed: every model has its record, so none runs again — the records stay as they were.
  std::map<std::string, std::pair<std::string, fs::file_time_type>> records;
  for (const char* name : {"cube", "notenoughindices", "sphere"}) {
    const std::string path = out + "/logs/" + name + ".record.json";
    ASSERT_TRUE(fs::exists(path)) << path;
    records[path] = {read_file(path), fs::last_write_time(path)};
  }
  const auto again = run_cli("batch " + models + " -o '" + out + "' --stop-after intake --target-faces 3000");
  EXPECT_EQ(again.exit_code, 0) << again.err;
  for (const auto& [path, was] : records) {
    EXPECT_EQ(read_file(path), was.first) << path;
    EXPECT_EQ(fs::last_write_time(path), was.second) << path;
  }
  EXPECT_EQ(read_file(out + "/summary.csv"), csv);
}

TEST(BatchCli, UsageErrors) {
  EXPECT_EQ(run_cli("batch shape:cube").exit_code, 2);  // no -o
  EXPECT_EQ(run_cli("batch shape:cube -o /tmp/x --jobs 0").exit_code, 2);
  EXPECT_EQ(run_cli("batch /nonexistent/folder -o /tmp/x").exit_code, 2);
}

TEST(BatchRunner, ACrashAndATimeoutAreThatModelsRecordOnly) {
  const std::string dir = scratch_dir("batch-crash");
  BatchOptions o;
  o.out = dir + "/b";
  o.quiet = true;
  o.jobs = 2;
  o.timeout_s = 1;
  // The fake run crashes on "crash", hangs on "hang", and otherwise fails as bad input.
  o.program = fake_program(dir,
                           "case \"$2\" in shape:crash) kill -SEGV $$;; shape:hang) sleep 30;; esac\n"
                           "echo 'ropenet: error: x.obj: no faces' >&2; exit 3");
  o.paths = {"shape:crash", "shape:hang", "shape:fine"};
  const auto start = std::chrono::steady_clock::now();
  const std::vector<ModelRecord> records = run_batch(o);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 15);
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[0].status, "crashed");
  EXPECT_NE(records[0].message.find("Segmentation"), std::string::npos) << records[0].message;
  EXPECT_EQ(records[1].status, "timed out");
  EXPECT_EQ(records[2].status, "bad input");
  EXPECT_EQ(records[2].message, "x.obj: no faces");
  EXPECT_FALSE(has_leftover_temp_folder(o.out));
}

TEST(BatchRunner, AnInterruptStopsTheRunsAndKeepsOnlyWhatFinished) {
  const std::string dir = scratch_dir("batch-interrupt");
  BatchOptions o;
  o.out = dir + "/b";
  o.quiet = true;
  o.program = fake_program(dir, "case \"$2\" in shape:quick) exit 0;; esac\nsleep 30");
  o.paths = {"shape:quick", "shape:slow", "shape:never"};
  std::thread interrupter([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(800));
    kill(getpid(), SIGINT);
  });
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(run_batch(o), InterruptedError);
  interrupter.join();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 15);
  EXPECT_TRUE(fs::exists(o.out + "/logs/quick.record.json"));
  EXPECT_FALSE(fs::exists(o.out + "/logs/slow.record.json"));  // runs again on resume
  EXPECT_FALSE(fs::exists(o.out + "/logs/never.record.json"));
  EXPECT_EQ(count_lines(read_file(o.out + "/summary.csv")), 2);
}

}  // namespace
