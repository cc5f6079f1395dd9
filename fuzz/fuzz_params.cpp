// The --params reader: any text is options or errors; the accepted options pass validate().
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "reflection_classifier/io/params_file.h"
#include "reflection_classifier/parameters.h"

namespace rc = reflection_classifier;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  // The first byte picks the file's name: one of the components' (top-level keys set it) or
  // another (sections only).
  static const char* const kSources[] = {"fuzz.yaml", "prefilter.yaml", "postfilter.yaml",
                                         "tsd_mapper.yaml"};
  rc::ChainOptions options;
  std::vector<std::string> errors;
  if (!rc::parseChainParams(std::string(reinterpret_cast<const char*>(data) + 1, size - 1),
                            kSources[data[0] % 4], options, errors))
    return 0;
  // What the reader accepts, the components must accept too.
  std::string error;
  if (!rc::validate(options.prefilter, error) ||
      !rc::validate(options.classifier.postfilter, error) ||
      !rc::validate(options.classifier.history, error) || !rc::validate(options.mapper, error))
    std::abort();
  return 0;
}
