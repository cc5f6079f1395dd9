#include "reflection_classifier/io/scip_scan.h"

#include <cmath>

namespace reflection_classifier {
namespace scip {

void toEchoScan(const EchoRecord& record, const DeviceParameters& device,
                const DataRequest& request, EchoScan& out) {
  const double step = 2.0 * M_PI / device.resolution;
  out.angle_min = device.stepAngle(request.start) + 0.5 * (request.cluster - 1) * step;
  out.angle_increment = request.cluster * step;
  out.range_min = device.min_range_mm / 1000.0;
  out.range_max = device.max_range_mm / 1000.0;
  out.offsets = record.offsets;
  out.ranges.resize(record.distance_mm.size());
  for (size_t k = 0; k < record.distance_mm.size(); ++k)
    out.ranges[k] = rangeOf(record.distance_mm[k], device);
  out.intensities.assign(record.intensity.begin(), record.intensity.end());
}

}  // namespace scip
}  // namespace reflection_classifier
