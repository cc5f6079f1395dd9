// The real UTM-30LX-EW recording in ../shared/data through the conversions and the PreFilter:
// message layout, echo counts and intensities as documented, every scan labelled, no rejection.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/MultiEchoLaserScan.h>

#include <chrono>
#include <fstream>

#include "reflection_classifier/evaluation/continuity_noise.h"
#include "reflection_classifier/evaluation/layer_image.h"
#include "reflection_classifier/io/map_files.h"
#include "reflection_classifier/prefilter.h"
#include "reflection_classifier/ros/conversions.h"
#include "reflection_classifier/tsd_mapper.h"

namespace rc = reflection_classifier;

namespace {

std::string bagPath() {
  return std::string(SOURCE_DIR) + "/../shared/data/b0_deutsches_museum_tiny.bag";
}

}  // namespace

TEST(RealRecording, PreFilterRunsThroughTheMuseumBag) {
  if (!std::ifstream(bagPath()).good()) GTEST_SKIP() << "no shared data at " << bagPath();
  rosbag::Bag bag(bagPath(), rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery("horizontal_laser_2d"));
  rc::PreFilter filter;
  rc::PreFilterResult result;
  rc::EchoScan scan;
  size_t scans = 0, rejected = 0, surfaces = 0;
  size_t echo_histogram[4] = {0, 0, 0, 0};
  size_t label_counts[rc::kLabelCount] = {};
  rc::evaluation::ContinuityNoise continuity;
  double seconds = 0.0;
  ros::Time first, last;
  for (const rosbag::MessageInstance& m : view) {
    const auto msg = m.instantiate<sensor_msgs::MultiEchoLaserScan>();
    ASSERT_TRUE(msg);
    std::string error;
    if (!rc::fromMultiEchoScan(*msg, scan, error)) {
      ++rejected;
      continue;
    }
    if (scans == 0) first = msg->header.stamp;
    last = msg->header.stamp;
    ++scans;
    for (const auto& beam : msg->ranges) ++echo_histogram[std::min<size_t>(beam.echoes.size(), 3)];
    const auto start = std::chrono::steady_clock::now();
    filter.process(scan, result);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(result.labels.size(), scan.returns());
    for (uint8_t label : result.labels) ++label_counts[label];
    continuity.add(scan, result.labels);
    surfaces += result.surfaces.size();
  }
  const double recorded_rate = (scans - 1) / (last - first).toSec();
  std::printf(
      "real recording: %zu scans at %.1f Hz recorded; beams with 1/2/3 echoes %zu/%zu/%zu; "
      "PreFilter %.1f us per scan (%.0f Hz possible); %zu surfaces in all\n",
      scans, recorded_rate, echo_histogram[1], echo_histogram[2], echo_histogram[3],
      1e6 * seconds / scans, scans / seconds, surfaces);
  for (int l = 0; l < rc::kLabelCount; ++l)
    std::printf("  %s: %zu\n", rc::labelName(l), label_counts[l]);
  EXPECT_EQ(scans, 222u);
  EXPECT_EQ(rejected, 0u);
  EXPECT_EQ(echo_histogram[1], 222556u);
  EXPECT_EQ(echo_histogram[2], 16797u);
  EXPECT_EQ(echo_histogram[3], 185u);
  EXPECT_GT(label_counts[rc::kValid], label_counts[rc::kNoise] * 10);
  // Walls keep returning at grazing incidence, their returns spaced far along the beam: they
  // are not noise.
  std::printf("  NOISE %zu of %zu measured returns, %zu (%.3f %%) on a continuous surface\n",
              continuity.noise, continuity.returns, continuity.noise_on_continuous,
              100.0 * continuity.share());
  EXPECT_LE(continuity.share(), 0.002);
}

TEST(RealRecording, TsdMapperWithoutOdometry) {
  if (!std::ifstream(bagPath()).good()) GTEST_SKIP() << "no shared data at " << bagPath();
  rosbag::Bag bag(bagPath(), rosbag::bagmode::Read);
  rc::TsdMapperCore mapper;
  rc::PreFilter filter;
  rc::PreFilterResult result;
  rc::EchoScan scan;
  size_t scans = 0, registered = 0;
  double largest_step = 0.0, seconds = 0.0;
  rc::Pose2D previous;
  std::vector<rc::evaluation::LabelledPoint> layers;
  for (const rosbag::MessageInstance& m :
       rosbag::View(bag, rosbag::TopicQuery("horizontal_laser_2d"))) {
    const auto msg = m.instantiate<sensor_msgs::MultiEchoLaserScan>();
    std::string error;
    ASSERT_TRUE(rc::fromMultiEchoScan(*msg, scan, error)) << error;
    filter.process(scan, result);
    rc::RangeScan ranges;  // as prefilter/scan: the nearest kept return of every beam
    rc::mappingRanges(scan, result.labels, ranges.ranges);
    for (size_t i = 0; i < scan.beams(); ++i)
      ranges.angles.push_back(static_cast<float>(scan.angle(i)));
    for (float& r : ranges.ranges) {
      if (r >= 59.9f) r = std::numeric_limits<float>::infinity();  // 60.0 marks saturation here
    }
    const auto start = std::chrono::steady_clock::now();
    const rc::MapperUpdate update = mapper.addScan(ranges);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    registered += update.registered;
    if (scans > 0)
      largest_step = std::max(largest_step,
                              std::hypot(update.pose.x - previous.x, update.pose.y - previous.y));
    previous = update.pose;
    // The pre-filter's layers on the mapper's poses, every other scan: the real recording has
    // no truth to draw them on.
    if (scans % 2 == 0)
      rc::evaluation::appendLabelledPoints(scan, result.labels, update.pose, layers);
    ++scans;
  }
  const std::string layer_image = ::testing::TempDir() + "/deutsches_museum_layers.png";
  EXPECT_TRUE(rc::evaluation::writeLayerImage(layers, 0.02, layer_image));
  std::printf(
      "real recording layers (grey valid, dark grey noise, blue on a surface, red behind "
      "one): %s\n",
      layer_image.c_str());
  const rc::OccupancyMap map = rc::toOccupancy(mapper.grid());
  const std::string prefix = ::testing::TempDir() + "/deutsches_museum_map";
  std::string error;
  ASSERT_TRUE(rc::saveMapFiles(map, prefix, error)) << error;
  std::printf(
      "real recording mapper: %zu scans, %zu registered, largest step %.4f m, %.2f ms per scan, "
      "%zu partitions (%.0f KiB), map %s.png (%dx%d)\n",
      scans, registered, largest_step, 1e3 * seconds / scans, mapper.grid().partitions(),
      mapper.grid().bytes() / 1024.0, prefix.c_str(), map.width, map.height);
  EXPECT_EQ(scans, 222u);
  EXPECT_GE(registered, 215u);
  EXPECT_LT(largest_step, 0.10);
}
