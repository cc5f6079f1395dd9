#include "reflection_classifier/tsd_grid.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace reflection_classifier {

namespace {

// Partition and in-partition coordinates of a cell: the partition size is a power of two, so an
// arithmetic shift is the floor division, also for negative cells.
constexpr int kPartitionShift = 6;
static_assert(TsdGrid::kPartitionSize == 1 << kPartitionShift, "partition size is 2^shift");
constexpr int64_t kLocalMask = TsdGrid::kPartitionSize - 1;
inline int64_t partitionOf(int64_t cell) { return cell >> kPartitionShift; }
inline int64_t localIndex(int64_t x, int64_t y) {
  return ((y & kLocalMask) << kPartitionShift) | (x & kLocalMask);
}

constexpr char kMagic[4] = {'T', 'S', 'D', '1'};

// Cosine between beam i and the surface it hit, from the line through its neighbours' returns;
// 1 where a neighbour is missing or on another surface (a jump), at least 0.3 so that grazing
// views keep a band of at most 3.3 times the truncation along the beam.
double incidenceCosine(const RangeScan& scan, size_t i) {
  constexpr float kMaxJump = 0.2f;  // m between neighbouring returns on one surface
  constexpr double kMinCosine = 0.3;
  if (i == 0 || i + 1 >= scan.ranges.size()) return 1.0;
  const float r = scan.ranges[i], r0 = scan.ranges[i - 1], r1 = scan.ranges[i + 1];
  if (!std::isfinite(r0) || !std::isfinite(r1) || std::abs(r0 - r) > kMaxJump ||
      std::abs(r1 - r) > kMaxJump)
    return 1.0;
  const Eigen::Vector2d p0(r0 * std::cos(scan.angles[i - 1]), r0 * std::sin(scan.angles[i - 1]));
  const Eigen::Vector2d p1(r1 * std::cos(scan.angles[i + 1]), r1 * std::sin(scan.angles[i + 1]));
  const Eigen::Vector2d tangent = (p1 - p0).normalized();
  const Eigen::Vector2d beam(std::cos(scan.angles[i]), std::sin(scan.angles[i]));
  return std::max(kMinCosine, std::abs(beam.x() * tangent.y() - beam.y() * tangent.x()));
}

}  // namespace

TsdGrid::Partition* TsdGrid::find(int64_t px, int64_t py) const {
  const uint64_t k = key(px, py);
  if (k == cached_key_) return cached_partition_;
  const auto it = partitions_.find(k);
  Partition* partition = it == partitions_.end() ? nullptr : it->second.get();
  if (partition) {
    cached_key_ = k;
    cached_partition_ = partition;
  }
  return partition;
}

TsdCell& TsdGrid::touch(int64_t x, int64_t y) {
  const int64_t px = partitionOf(x), py = partitionOf(y);
  Partition* partition = find(px, py);
  if (!partition) {
    std::unique_ptr<Partition>& slot = partitions_[key(px, py)];
    slot = std::make_unique<Partition>();
    partition = slot.get();
    cached_key_ = key(px, py);
    cached_partition_ = partition;
  }
  return partition->cells[localIndex(x, y)];
}

const TsdCell* TsdGrid::cell(int64_t x, int64_t y) const {
  const Partition* partition = find(partitionOf(x), partitionOf(y));
  return partition ? &partition->cells[localIndex(x, y)] : nullptr;
}

void TsdGrid::updateCell(TsdCell& c, float distance) const {
  c.distance = (c.distance * c.weight + distance) / (c.weight + 1.0f);
  c.weight = std::min(c.weight + 1.0f, options_.max_weight);
}

