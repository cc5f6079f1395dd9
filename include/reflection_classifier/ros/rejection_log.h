// The messages a node dropped as malformed: how many, and the cause of the last, for its
// diagnostics. Written from the subscriber callbacks, read by the diagnostics timer.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>

namespace reflection_classifier {

class RejectionLog {
 public:
  void add(const std::string& reason) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++count_;
    last_ = reason;
  }
  uint64_t count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }
  std::string last() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_;
  }

 private:
  mutable std::mutex mutex_;
  uint64_t count_ = 0;
  std::string last_;
};

}  // namespace reflection_classifier
