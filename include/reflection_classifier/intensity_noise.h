// The sensor's intensity noise, measured from a history: how much the intensities of
// neighbouring beams on one continuous surface differ. ROS-free.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "reflection_classifier/history.h"

namespace reflection_classifier {

// The relative intensity noise (the RMS of ln I about its true value) from neighbouring beams
// that each have one VALID return under `labels`, intensities above 0 and ranges within
// 0.05 m of each other: such two see one surface from nearly one angle and range, so their
// difference of ln I is the noise of two readings. The median absolute difference over at most
// `max_scans` evenly spread scans, divided by that of two unit Gaussians (0.954); robust to the
// pairs across a change of material. 0 with fewer than 100 pairs.
double intensityNoise(const std::vector<std::shared_ptr<const StoredScan>>& scans,
                      const std::vector<std::vector<uint8_t>>& labels, size_t max_scans = 200);

}  // namespace reflection_classifier
