// libFuzzer on the scene reader: any bytes as a scene file. A scene is either built or refused
// with dem::InputError; anything else (another exception, a crash, a sanitizer's report, memory
// past libFuzzer's limit) is a defect. docs/using-libdem.md, "Fuzzing the scene reader".
#include <cstddef>
#include <cstdint>
#include <utility>

#include <nlohmann/json.hpp>

#include "dem/core/error.h"
#include "dem/io/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::json scene = nlohmann::json::parse(data, data + size, nullptr, false);
  if (scene.is_discarded()) return 0;  // not JSON: read_json_file's message, not the scene's
  try {
    // report: the stability check runs in full, as for `dem check`, without refusing.
    dem::io::build_scene(std::move(scene), dem::io::StabilityPolicy::report);
  } catch (const dem::InputError&) {
  }
  return 0;
}