void TsdGrid::integrate(const RangeScan& scan, const Pose2D& sensor_pose) {
  constexpr double kNearFreeSpace = 1.0;   // m before a return updated on every integration
  constexpr float kNoReturnWeight = 1.0f;  // weight of the free space beams without return claim
  const double cell = options_.cell_size;
  const double band = options_.truncation_cells * cell;
  const Eigen::Vector2d origin = sensor_pose.translation();
  const size_t beams = std::min(scan.angles.size(), scan.ranges.size());
  const double spacing =
      beams > 1 ? std::abs(scan.angles.back() - scan.angles.front()) / (beams - 1) : 0.0;
  for (size_t i = 0; i < beams; ++i) {
    const float r = scan.ranges[i];
    const bool hit = std::isfinite(r) && r > 0.0f && r <= options_.max_range;
    if (!hit && !(std::isinf(r) && r > 0)) continue;  // NaN and errors carry no information
    const double a = sensor_pose.yaw + scan.angles[i];
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    // The field stores the distance to the surface, not along the beam: the beam's distance
    // times the cosine of its incidence. Along-beam distances of oblique views stretch the
    // field differently on each side of a surface and from each viewpoint, which shifted the
    // zero crossings and made the museum trajectory drift twice as much (6.6 vs 3.1 cm RMS).
    const double incidence = hit ? incidenceCosine(scan, i) : 1.0;
    const double end = hit ? r + band / incidence : options_.free_range;
    // Near the sensor the beams are denser than the cells: beam i (i = 2^k * odd) clears free
    // space only from where beams 2^k apart are one cell apart, so each cell is crossed about
    // once per scan. The last metre before a return is cleared by every beam.
    const int level = i == 0 ? 62 : __builtin_ctzll(i);
    const double sparse_begin =
        level >= 62 || spacing <= 0 ? 0.0 : cell / (spacing * std::ldexp(1.0, level));
    const double begin = hit ? std::min(sparse_begin, std::max(0.0, r - kNearFreeSpace))
                             : std::min(sparse_begin, options_.free_range);
    // Every cell the beam passes, once, in order (Amanatides and Woo's traversal).
    const Eigen::Vector2d start = origin + begin * d;
    int64_t x = static_cast<int64_t>(std::floor(start.x() / cell));
    int64_t y = static_cast<int64_t>(std::floor(start.y() / cell));
    const int step_x = d.x() >= 0 ? 1 : -1, step_y = d.y() >= 0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    const double delta_x = d.x() != 0 ? cell / std::abs(d.x()) : inf;
    const double delta_y = d.y() != 0 ? cell / std::abs(d.y()) : inf;
    double next_x = d.x() != 0 ? begin + ((x + (step_x > 0)) * cell - start.x()) / d.x() : inf;
    double next_y = d.y() != 0 ? begin + ((y + (step_y > 0)) * cell - start.y()) / d.y() : inf;
    // The beam stays in one partition for up to 64 cells: look it up only when it leaves.
    int64_t px = partitionOf(x) + 1, py = partitionOf(y);
    TsdCell* cells = nullptr;
    for (double t = begin; t <= end;) {
      // The signed distance of the cell centre along the beam.
      const double sdf = hit ? r - (d.x() * ((x + 0.5) * cell - origin.x()) +
                                    d.y() * ((y + 0.5) * cell - origin.y()))
                             : options_.free_range;
      if (sdf < -band / incidence) break;
      if (partitionOf(x) != px || partitionOf(y) != py) {
        px = partitionOf(x);
        py = partitionOf(y);
        cells = &touch(x, y) - localIndex(x, y);
      }
      TsdCell& c = cells[localIndex(x, y)];
      if (hit) {
        updateCell(c, static_cast<float>(std::min(sdf * incidence, band) / band));
      } else if (c.weight < kNoReturnWeight) {
        // A beam without a return may have died on a dark or grazing wall it crossed: it
        // claims unobserved cells as free, with the weight of one look, and never outvotes a
        // return. Otherwise the space behind a far wall, cleared before the wall was seen,
        // met the wall's band and drew a second wall behind it.
        c.distance = 1.0f;
        c.weight = kNoReturnWeight;
      }
      if (next_x < next_y) {
        t = next_x;
        next_x += delta_x;
        x += step_x;
      } else {
        t = next_y;
        next_y += delta_y;
        y += step_y;
      }
    }
  }
}

