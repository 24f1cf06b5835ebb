// Helpers shared by the test programs: where the shared meshes are, scratch folders, running
// the command-line program.
#pragma once

#include <string>

namespace ropenet::testing {

/// Path of a file in ../shared/meshes (relative to the project root).
std::string mesh_path(const std::string& name);
/// A fresh empty scratch folder under the build tree, unique per call.
std::string scratch_dir(const std::string& label);
/// Writes `bytes` to `path` (binary).
void write_file(const std::string& path, const std::string& bytes);
std::string read_file(const std::string& path);
/// Number of newline characters in `s`.
int count_lines(const std::string& s);

/// Result of running build/ropenet.
struct CliRun {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};
/// Runs build/ropenet with the given argument string (shell words, already quoted).
CliRun run_cli(const std::string& args);

}  // namespace ropenet::testing
