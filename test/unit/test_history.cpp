// Stored scans and the history: a scan comes back as it went in, beams found through the block
// index, both labels in one byte, unstorable scans named; the history's count, budget and
// keyframes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "emulated_history.h"
#include "reflection_classifier/history.h"
#include "reflection_classifier/labels.h"

namespace rc = reflection_classifier;
using rc::testing::EmulatedHistory;
using rc::testing::recordHistory;

namespace {

// 40 beams with 0 to 3 returns each (beam b has b % 4), ranges 1 m + 1 cm per return.
rc::EchoScan scanOfVaryingEchoes() {
  rc::EchoScan scan;
  scan.angle_min = -1.0;
  scan.angle_increment = 0.05;
  scan.offsets.push_back(0);
  for (int b = 0; b < 40; ++b) {
    for (int e = 0; e < b % 4; ++e) {
      scan.ranges.push_back(1.0f + 0.01f * static_cast<float>(scan.ranges.size()));
      scan.intensities.push_back(100.0f * static_cast<float>(e + 1));
    }
    scan.offsets.push_back(static_cast<uint32_t>(scan.ranges.size()));
  }
  return scan;
}

}  // namespace

TEST(StoredScan, ComesBackAsItWentIn) {
  rc::EchoScan scan = scanOfVaryingEchoes();
  scan.ranges[3] = std::numeric_limits<float>::infinity();
  scan.ranges[4] = std::numeric_limits<float>::quiet_NaN();
  std::vector<uint8_t> labels(scan.returns());
  for (size_t k = 0; k < labels.size(); ++k) labels[k] = static_cast<uint8_t>(k % rc::kLabelCount);
  const auto stored = rc::StoredScan::fromScan(scan, labels, {1, 2, 0.5}, 7);
  ASSERT_TRUE(stored);
  const rc::EchoScan back = stored->toEchoScan();
  EXPECT_EQ(back.offsets, scan.offsets);
  for (size_t b = 0; b < scan.beams(); ++b) EXPECT_EQ(stored->firstReturn(b), scan.offsets[b]);
  for (size_t k = 0; k < scan.returns(); ++k) {
    if (k == 3) {
      EXPECT_TRUE(std::isinf(back.ranges[k]));
    } else if (k == 4) {
      EXPECT_TRUE(std::isnan(back.ranges[k]));
    } else {
      EXPECT_NEAR(back.ranges[k], scan.ranges[k], 0.0005);
    }
    EXPECT_EQ(back.intensities[k], scan.intensities[k]);
  }
  EXPECT_EQ(stored->prefilterLabels(), labels);
  EXPECT_EQ(stored->labels(), labels);
}

TEST(StoredScan, EchoCountsUpToFifteenOnAnOddNumberOfBeams) {
  // Two beams share a byte: the last beam of an odd count has a byte of its own.
  const std::vector<uint32_t> counts = {15, 0, 7, 1, 15};
  rc::EchoScan scan;
  scan.angle_increment = 0.01;
  scan.offsets.push_back(0);
  for (uint32_t count : counts) {
    scan.ranges.insert(scan.ranges.end(), count, 2.0f);
    scan.offsets.push_back(static_cast<uint32_t>(scan.ranges.size()));
  }
  const auto stored =
      rc::StoredScan::fromScan(scan, std::vector<uint8_t>(scan.returns(), rc::kValid), {}, 0);
  ASSERT_TRUE(stored);
  ASSERT_EQ(stored->beams(), counts.size());
  EXPECT_EQ(stored->echo_nibbles.size(), 3u);
  for (size_t b = 0; b < counts.size(); ++b) {
    EXPECT_EQ(stored->echoes(b), counts[b]) << "beam " << b;
    EXPECT_EQ(stored->firstReturn(b), scan.offsets[b]) << "beam " << b;
  }
  EXPECT_EQ(stored->toEchoScan().offsets, scan.offsets);
}

