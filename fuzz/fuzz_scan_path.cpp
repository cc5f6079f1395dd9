// The core's scan path on arbitrary scans: the conversion from MultiEchoLaserScan, the
// pre-filter, the history, the pass-by runs, the mapper (every other input) and a final run.
#include <cstddef>
#include <cstdint>

#include "reflection_classifier/chain.h"
#include "reflection_classifier/ros/conversions.h"
#include "scan_bytes.h"

namespace rc = reflection_classifier;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const bool mapping = data[0] & 1;
  const std::vector<rc::fuzzing::FuzzScan> scans = rc::fuzzing::decodeScans(data + 1, size - 1);
  rc::ReflectionChain chain(rc::ChainOptions(), mapping);
  int64_t stamp_ns = 0;
  for (const rc::fuzzing::FuzzScan& s : scans) {
    rc::EchoScan scan;
    std::string error;
    if (!rc::fromMultiEchoScan(s.scan, scan, error)) continue;
    chain.process(scan, stamp_ns += 25000000, s.pose, s.odometry);
  }
  chain.finish();
  return 0;
}
