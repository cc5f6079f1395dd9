// A trajectory of hours stays a small message: past `max_poses` every second pose is dropped,
// so the spacing doubles and the span stays. ROS-free; any pose type.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace reflection_classifier {

// Appends `pose` to `poses`, then thins them to every second one (the first and each other
// from it) when they are more than `max_poses`.
template <class Pose>
void appendThinned(std::vector<Pose>& poses, Pose pose, size_t max_poses) {
  poses.push_back(std::move(pose));
  if (poses.size() <= max_poses) return;
  size_t kept = 0;
  for (size_t i = 0; i < poses.size(); i += 2, ++kept)
    if (kept != i) poses[kept] = std::move(poses[i]);  // a self-move would empty a string
  poses.resize(kept);
}

}  // namespace reflection_classifier
