#include "reflection_classifier/io/map_files.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace reflection_classifier {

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
