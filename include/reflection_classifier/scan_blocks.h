// A classification run's passes over its stored scans, spread over a few threads. The scans
// are cut into contiguous blocks, one per thread, and what the blocks gather is joined in block
// order: the same, element for element, as one thread walking the scans in order gathers.
// ROS-free.
#pragma once

#include <cstddef>
#include <functional>
#include <iterator>
#include <utility>
#include <vector>

namespace reflection_classifier {

// How many blocks forEachBlock cuts n items into for `threads` threads: at least 1, at most n.
size_t blockCount(size_t n, int threads);

// Calls work(block, begin, end) for blockCount(n, threads) contiguous ranges covering [0, n)
// in order, each on a thread of its own (the first on the caller's), and returns when all are
// done. An exception thrown by any block is rethrown here once every block has finished.
void forEachBlock(size_t n, int threads,
                  const std::function<void(size_t block, size_t begin, size_t end)>& work);

// Calls work(i) for every i in [0, n) on up to `threads` threads, each taking the next index
// once it is done with one: for items of uneven cost (a run's surfaces) whose results do not
// depend on the order. Exceptions as forEachBlock.
void forEachIndex(size_t n, int threads, const std::function<void(size_t i)>& work);

// Runs independent tasks on up to `threads` threads (contiguous runs of them per thread) and
// returns when all are done; exceptions as forEachBlock.
void runTasks(const std::vector<std::function<void()>>& tasks, int threads);

// gather(begin, end, out) appends what items [begin, end) give to `out`; the blocks' vectors
// are joined in block order into one allocated to size, each freed once it is copied.
template <typename T, typename Gather>
std::vector<T> gatherInBlocks(size_t n, int threads, Gather&& gather) {
  std::vector<std::vector<T>> parts(blockCount(n, threads));
  forEachBlock(n, threads,
               [&](size_t block, size_t begin, size_t end) { gather(begin, end, parts[block]); });
  if (parts.size() == 1) return std::move(parts.front());
  size_t total = 0;
  for (const std::vector<T>& part : parts) total += part.size();
  std::vector<T> joined;
  joined.reserve(total);
  for (std::vector<T>& part : parts) {
    joined.insert(joined.end(), std::make_move_iterator(part.begin()),
                  std::make_move_iterator(part.end()));
    std::vector<T>().swap(part);
  }
  return joined;
}

}  // namespace reflection_classifier
