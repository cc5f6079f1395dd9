// The mapper's tracking from its updates: counts, a loss reported once, recent for 10 s.
#include "reflection_classifier/mapper_tracking.h"

#include <gtest/gtest.h>

namespace rc = reflection_classifier;

namespace {

rc::MapperUpdate update(bool registered, bool lost = false) {
  rc::MapperUpdate u;
  u.registered = registered;
  u.lost = lost;
  u.recent_correction = lost ? 2.0 : 0.01;
  u.recent_inlier_share = lost ? 0.2 : 0.9;
  return u;
}

}  // namespace

TEST(MapperTracking, CountsScansAndRejectedRegistrations) {
  rc::MapperTracking tracking;
  tracking.add(update(false), 0.0);  // the first scan registers against nothing
  for (int i = 0; i < 3; ++i) tracking.add(update(true), 0.1 * i);
  tracking.add(update(false), 1.0);
  EXPECT_EQ(tracking.scans(), 5u);
  EXPECT_EQ(tracking.unregistered(), 2u);
  EXPECT_FALSE(tracking.lost());
  EXPECT_EQ(tracking.timesLost(), 0u);
  EXPECT_DOUBLE_EQ(tracking.recentInlierShare(), 0.9);
  EXPECT_FALSE(tracking.recentlyLost(1.0));
}

TEST(MapperTracking, ALossIsReportedOnceAndStaysRecentTenSecondsAfterItEnds) {
  rc::MapperTracking tracking;
  tracking.add(update(true), 100.0);
  EXPECT_TRUE(tracking.add(update(true, true), 101.0));
  EXPECT_FALSE(tracking.add(update(true, true), 102.0));  // the same loss
  EXPECT_TRUE(tracking.lost());
  EXPECT_DOUBLE_EQ(tracking.recentCorrection(), 2.0);
  EXPECT_FALSE(tracking.recentlyLost(102.5));  // still lost, not recovered
  EXPECT_FALSE(tracking.add(update(true), 103.0));
  EXPECT_EQ(tracking.timesLost(), 1u);
  EXPECT_TRUE(tracking.recentlyLost(111.9));
  EXPECT_DOUBLE_EQ(tracking.secondsSinceLoss(111.0), 9.0);
  EXPECT_FALSE(tracking.recentlyLost(112.0));
  // A second loss counts again.
  EXPECT_TRUE(tracking.add(update(false, true), 120.0));
  EXPECT_EQ(tracking.timesLost(), 2u);
}
