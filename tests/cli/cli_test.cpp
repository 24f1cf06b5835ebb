// The command line: exit codes and one-line messages (DESIGN §5).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/test_support.h"

namespace fs = std::filesystem;
using ropenet::testing::count_lines;
using ropenet::testing::mesh_path;
using ropenet::testing::run_cli;
using ropenet::testing::scratch_dir;

namespace {

TEST(Cli, ShapesListsTheBuiltInObjects) {
  const auto r = run_cli("shapes");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s : {"sphere", "cube", "torus", "capsule", "dumbbell", "mug", "table"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  EXPECT_NE(r.out.find("(demo)"), std::string::npos);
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
  EXPECT_NE(r.err.find("intake"), std::string::npos);  // progress on stderr
  const auto v = run_cli("validate '" + out + "'");
  EXPECT_EQ(v.exit_code, 0) << v.out;
  EXPECT_NE(v.out.find("SKIP  net"), std::string::npos) << v.out;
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

TEST(Cli, AFullRunWritesTheNetThePlanAndTheGuideAndValidates) {
  // The sphere's net tightens and, at 100 kg, hoists: the run goes through assembly.
  const std::string out = scratch_dir("cli") + "/sphere";
  const auto r = run_cli("run shape:sphere --mass-kg 100 -q -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* file : {"ropenet.json", "surface.obj", "net.obj", "assembly.md"})
    EXPECT_TRUE(fs::exists(fs::path(out) / file)) << file;
  const std::string guide = ropenet::testing::read_file(out + "/assembly.md");
  EXPECT_NE(guide.find("Start at **knot"), std::string::npos);
  EXPECT_NE(guide.find("Turn **"), std::string::npos);
  const auto v = run_cli("validate '" + out + "'");
  EXPECT_EQ(v.exit_code, 0) << v.out;
  EXPECT_NE(v.out.find("PASS  circuit"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("PASS  hoist"), std::string::npos) << v.out;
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

TEST(Cli, JsonLogIsOneJsonObjectPerLine) {
  const std::string out = scratch_dir("cli") + "/s";
  const auto r = run_cli("run shape:sphere --stop-after intake --target-faces 2000 --json-log -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.err.find("{\"event\":\"stage_begin\",\"stage\":\"intake\"}"), std::string::npos) << r.err;
}

}  // namespace
