// The sensor statistics of one or two recordings as rows (for CSV files) and as a text table
// (for tools and test logs). ROS-free.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "reflection_classifier/evaluation/sensor_statistics.h"

namespace reflection_classifier {
namespace evaluation {

// Bins with fewer samples than this are left out of tables and plots: their values are chance.
constexpr size_t kMinReportedSamples = 20;

struct StatisticRow {
  std::string statistic;  // e.g. "return_share_by_incidence_deg"
  std::string bin;        // "60-65", "all", "2"
  double value;           // NaN without samples
  size_t count;           // samples behind the value
};
// Every statistic as rows, bins without samples included so that two files line up.
std::vector<StatisticRow> statisticRows(const SensorStatistics& statistics);
// The rows as CSV with the header statistic,bin,value,count; false when it cannot be written.
bool writeStatisticsCsv(const SensorStatistics& statistics, const std::string& path);

// Return share and median intensity per incidence bin, noise and median intensity per range
// bin, mixed-pixel share and echoes per beam, `second` (may be null) in a column beside.
std::string statisticsTable(const SensorStatistics& first, const SensorStatistics* second);

}  // namespace evaluation
}  // namespace reflection_classifier
