// The intensity noise a history shows, against the noise put into synthetic scans of a wall.
#include "reflection_classifier/intensity_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reflection_classifier/labels.h"

namespace rc = reflection_classifier;

namespace {

// A scan of a wall 3 m ahead, intensities 2000 times (1 + noise N(0, 1)); every `edge`-th beam
// jumps 1 m farther (a depth edge between two of them) when edge > 0.
std::shared_ptr<const rc::StoredScan> wallScan(double noise, std::mt19937& rng, int edge,
                                               uint8_t label = rc::kValid) {
  rc::EchoScan scan;
  scan.angle_min = -0.5;
  scan.angle_increment = 0.00436;
  const size_t beams = 240;
  std::normal_distribution<double> gauss(0.0, 1.0);
  scan.offsets.push_back(0);
  for (size_t b = 0; b < beams; ++b) {
    const double a = scan.angle(b);
    const bool far = edge > 0 && (b / edge) % 2 == 1;
    scan.ranges.push_back(static_cast<float>(3.0 / std::cos(a) + (far ? 1.0 : 0.0)));
    scan.intensities.push_back(static_cast<float>(2000.0 * (1.0 + noise * gauss(rng))));
    scan.offsets.push_back(static_cast<uint32_t>(scan.ranges.size()));
  }
  return rc::StoredScan::fromScan(scan, std::vector<uint8_t>(scan.returns(), label), {}, 0);
}

double measured(double noise, int edge, uint8_t label = rc::kValid) {
  std::mt19937 rng(3);
  std::vector<std::shared_ptr<const rc::StoredScan>> scans;
  std::vector<std::vector<uint8_t>> labels;
  for (int i = 0; i < 20; ++i) {
    scans.push_back(wallScan(noise, rng, edge, label));
    labels.push_back(scans.back()->labels());
  }
  return rc::intensityNoise(scans, labels);
}

}  // namespace

TEST(IntensityNoise, TheNoiseOfNeighbouringBeamsOnAWall) {
  for (double noise : {0.02, 0.05, 0.12})
    EXPECT_NEAR(measured(noise, 0), noise, 0.1 * noise + 0.002) << noise;
}

TEST(IntensityNoise, DepthEdgesAndOtherLabelsDoNotCount) {
  // Every 8th pair crosses an edge 1 m deep; those pairs are not on one surface.
  EXPECT_NEAR(measured(0.05, 8), 0.05, 0.007);
  EXPECT_EQ(measured(0.05, 0, rc::kNoise), 0.0);
}

TEST(IntensityNoise, TooFewPairsSayNothing) {
  std::mt19937 rng(1);
  const auto scan = wallScan(0.05, rng, 0);
  // 239 pairs in one scan; none when only every third beam is VALID.
  std::vector<uint8_t> labels(scan->returns(), rc::kNoise);
  for (size_t k = 0; k < labels.size(); k += 3) labels[k] = rc::kValid;
  EXPECT_EQ(rc::intensityNoise({scan}, {labels}), 0.0);
  EXPECT_GT(rc::intensityNoise({scan}, {scan->labels()}), 0.0);
}
