// One picture of the sensor statistics of one or two recordings side by side: return share
// against incidence and range, range noise, intensity against range and incidence, echoes per
// beam with the mixed-pixel shares. ROS-free (OpenCV).
#pragma once

#include <string>

#include "reflection_classifier/evaluation/sensor_statistics.h"

namespace reflection_classifier {
namespace evaluation {

// A PNG of 2 x 3 panels, `first` in blue and `second` (may be null) in orange. False when the
// file cannot be written.
bool writeStatisticsPlot(const SensorStatistics& first, const std::string& first_name,
                         const SensorStatistics* second, const std::string& second_name,
                         const std::string& path);

}  // namespace evaluation
}  // namespace reflection_classifier
