#include <gtest/gtest.h>
#include "support/test_support.h"

#include "ropenet/core/frame.h"
#include "ropenet/intake/shapes.h"

#include <sys/wait.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace fs = std::filesystem;

namespace ropenet::testing {

TriMesh unit_sphere() {
  const TriMesh sphere = make_shape("sphere");
  return to_unit_frame(sphere, frame_of_box(bounding_box(sphere)));
}

std::string mesh_path(const std::string& name) { return std::string(ROPENET_MESH_DIR) + "/" + name; }

std::string scratch_dir(const std::string& label) {
  static std::atomic<int> counter{0};
  const fs::path dir = fs::path(ROPENET_TEST_TMP) /
                       (label + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

CliRun run_cli(const std::string& args) {
  const std::string dir = scratch_dir("cli-capture");
  const std::string out = dir + "/out.txt", err = dir + "/err.txt";
  const std::string cmd = std::string("'") + ROPENET_BINARY + "' " + args + " >'" + out +
                          "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = read_file(out);
  run.err = read_file(err);
  fs::remove_all(dir);
  return run;
}

void expect_valid_but_for_one_tension(const ValidationReport& report, bool holds) {
  using Status = ValidationCheck::Status;
  for (const ValidationCheck& c : report.checks) {
    if (c.name == "one_tension") EXPECT_EQ(c.status == Status::kPass, holds) << c.detail;
    else EXPECT_NE(c.status, Status::kFail) << c.name << ": " << c.detail;
  }
}

}  // namespace ropenet::testing
