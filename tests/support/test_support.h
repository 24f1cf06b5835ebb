// Helpers shared by the test programs: where the shared meshes are, scratch folders, running
// the command-line program.
#pragma once

#include <string>

#include "ropenet/core/mesh.h"
#include "ropenet/report/validate.h"

namespace ropenet::testing {

/// Path of a file in ../shared/meshes (relative to the project root).
std::string mesh_path(const std::string& name);
/// A fresh empty scratch folder under the build tree, unique per call.
std::string scratch_dir(const std::string& label);
/// Writes `bytes` to `path` (binary).
void write_file(const std::string& path, const std::string& bytes);
std::string read_file(const std::string& path);
/// The built-in sphere in the unit frame (radius 0.5 about the origin).
TriMesh unit_sphere();
/// Number of newline characters in `s`.
int count_lines(const std::string& s);

/// Every check of `report` passes (or is skipped) but the one-tension rule, which passes
/// exactly when the run said its net holds at one tension (`holds`).
void expect_valid_but_for_one_tension(const ValidationReport& report, bool holds);

/// Result of running build/ropenet.
struct CliRun {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};
/// Runs build/ropenet with the given argument string (shell words, already quoted).
CliRun run_cli(const std::string& args);

}  // namespace ropenet::testing