bool TsdGrid::distanceAt(const Eigen::Vector2d& p, double& distance,
                         Eigen::Vector2d* gradient) const {
  const double size = options_.cell_size;
  const double fx = p.x() / size - 0.5, fy = p.y() / size - 0.5;
  const int64_t x0 = static_cast<int64_t>(std::floor(fx)),
                y0 = static_cast<int64_t>(std::floor(fy));
  const double a = fx - x0, b = fy - y0;
  const TsdCell *c00, *c10, *c01, *c11;
  if ((x0 & kLocalMask) != kLocalMask && (y0 & kLocalMask) != kLocalMask) {
    // All four cells in one partition: one lookup.
    const Partition* partition = find(partitionOf(x0), partitionOf(y0));
    if (!partition) return false;
    c00 = &partition->cells[localIndex(x0, y0)];
    c10 = c00 + 1;
    c01 = c00 + kPartitionSize;
    c11 = c01 + 1;
  } else {
    c00 = cell(x0, y0);
    c10 = cell(x0 + 1, y0);
    c01 = cell(x0, y0 + 1);
    c11 = cell(x0 + 1, y0 + 1);
  }
  if (!c00 || !c10 || !c01 || !c11 || c00->weight <= 0 || c10->weight <= 0 || c01->weight <= 0 ||
      c11->weight <= 0)
    return false;
  const double band = options_.truncation_cells * size;
  const double d00 = c00->distance, d10 = c10->distance, d01 = c01->distance, d11 = c11->distance;
  distance = band * ((1 - a) * (1 - b) * d00 + a * (1 - b) * d10 + (1 - a) * b * d01 + a * b * d11);
  if (gradient) {
    gradient->x() = band * ((d10 - d00) * (1 - b) + (d11 - d01) * b) / size;
    gradient->y() = band * ((d01 - d00) * (1 - a) + (d11 - d10) * a) / size;
  }
  return true;
}

