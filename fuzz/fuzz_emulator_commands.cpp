// The emulator's command handling: every line of the input (LF-separated) as a command.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "reflection_classifier/emulator/emulator.h"

namespace em = reflection_classifier::emulator;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static em::ScipEmulator emulator(
      std::make_shared<const em::ScannerModel>(em::loadWorld(WORLDS_DIR "/drive_by.yaml"), 1),
      em::EmulatorOptions());
  const std::string text(reinterpret_cast<const char*>(data), size);
  size_t begin = 0;
  while (begin <= text.size()) {
    const size_t end = std::min(text.find('\n', begin), text.size());
    emulator.reply(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return 0;
}
