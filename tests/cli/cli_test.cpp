// The command line: exit codes and one-line messages (DESIGN §5).
#include <gtest/gtest.h>

#include <cmath>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <thread>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "ropenet/intake/shapes.h"
#include "ropenet/report/result_io.h"
#include "support/test_support.h"

namespace fs = std::filesystem;
using ropenet::testing::count_lines;
using ropenet::testing::mesh_path;
using ropenet::testing::run_cli;
using ropenet::testing::scratch_dir;

namespace {

// One line per built-in object, named first (what `run shape:NAME` takes), the demo's marked.
TEST(Cli, ShapesListsTheBuiltInObjects) {
  const auto r = run_cli("shapes");
  EXPECT_EQ(r.exit_code, 0);
  const auto shapes = ropenet::list_shapes();
  std::istringstream lines(r.out);
  std::string line;
  size_t i = 0;
  int demos = 0;
  for (; std::getline(lines, line); ++i) {
    ASSERT_LT(i, shapes.size()) << line;
    EXPECT_EQ(line.substr(0, line.find(' ')), shapes[i].name);
    const bool demo = line.size() >= 7 && line.compare(line.size() - 7, 7, " (demo)") == 0;
    EXPECT_EQ(demo, shapes[i].name == ropenet::demo_shape_name()) << line;
    demos += demo;
  }
  EXPECT_EQ(i, shapes.size());
  EXPECT_EQ(demos, 1);
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run_cli("").exit_code, 2);
  EXPECT_EQ(run_cli("frobnicate").exit_code, 2);
  EXPECT_EQ(run_cli("run").exit_code, 2);  // mesh missing
  const auto bad_stage = run_cli("run shape:cube --stop-after nowhere");
  EXPECT_EQ(bad_stage.exit_code, 2);
  EXPECT_NE(bad_stage.err.find("unknown stage"), std::string::npos);
  EXPECT_EQ(run_cli("run shape:cube --up w").exit_code, 2);
  EXPECT_EQ(run_cli("run shape:cube --target-faces 5 --stop-after intake").exit_code, 2);
  EXPECT_EQ(run_cli("--help").exit_code, 0);
}

TEST(Cli, BadInputExitsThreeWithOneLineNamingFileAndLine) {
  const std::string out = scratch_dir("cli") + "/r";
  const auto r = run_cli("run '" + mesh_path("bad/notenoughindices.obj") + "' -q -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("notenoughindices.obj:9:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  const auto missing = run_cli("run /nonexistent/mesh.obj -q");
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_NE(missing.err.find("/nonexistent/mesh.obj"), std::string::npos);
  EXPECT_EQ(run_cli("run shape:teacup -q").exit_code, 3);
}

TEST(Cli, StopAfterIntakeWritesAResult) {
  const std::string out = scratch_dir("cli") + "/cube";
  const auto r = run_cli("run shape:cube --stop-after intake --target-faces 3000 -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out + "/ropenet.json"));
  EXPECT_TRUE(fs::exists(out + "/surface.obj"));
  EXPECT_FALSE(fs::exists(out + "/net.obj"));  // no net yet
  EXPECT_TRUE(r.out.empty()) << r.out;         // results go to files,
  EXPECT_FALSE(r.err.empty());                  // progress to stderr
  EXPECT_TRUE(ropenet::load_result_folder(out).graph.nodes.empty());
  const auto v = run_cli("validate '" + out + "'");
  EXPECT_EQ(v.exit_code, 0) << v.out;
}

TEST(Cli, StopAfterLoopsWritesClosedKeyLoopsInModelUnits) {
  const std::string out = scratch_dir("cli") + "/torus";
  const auto r = run_cli("run shape:torus --stop-after loops --target-faces 4000 -q -o '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(ropenet::testing::read_file(out + "/ropenet.json"));
  ASSERT_TRUE(j.contains("key_loops"));
  ASSERT_GE(j["key_loops"].size(), 2u);
  for (const auto& loop : j["key_loops"]) {
    EXPECT_EQ(loop["source"], "fallback");  // a torus gives the segmentation nothing
    EXPECT_EQ(loop["polyline"].front(), loop["polyline"].back());
    EXPECT_GT(loop["length_unit"].get<double>(), 0.005);
    // Model units: the torus spans 1 m, centred on the z axis, so no point is beyond 0.5 m.
    for (const auto& p : loop["polyline"]) EXPECT_LT(std::hypot(p[0].get<double>(), p[1].get<double>()), 0.51);
  }
  EXPECT_EQ(j["completed_stages"].size(), 2u);
  EXPECT_EQ(j["key_loops_summary"]["fallback"], j["key_loops"].size());
}

TEST(Cli, RefusesToOverwriteAFolderItDidNotWrite) {
  const std::string dir = scratch_dir("cli");
  ropenet::testing::write_file(dir + "/precious.txt", "keep me");
  const auto r = run_cli("run shape:cube --stop-after intake --target-faces 3000 -q -o '" + dir + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("precious.txt"), std::string::npos) << r.err;
  EXPECT_EQ(ropenet::testing::read_file(dir + "/precious.txt"), "keep me");
}

TEST(Cli, ValidateReportsMissingOrBrokenFolders) {
  EXPECT_EQ(run_cli("validate /nonexistent/folder").exit_code, 3);
}

// docs/cli.md: every line an object with its "event"; each stage begun is ended, in order.
TEST(Cli, JsonLogIsOneJsonObjectPerLine) {
  const std::string out = scratch_dir("cli") + "/s";
  const auto r = run_cli("run shape:sphere --stop-after intake --target-faces 2000 --json-log -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 0);
  std::istringstream lines(r.err);
  std::string line, open;
  std::vector<std::string> ended;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);  // throws, failing the test, if not JSON
    ASSERT_TRUE(j.is_object()) << line;
    ASSERT_TRUE(j.contains("event")) << line;
    if (j["event"] == "stage_begin") {
      EXPECT_TRUE(open.empty()) << line;
      open = j["stage"];
    } else if (j["event"] == "stage_end") {
      EXPECT_EQ(j["stage"], open) << line;
      EXPECT_GE(j["seconds"].get<double>(), 0) << line;
      ended.push_back(open);
      open.clear();
    }
  }
  EXPECT_TRUE(open.empty());
  EXPECT_EQ(ended, std::vector<std::string>{"intake"});  // --stop-after intake
}

TEST(Cli, AnInputOverTheFaceLimitIsRefusedBeforeAnyWork) {
  const std::string out = scratch_dir("cli") + "/big";
  const auto r = run_cli("run shape:cube --max-input-faces 100 -q -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("over the limit of 100 (--max-input-faces)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// SIGINT in the middle of a run: the process ends and leaves no folder, whole or partial.
TEST(Cli, AnInterruptedRunLeavesNothingBehind) {
  const std::string dir = scratch_dir("cli");
  const std::string out = dir + "/sphere";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    signal(SIGINT, SIG_DFL);
    const int devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, 2);
    execl(ROPENET_BINARY, ROPENET_BINARY, "run", "shape:sphere", "-q", "-o", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before the interrupt; exit " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_TRUE(fs::is_empty(dir)) << fs::directory_iterator(dir)->path();
}

}  // namespace