RangeScan TsdGrid::rayCast(const Pose2D& sensor_pose, const std::vector<float>& angles,
                           std::vector<Eigen::Vector2d>* normals) const {
  RangeScan out;
  out.angles = angles;
  out.ranges.assign(angles.size(), std::numeric_limits<float>::infinity());
  if (normals) normals->assign(angles.size(), Eigen::Vector2d::Zero());
  const double step = 0.5 * options_.cell_size;
  const Eigen::Vector2d origin = sensor_pose.translation();
  for (size_t i = 0; i < angles.size(); ++i) {
    const double a = sensor_pose.yaw + angles[i];
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double previous = std::numeric_limits<double>::quiet_NaN();
    for (double t = 0.0; t <= options_.max_range; t += step) {
      double value;
      if (!distanceAt(origin + t * d, value)) {
        previous = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      if (previous > 0.0 && value <= 0.0) {
        const double crossing = t - step + step * previous / (previous - value);
        out.ranges[i] = static_cast<float>(crossing);
        if (normals) {
          double ignored;
          Eigen::Vector2d g;
          if (distanceAt(origin + crossing * d, ignored, &g) && g.norm() > 1e-9)
            (*normals)[i] = -g.normalized();
        }
        break;
      }
      previous = value;
    }
  }
  return out;
}

size_t TsdGrid::bytes() const { return partitions_.size() * (sizeof(Partition) + 32); }

bool TsdGrid::bounds(int64_t& min_x, int64_t& min_y, int64_t& max_x, int64_t& max_y) const {
  if (partitions_.empty()) return false;
  min_x = min_y = std::numeric_limits<int64_t>::max();
  max_x = max_y = std::numeric_limits<int64_t>::min();
  for (const auto& entry : partitions_) {
    const int64_t px = static_cast<int32_t>(entry.first >> 32);
    const int64_t py = static_cast<int32_t>(entry.first & 0xFFFFFFFFu);
    min_x = std::min(min_x, px * kPartitionSize);
    min_y = std::min(min_y, py * kPartitionSize);
    max_x = std::max(max_x, (px + 1) * kPartitionSize);
    max_y = std::max(max_y, (py + 1) * kPartitionSize);
  }
  return true;
}

bool TsdGrid::save(const std::string& path) const {
  std::ofstream file(path, std::ios::binary);
  file.write(kMagic, 4);
  const double cell = options_.cell_size;
  const int32_t truncation = options_.truncation_cells;
  const uint64_t count = partitions_.size();
  file.write(reinterpret_cast<const char*>(&cell), sizeof(cell));
  file.write(reinterpret_cast<const char*>(&truncation), sizeof(truncation));
  file.write(reinterpret_cast<const char*>(&count), sizeof(count));
  for (const auto& entry : partitions_) {
    file.write(reinterpret_cast<const char*>(&entry.first), sizeof(entry.first));
    file.write(reinterpret_cast<const char*>(entry.second->cells), sizeof(Partition::cells));
  }
  return static_cast<bool>(file);
}

bool TsdGrid::load(const std::string& path, std::string& error) {
  std::ifstream file(path, std::ios::binary);
  char magic[4];
  double cell = 0;
  int32_t truncation = 0;
  uint64_t count = 0;
  if (!file.read(magic, 4) || std::memcmp(magic, kMagic, 4) != 0) {
    error = path + ": not a TSD grid file";
    return false;
  }
  file.read(reinterpret_cast<char*>(&cell), sizeof(cell));
  file.read(reinterpret_cast<char*>(&truncation), sizeof(truncation));
  file.read(reinterpret_cast<char*>(&count), sizeof(count));
  if (!file || std::abs(cell - options_.cell_size) > 1e-9 ||
      truncation != options_.truncation_cells) {
    error = path + ": cell size or truncation differ from this grid's";
    return false;
  }
  std::unordered_map<uint64_t, std::unique_ptr<Partition>> loaded;
  for (uint64_t i = 0; i < count; ++i) {
    uint64_t k;
    auto partition = std::make_unique<Partition>();
    if (!file.read(reinterpret_cast<char*>(&k), sizeof(k)) ||
        !file.read(reinterpret_cast<char*>(partition->cells), sizeof(Partition::cells))) {
      error = path + ": truncated";
      return false;
    }
    loaded[k] = std::move(partition);
  }
  partitions_ = std::move(loaded);
  forgetCache();
  return true;
}

RegistrationResult registerScan(const TsdGrid& grid, const RangeScan& scan,
                                const Pose2D& prediction, const RegistrationOptions& o) {
  std::vector<Eigen::Vector2d> points;
  for (size_t i = 0; i < scan.ranges.size() && i < scan.angles.size(); ++i) {
    const float r = scan.ranges[i];
    if (std::isfinite(r) && r > 0.05f && r <= grid.options().max_range)
      points.emplace_back(r * std::cos(scan.angles[i]), r * std::sin(scan.angles[i]));
  }
  RegistrationResult result;
  result.pose = prediction;
  if (points.size() < 10) return result;
  Eigen::Vector3d xi(prediction.x, prediction.y, prediction.yaw);
  const double band = grid.options().truncation_cells * grid.options().cell_size;
  size_t valid = 0;
  double sq = 0.0;
  for (int stride : {4, 2, 1}) {
    for (int iteration = 0; iteration < o.iterations; ++iteration) {
      Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      const double c = std::cos(xi.z()), s = std::sin(xi.z());
      valid = 0;
      sq = 0.0;
      for (size_t i = 0; i < points.size(); i += stride) {
        const Eigen::Vector2d& p = points[i];
        const Eigen::Vector2d q(xi.x() + c * p.x() - s * p.y(), xi.y() + s * p.x() + c * p.y());
        double d;
        Eigen::Vector2d grad;
        if (!grid.distanceAt(q, d, &grad) || std::abs(d) >= 0.95 * band) continue;
        ++valid;
        sq += d * d;
        const Eigen::Vector3d j(
            grad.x(), grad.y(),
            grad.x() * (-s * p.x() - c * p.y()) + grad.y() * (c * p.x() - s * p.y()));
        const double w = std::abs(d) <= o.huber ? 1.0 : o.huber / std::abs(d);
        h += w * j * j.transpose();
        g += w * j * d;
      }
      ++result.iterations;
      if (valid < 10) break;
      const Eigen::Vector3d delta = -(h + 1e-6 * Eigen::Matrix3d::Identity()).ldlt().solve(g);
      xi += delta;
      if (delta.head<2>().norm() < 1e-5 && std::abs(delta.z()) < 1e-6) break;
    }
  }
  const size_t considered = points.size();
  result.pose = {xi.x(), xi.y(), normalizeAngle(xi.z())};
  result.inlier_share = static_cast<double>(valid) / considered;
  result.rms = valid ? std::sqrt(sq / valid) : std::numeric_limits<double>::infinity();
  const double jump = std::hypot(result.pose.x - prediction.x, result.pose.y - prediction.y);
  const double turn = std::abs(normalizeAngle(result.pose.yaw - prediction.yaw));
  result.accepted = result.inlier_share >= o.min_inlier_share && result.rms <= o.max_rms &&
                    jump <= o.max_jump && turn <= o.max_turn;
  return result;
}

OccupancyMap toOccupancy(const TsdGrid& grid) {
  constexpr float kMaxCrossingStep = 1.0f;  // band units between neighbours across a surface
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
        if (!n || n->weight <= 0 || (c->distance > 0) == (n->distance > 0) ||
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
