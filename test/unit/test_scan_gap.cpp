#include "reflection_classifier/scan_gap.h"

#include <gtest/gtest.h>

namespace rc = reflection_classifier;

namespace {
constexpr int64_t kPeriodNs = 25000000;  // 40 Hz
}

TEST(ScanGap, ScansAtTheirRateAreOnePeriodApart) {
  rc::ScanGap gap;
  EXPECT_EQ(gap.advance(0), 1.0);
  EXPECT_EQ(gap.advance(kPeriodNs), 1.0);
  EXPECT_NEAR(gap.period(), 0.025, 1e-12);
  // Jitter of a third of a period is the rate, not a gap.
  EXPECT_EQ(gap.advance(2 * kPeriodNs + kPeriodNs / 3), 1.0);
  EXPECT_EQ(gap.advance(3 * kPeriodNs), 1.0);
  EXPECT_NEAR(gap.period(), 0.025, 0.002);
}

TEST(ScanGap, AGapCountsItsPeriods) {
  rc::ScanGap gap;
  for (int i = 0; i < 10; ++i) gap.advance(i * kPeriodNs);
  // 1.6 s without scans (a sensor reconnecting): 65 periods since the last one.
  const int64_t after = 9 * kPeriodNs + 65 * kPeriodNs;
  EXPECT_NEAR(gap.periodsAt(after), 65.0, 1e-6);
  EXPECT_NEAR(gap.advance(after), 65.0, 1e-6);
  // The gap leaves the period alone; the next scan is one period on.
  EXPECT_NEAR(gap.period(), 0.025, 1e-9);
  EXPECT_EQ(gap.advance(after + kPeriodNs), 1.0);
  // A very long gap counts kMaxPeriods; a stamp from the past counts one period and is ignored.
  EXPECT_EQ(gap.advance(after + kPeriodNs + 60 * 1000000000LL), rc::ScanGap::kMaxPeriods);
  EXPECT_EQ(gap.advance(0), 1.0);
  EXPECT_NEAR(gap.period(), 0.025, 1e-9);
}

TEST(ScanGap, ABagOfEveryEighthScanHasAPeriodOfEight) {
  rc::ScanGap gap;
  for (int i = 0; i < 20; ++i) EXPECT_EQ(gap.advance(i * 8 * kPeriodNs), 1.0);
  EXPECT_NEAR(gap.period(), 0.2, 1e-9);
  gap.reset();
  EXPECT_EQ(gap.period(), 0.0);
  EXPECT_EQ(gap.advance(5 * kPeriodNs), 1.0);
}
