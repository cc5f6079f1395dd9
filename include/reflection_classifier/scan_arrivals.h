// What happened to the scans on their way to a subscriber: those its queue dropped (gaps in the
// pre-filter's sequence numbers, which count from 1) and those processed late. The counts may be
// read from another thread. ROS-free.
#pragma once

#include <atomic>
#include <cstdint>

namespace reflection_classifier {

class ScanArrivals {
 public:
  // Late: processed more than this many seconds after the scan's stamp.
  static constexpr double kLateAfter = 0.25;

  // A scan numbered `seq`, processed `age_s` after its stamp.
  void add(uint32_t seq, double age_s = 0.0) {
    if (last_seq_ != 0 && seq > last_seq_ + 1) dropped_in_queue_ += seq - last_seq_ - 1;
    last_seq_ = seq;
    if (age_s > kLateAfter) ++late_;
  }
  uint64_t droppedInQueue() const { return dropped_in_queue_; }
  uint64_t late() const { return late_; }

 private:
  uint32_t last_seq_ = 0;
  std::atomic<uint64_t> dropped_in_queue_{0}, late_{0};
};

}  // namespace reflection_classifier
