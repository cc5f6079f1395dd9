// postfilter/history: the post-filter's stored scans and a run's labels as one flat message.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "reflection_classifier/ClassifiedHistory.h"
#include "reflection_classifier/geometry.h"
#include "reflection_classifier/history.h"
#include "reflection_classifier/scan.h"

namespace reflection_classifier {

// The scans with their current labels (StoredScan::label, a run's once it has covered the
// scan). Ranges and labels, no intensities: what the map and an evaluation need, at 4 bytes a
// return.
ClassifiedHistory toHistoryMsg(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                               const std_msgs::Header& header, const std::string& sensor_frame);

// One scan of a history message, unpacked.
struct HistoryEntry {
  int64_t stamp_ns = 0;
  Pose2D sensor_pose;
  EchoScan scan;  // no intensities
  std::vector<uint8_t> labels;
};

// Why the message's arrays do not fit together ("" when they do): offsets that are not
// scans + 1 rising entries ending at the array sizes, per-scan arrays of other lengths, or a
// scan whose echoes do not add up to its returns.
std::string historyMsgError(const ClassifiedHistory& msg);
size_t historyScans(const ClassifiedHistory& msg);
// Scan i of a message historyMsgError() accepted.
HistoryEntry historyEntry(const ClassifiedHistory& msg, size_t i);

}  // namespace reflection_classifier
