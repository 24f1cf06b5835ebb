// libFuzzer target for one mesh reader (DESIGN §7): any bytes either parse into a polygon soup
// whose every index is in range, or are refused with an InputError; nothing else may happen
// (no crash, no sanitizer report, no other exception, no hang). Built by bench/fuzz.sh with
// ROPENET_FUZZ_FORMAT set to kObj, kOff, kPly, kStl or kUnknown (content detection).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cmath>
#include <string>

#include "ropenet/core/errors.h"
#include "ropenet/intake/read_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const ropenet::RawMesh m = ropenet::parse_mesh(bytes, "fuzz", ropenet::MeshFormat::ROPENET_FUZZ_FORMAT);
    const long n = static_cast<long>(m.points.size());
    for (const auto& p : m.points)
      if (!p.allFinite()) std::abort();  // the readers refuse non-finite coordinates
    for (const auto& polygon : m.polygons) {
      if (polygon.size() < 3) std::abort();
      for (int i : polygon)
        if (i < 0 || i >= n) std::abort();
    }
  } catch (const ropenet::InputError&) {
    // A refusal with a message: what bad bytes must get.
  }
  return 0;
}
