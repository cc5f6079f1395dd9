#include "reflection_classifier/labels.h"

namespace reflection_classifier {

const char* labelName(uint8_t label) {
  static const char* const kNames[kLabelCount] = {
      "VALID",  "NOISE",           "REFLECTIVE",  "AFFECTED",
      "MIRROR", "MIRROR_AFFECTED", "TRANSPARENT", "TRANSPARENT_AFFECTED"};
  return label < kLabelCount ? kNames[label] : "INVALID";
}

}  // namespace reflection_classifier
