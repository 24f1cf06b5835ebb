#include "corpus/corpus.h"

#include <filesystem>

#include "ropenet/batch/batch.h"
#include "ropenet/intake/shapes.h"

namespace ropenet::corpus {

std::vector<std::string> batch_inputs() {
  std::vector<std::string> inputs = {ROPENET_MESH_DIR};
  for (const ShapeInfo& s : list_shapes()) inputs.push_back("shape:" + s.name);
  return inputs;
}

const std::vector<Model>& models() {
  static const std::vector<Model> list = [] {
    std::vector<Model> out;
    if (!std::filesystem::is_directory(ROPENET_MESH_DIR)) return out;
    for (const BatchModel& m : batch_models(batch_inputs())) out.push_back({m.name, m.input});
    return out;
  }();
  return list;
}

std::vector<std::string> run_options() { return {"--mass-kg", "100", "--threads", "1"}; }

std::string batch_dir() { return std::string(ROPENET_CORPUS_DIR) + "/batch"; }
std::string result_dir(const Model& m) { return batch_dir() + "/" + m.name; }
std::string record_path(const Model& m) { return batch_dir() + "/logs/" + m.name + ".record.json"; }
std::string repeat_dir() { return std::string(ROPENET_CORPUS_DIR) + "/repeat/" + kRepeatedShape; }
std::string repeat_exit_path() { return std::string(ROPENET_CORPUS_DIR) + "/repeat/exit_code"; }

}  // namespace ropenet::corpus
