// Gaps in the pre-filter's sequence numbers are the scans a queue dropped; late scans counted.
#include "reflection_classifier/scan_arrivals.h"

#include <gtest/gtest.h>

namespace rc = reflection_classifier;

TEST(ScanArrivals, GapsInTheSequenceAreDroppedScans) {
  rc::ScanArrivals arrivals;
  arrivals.add(1);
  arrivals.add(2);
  arrivals.add(5);  // 3 and 4 were dropped
  arrivals.add(6);
  arrivals.add(10);
  EXPECT_EQ(arrivals.droppedInQueue(), 5u);
}

TEST(ScanArrivals, AStartMidStreamOrARestartedPublisherIsNoGap) {
  rc::ScanArrivals arrivals;
  arrivals.add(1000);  // subscribed while the pre-filter was running
  arrivals.add(1001);
  arrivals.add(1);  // the pre-filter restarted
  arrivals.add(2);
  EXPECT_EQ(arrivals.droppedInQueue(), 0u);
}

TEST(ScanArrivals, ScansProcessedMoreThanAQuarterSecondAfterTheirStampAreLate) {
  rc::ScanArrivals arrivals;
  arrivals.add(1, 0.01);
  arrivals.add(2, 0.25);
  arrivals.add(3, 0.26);
  arrivals.add(4, 3.0);
  EXPECT_EQ(arrivals.late(), 2u);
  EXPECT_EQ(arrivals.droppedInQueue(), 0u);
}
