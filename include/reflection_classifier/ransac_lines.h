// Straight lines through a point set by repeated RANSAC (PCL in the .cpp): each round's model is
// refined by least squares, and the points within the threshold of the refined line leave the
// set, handed to the caller sorted along the line. Both filters split these into segments by
// their own rules. ROS-free.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <utility>
#include <vector>

#include "reflection_classifier/surface_geometry.h"

namespace reflection_classifier {

struct RansacLineOptions {
  double threshold = 0.04;  // m: inlier distance
  int iterations = 100;     // RANSAC iterations per line
  int min_inliers = 20;     // a line with fewer inliers ends the search
  // At most this many of the remaining points (every n-th) score each hypothesis; 0: all.
  // Bounds the time of a round on a crowded set; the line is then refined and its inliers
  // taken from every remaining point.
  int max_scored_points = 0;
};

struct LineGroup {
  LineFit fit;
  std::vector<std::pair<double, int>> along;  // position along fit.direction, point index
};

class RansacLines {
 public:
  RansacLines(const std::vector<Eigen::Vector2d>& points, const RansacLineOptions& options);
  ~RansacLines();
  // The next line and its points; false when the remaining points hold no line with
  // min_inliers. Deterministic: PCL seeds its sampler with a fixed value.
  bool next(LineGroup& group);

 private:
  struct Cloud;
  const std::vector<Eigen::Vector2d>& points_;
  RansacLineOptions options_;
  std::unique_ptr<Cloud> cloud_;
  std::vector<int> remaining_;
};

// Splits a sorted `along` into runs [begin, end) at every i (1 <= i < size) where splits(i)
// holds; runs of fewer than min_points are dropped.
template <typename SplitsAt>
std::vector<std::vector<int>> splitRuns(const std::vector<std::pair<double, int>>& along,
                                        int min_points, SplitsAt splits) {
  std::vector<std::vector<int>> runs;
  size_t begin = 0;
  for (size_t i = 1; i <= along.size(); ++i) {
    if (i < along.size() && !splits(i)) continue;
    if (static_cast<int>(i - begin) >= min_points) {
      std::vector<int> run;
      for (size_t j = begin; j < i; ++j) run.push_back(along[j].second);
      runs.push_back(std::move(run));
    }
    begin = i;
  }
  return runs;
}

}  // namespace reflection_classifier
