// Surfaces other robots found, merged into this robot's own set by geometry, so that a fleet
// learns each surface once. ROS-free.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "reflection_classifier/global_surface.h"
#include "reflection_classifier/postfilter_options.h"

namespace reflection_classifier {

class SharedSurfaces {
 public:
  // `own` with the surfaces `robot` sent merged in. One of theirs on the line of an own surface
  // and overlapping it (the runs' merge test) is that surface: its id stays, its ends grow to
  // cover both, and it takes their material and evidence when they rest on more observations.
  // Others join with the next ids of this robot's own numbering; the same surface sent again
  // (by robot and id) updates the one it became instead of joining twice.
  std::vector<GlobalSurface> merge(const std::string& robot,
                                   const std::vector<GlobalSurface>& theirs,
                                   std::vector<GlobalSurface> own,
                                   const PostFilterOptions& options);

 private:
  std::map<std::pair<std::string, uint32_t>, uint32_t> own_id_;  // (robot, their id) -> own id
};

}  // namespace reflection_classifier
