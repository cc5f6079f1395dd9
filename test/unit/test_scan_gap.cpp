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

TEST(ScanGap, TheBurstAfterADeliveryHeldBackLeavesThePeriodAlone) {
  // The scanner's scans stamped on receipt: one held back 0.3 s, the 12 it delayed arriving
  // right behind it a microsecond apart, then the rate again.
  rc::ScanGap gap;
  int64_t t = 0;
  for (int i = 0; i < 100; ++i) gap.advance(t += kPeriodNs);
  EXPECT_NEAR(gap.advance(t += 13 * kPeriodNs), 13.0, 1e-6);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(gap.advance(t += 1000), 1.0);
  t += kPeriodNs - 12 * 1000;
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(gap.advance(t), 1.0) << "scan " << i << " after the burst";
    t += kPeriodNs;
  }
  EXPECT_NEAR(gap.period(), 0.025, 1e-9);
}

TEST(ScanGap, ANewRateTakesOverAfterHalfTheIntervals) {
  rc::ScanGap gap;
  int64_t t = 0;
  for (int i = 0; i < 100; ++i) gap.advance(t += kPeriodNs);
  // The scanner now at 10 Hz: gaps of 4 periods until the 10 Hz intervals are the majority.
  int gaps = 0;
  for (int i = 0; i < 100; ++i) gaps += gap.advance(t += 4 * kPeriodNs) > 1.0;
  EXPECT_EQ(gaps, static_cast<int>(rc::ScanGap::kIntervals / 2) + 1);
  EXPECT_NEAR(gap.period(), 0.1, 1e-9);
}
