// classify_bag --navigation-scan on bags written by emulate_bag: one LaserScan per classified
// scan, in the scan's frame, stamp and geometry, and against the museum's truth the ranges
// stop at the glass and mirrors, never behind a mirror and never short where no surface is.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/MultiEchoLaserScan.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/evaluation/navigation_truth.h"
#include "reflection_classifier/navigation_scan.h"
#include "reflection_classifier/ros/conversions.h"
#include "tool_run.h"

namespace rc = reflection_classifier;

namespace {

using Result = rc::testing::ToolResult;

Result run(const std::string& command) { return rc::testing::runTool(command); }

const std::string kTools = TOOLS_DIR;
const std::string kTmp = ::testing::TempDir();

std::string emulate(const std::string& world, int scans, const std::string& extra) {
  const std::string bag = kTmp + "/navigation_" + world + ".bag";
  const Result r = rc::testing::emulateBag(kTools, std::string(WORLDS_DIR) + "/" + world + ".yaml",
                                           bag, scans, extra);
  EXPECT_EQ(r.status, 0) << r.output;
  return bag;
}

template <class M>
std::map<uint64_t, boost::shared_ptr<M>> byStamp(rosbag::Bag& bag, const std::string& topic) {
  std::map<uint64_t, boost::shared_ptr<M>> messages;
  for (const auto& m : rosbag::View(bag, rosbag::TopicQuery(topic))) {
    const auto msg = m.instantiate<M>();
    if (msg) messages[msg->header.stamp.toNSec()] = msg;
  }
  return messages;
}

size_t count(rosbag::Bag& bag, const std::string& topic) {
  return rosbag::View(bag, rosbag::TopicQuery(topic)).size();
}

}  // namespace

// The museum's glass cases, mirror wall and metal panels, driven round once on the emulator's
// poses: the cleaned scan against the world.
TEST(ClassifyBagNavigation, TheMuseumCleanedForAnotherSlam) {
  const std::string in = emulate("museum", 3700, "--every 8");
  const std::string out = kTmp + "/navigation_museum_out.bag";
  const Result r = run(kTools + "/classify_bag " + in + " " + out + " --navigation-scan");
  ASSERT_EQ(r.status, 0) << r.output;

  rosbag::Bag in_bag(in), out_bag(out);
  const auto echoes = byStamp<sensor_msgs::MultiEchoLaserScan>(in_bag, "/echoes");
  const auto truth = byStamp<rc::ClassifiedScan>(in_bag, "/ground_truth/classified");
  const auto classified = byStamp<rc::ClassifiedScan>(out_bag, "/postfilter/classified");
  const auto navigation = byStamp<sensor_msgs::LaserScan>(out_bag, "/postfilter/scan");
  ASSERT_EQ(echoes.size(), 463u);
  // One per classified scan, and every scan of the bag was classified.
  EXPECT_EQ(count(out_bag, "/postfilter/scan"), echoes.size());
  ASSERT_EQ(navigation.size(), echoes.size());
  ASSERT_EQ(classified.size(), echoes.size());

  std::vector<rc::GlobalSurface> surfaces;
  for (const auto& m : rosbag::View(out_bag, rosbag::TopicQuery("/postfilter/surfaces"))) {
    const auto msg = m.instantiate<rc::ReflectiveSurfaceArray>();
    for (const auto& s : msg->surfaces) surfaces.push_back(rc::fromSurfaceMsg(s));
  }
  ASSERT_GE(surfaces.size(), 8u);

  const rc::emulator::World world = rc::emulator::loadWorld(WORLDS_DIR "/museum.yaml");
  rc::evaluation::NavigationScore score;
  for (const auto& [stamp, scan] : navigation) {
    const sensor_msgs::MultiEchoLaserScan& source = *echoes.at(stamp);
    // REP-138: the laser's frame and the scan's stamp, geometry and limits.
    ASSERT_EQ(scan->header.frame_id, source.header.frame_id);
    ASSERT_EQ(scan->ranges.size(), source.ranges.size());
    ASSERT_EQ(scan->intensities.size(), source.ranges.size());
    EXPECT_EQ(scan->angle_min, source.angle_min);
    EXPECT_EQ(scan->angle_max, source.angle_max);
    EXPECT_EQ(scan->angle_increment, source.angle_increment);
    EXPECT_EQ(scan->time_increment, source.time_increment);
    EXPECT_EQ(scan->scan_time, source.scan_time);
    EXPECT_EQ(scan->range_min, source.range_min);
    EXPECT_EQ(scan->range_max, source.range_max);

    rc::EchoScan echo_scan;
    std::string error;
    ASSERT_TRUE(rc::fromMultiEchoScan(source, echo_scan, error)) << error;
    rc::NavigationScan unshortened;
    rc::navigationScan(echo_scan, classified.at(stamp)->labels, std::vector<rc::SurfaceLine>(),
                       rc::NavigationScanOptions(), unshortened);
    rc::evaluation::scoreNavigationScan(world, rc::fromPoseMsg(truth.at(stamp)->sensor_pose),
                                        scan->angle_min, scan->angle_increment, scan->ranges,
                                        unshortened.ranges, surfaces, 0.1, score);
  }
  std::printf(
      "navigation scan: %zu of %zu beams onto known glass or specular surfaces stop there "
      "(%.2f %%); %zu of %zu ranges behind a specular surface (%.3f %%); %zu beams shortened, "
      "%zu where no surface is\n",
      score.stopped_at_surface.hits, score.stopped_at_surface.total,
      100 * score.stopped_at_surface.value(), score.behind_specular.hits,
      score.behind_specular.total, 100.0 * score.behind_specular.hits / score.behind_specular.total,
      score.shortened, score.shortened_off_surface);
  EXPECT_GT(score.stopped_at_surface.total, 10000u);
  EXPECT_GE(score.stopped_at_surface.value(), 0.99);
  EXPECT_LE(double(score.behind_specular.hits) / score.behind_specular.total, 0.001);
  EXPECT_GT(score.shortened, 10000u);  // drop-outs and phantoms the surfaces replaced
  EXPECT_EQ(score.shortened_off_surface, 0u);
}

// A topic of one's own; without the option nothing is written.
TEST(ClassifyBagNavigation, TopicAndNone) {
  const std::string in = emulate("drive_by", 200, "");
  const std::string named = kTmp + "/navigation_named.bag", none = kTmp + "/navigation_none.bag";
  Result r = run(kTools + "/classify_bag " + in + " " + named + " --navigation-topic /clean/scan");
  ASSERT_EQ(r.status, 0) << r.output;
  r = run(kTools + "/classify_bag " + in + " " + none);
  ASSERT_EQ(r.status, 0) << r.output;
  rosbag::Bag named_bag(named), none_bag(none);
  EXPECT_EQ(count(named_bag, "/clean/scan"), 200u);
  EXPECT_EQ(count(named_bag, "/postfilter/scan"), 0u);
  EXPECT_EQ(count(none_bag, "/postfilter/scan"), 0u);
  EXPECT_EQ(count(none_bag, "/postfilter/classified"), 200u);
  r = run(kTools + "/classify_bag " + in + " " + none + " --navigation-topic ''");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--navigation-topic needs a topic name"), std::string::npos) << r.output;
}
