#include "reflection_classifier/beam_directions.h"

#include <cmath>

namespace reflection_classifier {

void BeamDirections::update(double angle_min, double angle_increment, size_t beams) {
  if (directions_.size() == beams && angle_min_ == angle_min && angle_increment_ == angle_increment)
    return;
  angle_min_ = angle_min;
  angle_increment_ = angle_increment;
  directions_.resize(beams);
  for (size_t i = 0; i < beams; ++i) {
    const double a = angle_min + angle_increment * static_cast<double>(i);
    directions_[i] = {std::cos(a), std::sin(a)};
  }
}

const BeamDirections& sharedDirections(double angle_min, double angle_increment, size_t beams) {
  thread_local BeamDirections directions;
  directions.update(angle_min, angle_increment, beams);
  return directions;
}

}  // namespace reflection_classifier
