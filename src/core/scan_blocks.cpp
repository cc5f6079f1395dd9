#include "reflection_classifier/scan_blocks.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

namespace reflection_classifier {

size_t blockCount(size_t n, int threads) {
  return std::max<size_t>(1, std::min<size_t>(n, static_cast<size_t>(std::max(threads, 1))));
}

void forEachBlock(size_t n, int threads,
                  const std::function<void(size_t block, size_t begin, size_t end)>& work) {
  const size_t blocks = blockCount(n, threads);
  std::vector<std::exception_ptr> errors(blocks);
  const auto run = [&](size_t block) {
    try {
      work(block, n * block / blocks, n * (block + 1) / blocks);
    } catch (...) {
      errors[block] = std::current_exception();
    }
  };
  std::vector<std::thread> helpers;
  helpers.reserve(blocks - 1);
  for (size_t block = 1; block < blocks; ++block) helpers.emplace_back(run, block);
  run(0);
  for (std::thread& helper : helpers) helper.join();
  for (const std::exception_ptr& error : errors)
    if (error) std::rethrow_exception(error);
}

void forEachIndex(size_t n, int threads, const std::function<void(size_t i)>& work) {
  std::atomic<size_t> next{0};
  forEachBlock(blockCount(n, threads), threads, [&](size_t, size_t, size_t) {
    for (size_t i = next++; i < n; i = next++) work(i);
  });
}

void runTasks(const std::vector<std::function<void()>>& tasks, int threads) {
  forEachBlock(tasks.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) tasks[t]();
  });
}

}  // namespace reflection_classifier
