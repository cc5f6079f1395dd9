// The pass-by trigger fires once the robot has driven past a reflective surface, not before,
// and not for a handful of candidates seen from one place.
#include <gtest/gtest.h>

#include <cstdio>

#include "emulated_history.h"
#include "reflection_classifier/pass_by_trigger.h"

namespace rc = reflection_classifier;
using rc::testing::EmulatedHistory;
using rc::testing::recordHistory;

TEST(PassByTrigger, FiresAfterDrivingPastTheSample) {
  const EmulatedHistory h = recordHistory("drive_by.yaml", 1000, 1);
  rc::PassByTrigger trigger;
  int fired_at = -1;
  for (size_t i = 0; i < h.scans.size(); ++i) {
    if (trigger.update(*h.scans[i]) && fired_at < 0) fired_at = static_cast<int>(i);
  }
  ASSERT_GE(fired_at, 0) << "the pass-by trigger never fired";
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
