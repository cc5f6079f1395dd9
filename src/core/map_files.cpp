#include "reflection_classifier/map_files.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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

bool saveMapFiles(const OccupancyMap& map, const std::string& prefix, std::string& error) {
  if (map.width == 0 || map.height == 0) {
    error = "the map is empty";
    return false;
  }
  cv::Mat image(map.height, map.width, CV_8UC1);
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      const int8_t v = map.cells[y * map.width + x];
      // map_server images have the largest y in the first row.
      image.at<uint8_t>(map.height - 1 - y, x) = v == 100 ? 0 : v == 0 ? 254 : 205;
    }
  }
  const std::string name = prefix.substr(prefix.find_last_of('/') + 1);
  if (!cv::imwrite(prefix + ".pgm", image) || !cv::imwrite(prefix + ".png", image)) {
    error = "cannot write " + prefix + ".pgm";
    return false;
  }
  std::ofstream yaml(prefix + ".yaml");
  yaml << "image: " << name << ".pgm\nresolution: " << map.resolution << "\norigin: ["
       << map.origin_x << ", " << map.origin_y
       << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  if (!yaml) {
    error = "cannot write " + prefix + ".yaml";
    return false;
  }
  return true;
}

bool loadMapFiles(const std::string& yaml_path, OccupancyMap& map, std::string& error) {
  try {
    const YAML::Node root = YAML::LoadFile(yaml_path);
    std::string image_path = root["image"].as<std::string>();
    if (image_path.empty() || image_path[0] != '/')
      image_path = yaml_path.substr(0, yaml_path.find_last_of('/') + 1) + image_path;
    map.resolution = root["resolution"].as<double>();
    map.origin_x = root["origin"][0].as<double>();
    map.origin_y = root["origin"][1].as<double>();
    const bool negate = root["negate"].as<int>() != 0;
    const double occupied = root["occupied_thresh"].as<double>(),
                 free = root["free_thresh"].as<double>();
    const cv::Mat image = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
    if (image.empty()) {
      error = "cannot read " + image_path;
      return false;
    }
    map.width = image.cols;
    map.height = image.rows;
    map.cells.assign(static_cast<size_t>(map.width) * map.height, -1);
    for (int y = 0; y < map.height; ++y) {
      for (int x = 0; x < map.width; ++x) {
        const double v = image.at<uint8_t>(map.height - 1 - y, x);
        const double p = negate ? v / 255.0 : (255.0 - v) / 255.0;
        map.cells[y * map.width + x] = p > occupied ? 100 : p < free ? 0 : -1;
      }
    }
  } catch (const YAML::Exception& e) {
    error = yaml_path + ": " + e.what();
    return false;
  }
  return true;
}

}  // namespace reflection_classifier
