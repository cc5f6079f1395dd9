// Topic and service names of every nodelet (docs/DESIGN.md section 4), relative and remappable.
#pragma once

namespace reflection_classifier {
namespace topics {

constexpr const char* kEchoes = "echoes";
constexpr const char* kFirst = "first";
constexpr const char* kLast = "last";
constexpr const char* kMostIntense = "most_intense";
constexpr const char* kSingleScan = "scan";  // UrgDriver with publish_multiecho false

constexpr const char* kPreFilterClassified = "prefilter/classified";
constexpr const char* kPreFilterScan = "prefilter/scan";
constexpr const char* kPreFilterCloud = "prefilter/cloud";
constexpr const char* kPreFilterMarkers = "prefilter/markers";
constexpr const char* kPostFilterSurfaces = "postfilter/surfaces";
// Per beam the nearest real obstacle, known glass and mirrors included (navigation_scan.h).
constexpr const char* kPostFilterScan = "postfilter/scan";

constexpr const char* kTruthPose = "ground_truth/pose";
constexpr const char* kTruthClassified = "ground_truth/classified";
constexpr const char* kTruthWorld = "ground_truth/world";

}  // namespace topics
}  // namespace reflection_classifier
