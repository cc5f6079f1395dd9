#include "reflection_classifier/occupancy_map.h"

#include <cmath>
#include <utility>

namespace reflection_classifier {

OccupancyMap toOccupancy(const TsdGrid& grid) {
  constexpr float kMaxCrossingStep = 1.0f;  // band units between neighbours across a surface
  // Returns that met both cells of a crossing: a mixed pixel or a noise return seen once or
  // twice is no wall (a fifth of the generated scenes' off-world cells were such specks).
  constexpr float kMinCrossingLooks = 3.0f;
  OccupancyMap map;
  int64_t min_x, min_y, max_x, max_y;
  map.resolution = grid.options().cell_size;
  if (!grid.bounds(min_x, min_y, max_x, max_y)) return map;
  map.origin_x = min_x * map.resolution;
  map.origin_y = min_y * map.resolution;
  map.width = static_cast<int>(max_x - min_x);
  map.height = static_cast<int>(max_y - min_y);
  map.cells.assign(static_cast<size_t>(map.width) * map.height, -1);
  // Free where observed in front of a surface; occupied where the field crosses zero between
  // two neighbouring cells (the one nearer the crossing); unknown elsewhere. A sign change
  // from the far edge of a band (-1) to free space beyond it (+1) is a jump, not a crossing:
  // across a surface neighbours differ by about a cell over the band.
  const auto at = [&](int64_t x, int64_t y) -> int8_t& {
    return map.cells[(y - min_y) * map.width + (x - min_x)];
  };
  for (int64_t y = min_y; y < max_y; ++y) {
    for (int64_t x = min_x; x < max_x; ++x) {
      const TsdCell* c = grid.cell(x, y);
      if (c && c->weight > 0 && c->distance > 0) at(x, y) = 0;
    }
  }
  for (int64_t y = min_y; y < max_y; ++y) {
    for (int64_t x = min_x; x < max_x; ++x) {
      const TsdCell* c = grid.cell(x, y);
      if (!c || c->weight <= 0) continue;
      for (const auto& offset : {std::pair<int, int>{1, 0}, std::pair<int, int>{0, 1}}) {
        const int64_t nx = x + offset.first, ny = y + offset.second;
        if (nx >= max_x || ny >= max_y) continue;
        const TsdCell* n = grid.cell(nx, ny);
        if (!n || n->weight < kMinCrossingLooks || c->weight < kMinCrossingLooks ||
            (c->distance > 0) == (n->distance > 0) ||
            std::abs(c->distance - n->distance) > kMaxCrossingStep)
          continue;
        if (std::abs(c->distance) <= std::abs(n->distance)) {
          at(x, y) = 100;
        } else {
          at(nx, ny) = 100;
        }
      }
    }
  }
  return map;
}

}  // namespace reflection_classifier
