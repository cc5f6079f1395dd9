// The world parser: any text is a world or a WorldError, nothing else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "reflection_classifier/emulator/world.h"

namespace em = reflection_classifier::emulator;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    em::parseWorld(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const em::WorldError&) {
  }
  return 0;
}