TEST(StoredScan, CurrentLabelsChangeWithoutThePrefiltersOnes) {
  const rc::EchoScan scan = scanOfVaryingEchoes();
  const std::vector<uint8_t> prefilter(scan.returns(), rc::kReflective);
  const auto stored = rc::StoredScan::fromScan(scan, prefilter, {}, 0);
  ASSERT_TRUE(stored);
  std::vector<uint8_t> current(scan.returns(), rc::kTransparentAffected);
  current[0] = 200;  // no label: ignored
  stored->setLabels(current);
  EXPECT_EQ(stored->prefilterLabels(), prefilter);
  EXPECT_EQ(stored->label(0), rc::kReflective);
  EXPECT_EQ(stored->label(1), rc::kTransparentAffected);
}

TEST(StoredScan, UnstorableScansAreNamed) {
  rc::EchoScan scan = scanOfVaryingEchoes();
  EXPECT_EQ(rc::StoredScan::unstorable(scan, std::vector<uint8_t>(scan.returns(), 0)), "");
  EXPECT_EQ(rc::StoredScan::unstorable(scan, {0, 0}), "2 labels for 60 returns");
  std::vector<uint8_t> bad(scan.returns(), rc::kValid);
  bad[5] = rc::kLabelCount;
  EXPECT_EQ(rc::StoredScan::unstorable(scan, bad), "label 8 is no label");
  EXPECT_EQ(rc::StoredScan::fromScan(scan, bad, {}, 0), nullptr);

  rc::EchoScan crowded;
  crowded.offsets = {0, 16};
  crowded.ranges.assign(16, 1.0f);
  EXPECT_EQ(rc::StoredScan::unstorable(crowded, std::vector<uint8_t>(16, 0)),
            "beam 0 has 16 returns (at most 15)");
  rc::EchoScan huge;
  huge.offsets = {0};
  for (int b = 0; b < 70000; ++b) huge.offsets.push_back(b + 1);
  huge.ranges.assign(70000, 1.0f);
  EXPECT_EQ(rc::StoredScan::unstorable(huge, std::vector<uint8_t>(70000, 0)),
            "70000 returns (at most 65535 can be stored)");
  rc::EchoScan wide;  // beams without returns
  wide.offsets.assign(70001, 0);
  EXPECT_EQ(rc::StoredScan::unstorable(wide, {}), "70000 beams (at most 65535 can be stored)");
}

TEST(ScanHistory, StaysWithinItsMemoryBudget) {
  rc::HistoryOptions options;
  options.memory_budget_mb = 2.0;
  options.keyframe_distance = 0.0;
  options.keyframe_angle = 0.0;
  const EmulatedHistory h = recordHistory(
      rc::emulator::loadWorld(std::string(WORLDS_DIR) + "/museum.yaml"), 2000, 1, options);
  rc::ScanHistory history(options);
  for (const auto& scan : h.scans) {
    history.add(std::make_shared<rc::StoredScan>(*scan));
    EXPECT_LE(history.bytes(), 2u << 20);
  }
  std::printf("history: %zu scans in %zu bytes (%.0f bytes per scan), %lu evicted\n",
              history.size(), history.bytes(),
              static_cast<double>(history.bytes()) / history.size(),
              static_cast<unsigned long>(history.evicted()));
  EXPECT_GT(history.evicted(), 0u);
  // A museum scan: 1081 beams, about 1170 returns.
  EXPECT_LT(history.bytes() / history.size(), 8000u);
}

TEST(ScanHistory, KeyframesByMotion) {
  rc::ScanHistory history;  // 5 cm, 0.05 rad
  rc::EchoScan scan;
  scan.offsets = {0, 1};
  scan.ranges = {1.0f};
  EXPECT_TRUE(history.add(rc::StoredScan::fromScan(scan, {rc::kValid}, {0, 0, 0}, 0)));
  EXPECT_FALSE(history.add(rc::StoredScan::fromScan(scan, {rc::kValid}, {0.02, 0, 0.01}, 1)));
  EXPECT_TRUE(history.add(rc::StoredScan::fromScan(scan, {rc::kValid}, {0.06, 0, 0}, 2)));
  EXPECT_TRUE(history.add(rc::StoredScan::fromScan(scan, {rc::kValid}, {0.06, 0, 0.06}, 3)));
  EXPECT_EQ(history.size(), 3u);
}
