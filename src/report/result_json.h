// ropenet.json as a JSON value (private to the library: the public headers stay free of
// nlohmann), for the writers that build on it, such as the report page's data.
#pragma once

#include <nlohmann/json.hpp>

#include "ropenet/pipeline.h"

namespace ropenet {

/// The ropenet-1 document of a run (model units); result_to_json() is its text.
nlohmann::json result_json(const RunResult& result);

}  // namespace ropenet
