#include "reflection_classifier/scip/codec.h"

#include <algorithm>

namespace reflection_classifier {
namespace scip {

void encodeTo(uint32_t value, int width, std::string& out) {
  const uint32_t max_value = (1u << (6 * width)) - 1u;
  value = std::min(value, max_value);
  for (int shift = 6 * (width - 1); shift >= 0; shift -= 6) {
    out.push_back(static_cast<char>(((value >> shift) & 0x3F) + 0x30));
  }
}

std::string encode(uint32_t value, int width) {
  std::string out;
  out.reserve(width);
  encodeTo(value, width, out);
  return out;
}

bool decode(const char* text, int width, uint32_t& value) {
  uint32_t result = 0;
  for (int i = 0; i < width; ++i) {
    const uint32_t c = static_cast<unsigned char>(text[i]) - 0x30u;
    if (c > 0x3F) return false;
    result = (result << 6) | c;
  }
  value = result;
  return true;
}

char checksum(std::string_view bytes) {
  unsigned sum = 0;
  for (char c : bytes) sum += static_cast<unsigned char>(c);
  return static_cast<char>((sum & 0x3F) + 0x30);
}

std::string withChecksum(std::string_view bytes) {
  std::string out(bytes);
  out.push_back(checksum(bytes));
  return out;
}

void appendDataBlocks(std::string_view payload, std::string& out) {
  for (size_t pos = 0; pos < payload.size(); pos += kDataBlockSize) {
    const std::string_view block = payload.substr(pos, kDataBlockSize);
    out.append(block);
    out.push_back(checksum(block));
    out.push_back('\n');
  }
}

}  // namespace scip
}  // namespace reflection_classifier
