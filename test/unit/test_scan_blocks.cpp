#include "reflection_classifier/scan_blocks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <mutex>
#include <numeric>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace rc = reflection_classifier;

TEST(ScanBlocks, BlocksCoverEveryItemOnceInOrderOnThreadsOfTheirOwn) {
  for (const size_t n : {0u, 1u, 2u, 7u, 10000u}) {
    for (const int threads : {-3, 0, 1, 2, 5}) {
      std::vector<int> visits(n, 0);
      std::vector<std::pair<size_t, size_t>> ranges(rc::blockCount(n, threads), {1, 0});
      std::mutex mutex;
      std::set<std::thread::id> ids;
      rc::forEachBlock(n, threads, [&](size_t block, size_t begin, size_t end) {
        ranges.at(block) = {begin, end};
        for (size_t i = begin; i < end; ++i) ++visits[i];
        std::lock_guard<std::mutex> lock(mutex);
        ids.insert(std::this_thread::get_id());
      });
      EXPECT_TRUE(std::all_of(visits.begin(), visits.end(), [](int v) { return v == 1; }));
      EXPECT_EQ(ranges.front().first, 0u);
      EXPECT_EQ(ranges.back().second, n);
      for (size_t b = 1; b < ranges.size(); ++b) EXPECT_EQ(ranges[b].first, ranges[b - 1].second);
      EXPECT_EQ(ids.size(), ranges.size()) << n << " items, " << threads << " threads";
      EXPECT_EQ(ranges.size(), std::max<size_t>(1, std::min<size_t>(n, std::max(threads, 1))));
    }
  }
}

TEST(ScanBlocks, GatheredResultsComeOutAsOneThreadGathersThem) {
  std::vector<int> alone;
  for (int i = 0; i < 1001; ++i)
    for (int copy = 0; copy < i % 3; ++copy) alone.push_back(i);
  for (const int threads : {1, 2, 3, 8}) {
    const std::vector<int> gathered =
        rc::gatherInBlocks<int>(1001, threads, [](size_t begin, size_t end, std::vector<int>& out) {
          for (size_t i = begin; i < end; ++i)
            for (size_t copy = 0; copy < i % 3; ++copy) out.push_back(static_cast<int>(i));
        });
    EXPECT_EQ(gathered, alone) << threads << " threads";
  }
}

TEST(ScanBlocks, AnExceptionInABlockReachesTheCallerAfterEveryBlockFinished) {
  std::atomic<int> finished{0};
  EXPECT_THROW(rc::forEachBlock(100, 4,
                                [&](size_t block, size_t, size_t) {
                                  if (block == 2) throw std::runtime_error("block 2");
                                  ++finished;
                                }),
               std::runtime_error);
  EXPECT_EQ(finished.load(), 3);
}

TEST(ScanBlocks, EveryIndexAndEveryTaskRunsOnce) {
  for (const int threads : {1, 2, 4}) {
    std::vector<std::atomic<int>> visits(333);
    rc::forEachIndex(visits.size(), threads, [&](size_t i) { ++visits[i]; });
    for (const auto& v : visits) EXPECT_EQ(v.load(), 1);
    std::vector<int> ran(5, 0);
    std::vector<std::function<void()>> tasks;
    for (size_t t = 0; t < ran.size(); ++t) tasks.push_back([&ran, t] { ++ran[t]; });
    rc::runTasks(tasks, threads);
    EXPECT_EQ(ran, std::vector<int>(5, 1));
  }
  bool ran_none = true;
  rc::forEachIndex(0, 2, [&](size_t) { ran_none = false; });
  EXPECT_TRUE(ran_none);
}
