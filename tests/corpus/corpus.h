// The corpus tier (DESIGN §7): every shared model (the mesh files directly in ../shared/meshes)
// and every built-in object, each run once by the fixture (fixture/run_corpus.cpp: one
// `ropenet batch`) into build/test-corpus/; the corpus tests read what it wrote and never run
// the pipeline themselves. This file names the models and where their results are, for both.
#pragma once

#include <string>
#include <vector>

namespace ropenet::corpus {

struct Model {
  std::string name;   ///< the batch's result folder name (file stem, or shape name; -2 … if taken)
  std::string input;  ///< what `ropenet run` was given: a mesh path or shape:NAME
  bool shape() const { return input.rfind("shape:", 0) == 0; }
};

/// What the batch is given: the shared meshes' folder, then shape:NAME for every built-in object.
std::vector<std::string> batch_inputs();
/// The models of the batch, in its order (empty if the shared meshes are missing).
const std::vector<Model>& models();

/// The options every corpus run gets (after the inputs): the hoist verdicts at one mass, as
/// bench/corpus.sh; one thread per run (the runs share the cores).
std::vector<std::string> run_options();

/// The model run a second time with another thread count, for the determinism test.
inline constexpr const char* kRepeatedShape = "capsule";

std::string batch_dir();   ///< build/test-corpus/batch
std::string result_dir(const Model& m);  ///< batch_dir()/NAME
std::string record_path(const Model& m);  ///< batch_dir()/logs/NAME.record.json
std::string repeat_dir();  ///< build/test-corpus/repeat/NAME of the repeated shape
std::string repeat_exit_path();  ///< its exit code, one line

}  // namespace ropenet::corpus
