// ropenet-1 files: what is written, that it reads back, and that the folder appears whole or
// not at all and never replaces something the user made.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "report/great_circles.h"
#include "ropenet/core/errors.h"
#include "ropenet/report/result_io.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace ropenet {
namespace {

TEST(ResultIo, JsonHasTheFormatFields) {
  const RunResult r = testing::great_circle_result();
  const auto j = nlohmann::json::parse(result_to_json(r));
  for (const char* key : {"format", "tool", "input", "up", "units", "normalization", "surface",
                          "nodes", "edges", "rotation", "circuit", "metrics", "attempts", "timings_s"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["format"], "ropenet-1");
  EXPECT_EQ(j["nodes"].size(), 2u);
  EXPECT_EQ(j["edges"][0]["kind"], "key_loop");
  EXPECT_EQ(j["rotation"][0].size(), 4u);
  EXPECT_EQ(j["metrics"]["node_count"], 2);
  EXPECT_TRUE(j["metrics"]["tightness"].is_null());  // not measured: null, never made up
  // Model units: the unit-frame north pole (0,0,0.5) is at z = 1 on the shape (0 ≤ z ≤ 1).
  EXPECT_NEAR(j["nodes"][0]["position"][2].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["edges"][0]["length"].get<double>(), M_PI * 0.5, 1e-3);
}

TEST(ResultIo, WrittenFolderReadsBack) {
  const RunResult r = testing::great_circle_result();
  const std::string dir = testing::scratch_dir("io") + "/result";
  write_result_folder(r, dir);
  for (const char* f : {"ropenet.json", "surface.obj", "net.obj"}) EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  const LoadedResult back = load_result_folder(dir);
  EXPECT_EQ(back.graph.num_nodes(), 2);
  EXPECT_EQ(back.graph.num_edges(), 4);
  EXPECT_EQ(back.graph.circuit.size(), 4u);
  EXPECT_EQ(back.surface.num_faces(), r.intake.surface.num_faces());
  const Vec3 model = r.intake.frame.to_model(r.net->nodes[1]);
  EXPECT_TRUE(back.graph.nodes[1].isApprox(model, 1e-12));
  EXPECT_TRUE(back.completed_stage("tighten"));
  // Nothing but the result itself next to it: no temporary folder left behind.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(fs::path(dir).parent_path())) (void)e, ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(ResultIo, ReplacesAnOlderResultButNotTheUsersFiles) {
  const RunResult r = testing::great_circle_result();
  const std::string dir = testing::scratch_dir("io") + "/result";
  write_result_folder(r, dir);
  write_result_folder(r, dir);  // our own files: replaced
  EXPECT_TRUE(fs::exists(dir + "/ropenet.json"));
  testing::write_file(dir + "/my-notes.txt", "mine");
  EXPECT_THROW(write_result_folder(r, dir), OutputError);
  EXPECT_EQ(testing::read_file(dir + "/my-notes.txt"), "mine");
  const std::string file = testing::scratch_dir("io") + "/a-file";
  testing::write_file(file, "x");
  EXPECT_THROW(write_result_folder(r, file), OutputError);
  EXPECT_EQ(testing::read_file(file), "x");
}

TEST(ResultIo, BrokenFilesAreInputErrors) {
  const std::string dir = testing::scratch_dir("io");
  EXPECT_THROW(load_result_folder(dir), InputError);  // no ropenet.json
  testing::write_file(dir + "/ropenet.json", "{ not json");
  EXPECT_THROW(load_result_folder(dir), InputError);
  testing::write_file(dir + "/ropenet.json", R"({"format": "other-9"})");
  EXPECT_THROW(load_result_folder(dir), InputError);
}

}  // namespace
}  // namespace ropenet
