// Work handed to one worker thread, at most one item waiting: a newer item supersedes the
// waiting one (a newer classification run's snapshot holds the waiting one's scans and more;
// under load a queue would grow while each run got longer). ROS-free.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <utility>

namespace reflection_classifier {

template <class Item>
class LatestOnlyQueue {
 public:
  void put(Item item) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      superseded_ += waiting_.has_value();
      waiting_ = std::move(item);
    }
    changed_.notify_one();
  }
  // The waiting item, once there is one; none once stop() was called.
  std::optional<Item> take() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return stopping_ || waiting_.has_value(); });
    if (stopping_) return std::nullopt;
    std::optional<Item> item = std::move(waiting_);
    waiting_.reset();
    return item;
  }
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    changed_.notify_all();
  }

  bool waiting() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return waiting_.has_value();
  }
  uint64_t superseded() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return superseded_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<Item> waiting_;
  uint64_t superseded_ = 0;
  bool stopping_ = false;
};

}  // namespace reflection_classifier
