// The hand-over to the worker: one item waits at most, the newest; stop() ends a waiting take.
#include "reflection_classifier/latest_only_queue.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace rc = reflection_classifier;

TEST(LatestOnlyQueue, ANewerItemSupersedesTheWaitingOne) {
  rc::LatestOnlyQueue<int> queue;
  EXPECT_FALSE(queue.waiting());
  queue.put(1);
  queue.put(2);
  queue.put(3);
  EXPECT_TRUE(queue.waiting());
  EXPECT_EQ(queue.superseded(), 2u);
  EXPECT_EQ(queue.take(), 3);
  EXPECT_FALSE(queue.waiting());
  queue.put(4);
  EXPECT_EQ(queue.take(), 4);
  EXPECT_EQ(queue.superseded(), 2u);
}

TEST(LatestOnlyQueue, TakeWaitsForAnItemFromAnotherThread) {
  rc::LatestOnlyQueue<int> queue;
  std::thread producer([&queue] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    queue.put(7);
  });
  EXPECT_EQ(queue.take(), 7);
  producer.join();
}

TEST(LatestOnlyQueue, StopEndsAWaitingTakeAndDropsWhatWaits) {
  rc::LatestOnlyQueue<int> queue;
  std::optional<int> taken = 0;
  std::thread worker([&] { taken = queue.take(); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  queue.stop();
  worker.join();
  EXPECT_FALSE(taken);
  queue.put(5);  // after stop nothing more is handed out
  EXPECT_FALSE(queue.take());
}
