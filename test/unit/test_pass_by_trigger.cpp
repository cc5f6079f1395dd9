// The pass-by trigger fires once the robot has driven past a reflective surface, not before,
// and not for a handful of candidates seen from one place.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "emulated_history.h"
#include "reflection_classifier/pass_by_trigger.h"

namespace rc = reflection_classifier;
using rc::testing::EmulatedHistory;
using rc::testing::recordHistory;

TEST(PassByTrigger, FiresAfterDrivingPastTheSample) {
  const EmulatedHistory h = recordHistory("drive_by.yaml", 1000, 1);
  rc::PassByOptions pass_by_alone;
  pass_by_alone.refresh_interval = 0.0;
  pass_by_alone.survey_travel = 0.0;
  rc::PassByTrigger trigger(pass_by_alone);
  int fired_at = -1;
  for (size_t i = 0; i < h.scans.size(); ++i) {
    if (trigger.update(*h.scans[i]) && fired_at < 0) fired_at = static_cast<int>(i);
  }
  ASSERT_GE(fired_at, 0) << "the pass-by trigger never fired";
  EXPECT_STREQ(trigger.reason(), "pass-by");
  const double x = h.scans[fired_at]->sensor_pose.x;
  std::printf("pass-by trigger fired at x = %.2f m (sample at 5.0 .. 6.2 m)\n", x);
  EXPECT_GT(x, 6.2);  // only once the sample is behind the robot
}

TEST(PassByTrigger, StandingStillNeverFires) {
  const EmulatedHistory h = recordHistory("drive_by.yaml", 1000, 1);
  rc::PassByTrigger trigger;
  // The same scan with reflective returns again and again, then quiet scans at the same place.
  const auto& seen = *h.scans[h.scans.size() / 2];
  const rc::StoredScan quiet =
      *rc::StoredScan::fromScan(seen.toEchoScan(), std::vector<uint8_t>(seen.returns(), rc::kValid),
                                seen.sensor_pose, seen.stamp_ns);
  bool fired = false;
  for (int i = 0; i < 100; ++i) fired |= trigger.update(seen);
  for (int i = 0; i < 100; ++i) fired |= trigger.update(quiet);
  EXPECT_FALSE(fired) << "fired without the robot moving on";
}

// Along a glass corridor reflective returns never stop: runs come every refresh_interval while
// the robot moves on, and never without it.
TEST(PassByTrigger, RefreshesWhileReflectiveReturnsKeepComing) {
  const EmulatedHistory h = recordHistory("drive_by.yaml", 1000, 1);
  size_t busiest = 0;
  std::ptrdiff_t most = -1;
  for (size_t i = 0; i < h.scans.size(); ++i) {
    const std::vector<uint8_t> labels = h.scans[i]->prefilterLabels();
    const std::ptrdiff_t count = std::count_if(labels.begin(), labels.end(), rc::isSurfaceLabel);
    if (count > most) busiest = i, most = count;
  }
  const rc::StoredScan& seen = *h.scans[busiest];
  const rc::EchoScan echoes = seen.toEchoScan();
  const std::vector<uint8_t> labels = seen.prefilterLabels();
  const auto fired = [&](double interval, double speed) {
    rc::PassByOptions options;
    options.refresh_interval = interval;
    options.survey_travel = 0.0;
    rc::PassByTrigger trigger(options);
    std::vector<double> at;
    for (int i = 0; i < 800; ++i) {  // 20 s at 40 Hz, turning 0.16 rad/s
      rc::Pose2D pose = seen.sensor_pose;
      pose.x += speed * i * 0.025;
      pose.yaw += 0.004 * i;
      const int64_t stamp = seen.stamp_ns + int64_t{25000000} * i;
      if (trigger.update(*rc::StoredScan::fromScan(echoes, labels, pose, stamp))) {
        at.push_back(i * 0.025);
        EXPECT_STREQ(trigger.reason(), "refresh");
      }
    }
    return at;
  };
  const std::vector<double> refreshed = fired(5.0, 0.5);
  ASSERT_EQ(refreshed.size(), 3u);  // at 5, 10 and 15 s; 20 s is the end
  EXPECT_NEAR(refreshed[0], 5.0, 0.05);
  EXPECT_NEAR(refreshed[2] - refreshed[1], 5.0, 0.05);
  EXPECT_TRUE(fired(0.0, 0.5).empty()) << "the pass-by alone never fires without quiet scans";
  EXPECT_TRUE(fired(5.0, 0.0).empty()) << "refreshed without the robot moving on";
}

// A mirror without a diffuse return gives the pre-filter no candidates: survey runs come every
// survey_travel m driven without any, and never while the robot stands, its pose jittering by
// up to 2 mm from scan to scan.
TEST(PassByTrigger, SurveysWhereNoReflectiveReturnIsSeen) {
  const EmulatedHistory h = recordHistory("drive_by.yaml", 1000, 1);
  const rc::StoredScan& seen = *h.scans.front();
  const rc::EchoScan echoes = seen.toEchoScan();
  const std::vector<uint8_t> valid(seen.returns(), rc::kValid);
  const auto fired = [&](double survey_travel, double speed) {
    rc::PassByOptions options;
    options.survey_travel = survey_travel;
    rc::PassByTrigger trigger(options);
    std::vector<double> at;
    for (int i = 0; i < 1600; ++i) {  // 40 s at 40 Hz
      rc::Pose2D pose = seen.sensor_pose;
      const double jitter = i % 2 == 0 ? 0.002 : -0.002;
      pose.x += speed * i * 0.025 + jitter;
      pose.y += i % 3 == 0 ? jitter : 0.0;
      const int64_t stamp = seen.stamp_ns + int64_t{25000000} * i;
      if (trigger.update(*rc::StoredScan::fromScan(echoes, valid, pose, stamp))) {
        at.push_back(speed * i * 0.025);
        EXPECT_STREQ(trigger.reason(), "survey");
      }
    }
    return at;
  };
  const std::vector<double> surveyed = fired(5.0, 0.5);  // 20 m driven
  ASSERT_EQ(surveyed.size(), 3u);                        // at 5, 10 and 15 m
  EXPECT_NEAR(surveyed[0], 5.0, 0.06);  // travel is counted in steps of kSurveyStep
  EXPECT_NEAR(surveyed[2], 15.0, 0.15);
  EXPECT_TRUE(fired(0.0, 0.5).empty()) << "surveyed with survey runs off";
  EXPECT_TRUE(fired(5.0, 0.0).empty()) << "surveyed without the robot moving";
}
