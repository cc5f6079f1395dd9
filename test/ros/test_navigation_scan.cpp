// postfilter/scan on the committed museum bag (replay.launch), against the emulator's truth:
// every scan gets one, beams onto the glass and specular surfaces the PostFilter knows stop at
// them, no range lies behind a mirror, no beam is cut short where the world has no surface;
// and an occupancy grid built from postfilter/scan alone, as costmap_2d's obstacle layer builds
// one, has the panes occupied and no phantom cell behind the mirrors, where a grid of the
// first echoes has hundreds.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>

#include <cstdio>
#include <map>
#include <memory>
#include <mutex>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/emulator/world.h"
#include "reflection_classifier/evaluation/navigation_truth.h"
#include "reflection_classifier/evaluation/obstacle_grid.h"
#include "reflection_classifier/navigation_scan.h"
#include "reflection_classifier/ros/conversions.h"
#include "reflection_classifier/ros/topics.h"
#include "replay_start.h"
#include "rostest_main.h"

namespace rc = reflection_classifier;

namespace {

struct Scan {
  sensor_msgs::LaserScan::ConstPtr navigation;
  // The surfaces the PostFilter had published when the scan came: the ones it stopped beams at.
  std::shared_ptr<const std::vector<rc::GlobalSurface>> known;
};

// Everything the chain published while the bag played, by stamp.
struct Recording {
  std::map<uint64_t, Scan> scans;
  std::map<uint64_t, rc::ClassifiedScan::ConstPtr> truth, classified;
  bool played = false;
};

const Recording& recording() {
  static Recording r;
  static std::once_flag once;
  std::call_once(once, [] {
    ros::NodeHandle nh;
    // Static: a callback still running when the subscribers go finds them alive.
    static std::mutex mutex;
    static auto known = std::make_shared<const std::vector<rc::GlobalSurface>>();
    static ros::WallTime last = ros::WallTime::now();
    ros::Subscriber truth_sub = nh.subscribe<rc::ClassifiedScan>(
        rc::topics::kTruthClassified, 500, [&](const rc::ClassifiedScan::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex);
          r.truth[msg->header.stamp.toNSec()] = msg;
        });
    ros::Subscriber classified_sub = nh.subscribe<rc::ClassifiedScan>(
        "postfilter/classified", 500, [&](const rc::ClassifiedScan::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex);
          r.classified[msg->header.stamp.toNSec()] = msg;
        });
    ros::Subscriber surfaces_sub = nh.subscribe<rc::ReflectiveSurfaceArray>(
        rc::topics::kPostFilterSurfaces, 10, [&](const rc::ReflectiveSurfaceArray::ConstPtr& msg) {
          auto surfaces = std::make_shared<std::vector<rc::GlobalSurface>>();
          for (const auto& s : msg->surfaces) surfaces->push_back(rc::fromSurfaceMsg(s));
          std::lock_guard<std::mutex> lock(mutex);
          known = surfaces;
        });
    ros::Subscriber navigation_sub = nh.subscribe<sensor_msgs::LaserScan>(
        rc::topics::kPostFilterScan, 500, [&](const sensor_msgs::LaserScan::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex);
          r.scans[msg->header.stamp.toNSec()] = {msg, known};
          last = ros::WallTime::now();
        });
    if (!startPausedPlayback()) return;
    // The bag has ended when nothing came for three seconds after the first scan.
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(150.0);
    while (ros::WallTime::now() < deadline) {
      ros::WallDuration(0.2).sleep();
      std::lock_guard<std::mutex> lock(mutex);
      if (!r.scans.empty() && ros::WallTime::now() - last > ros::WallDuration(3.0)) break;
    }
    std::lock_guard<std::mutex> lock(mutex);
    r.played = true;
  });
  return r;
}

const rc::emulator::World& world() {
  static const rc::emulator::World w = rc::emulator::loadWorld(WORLDS_DIR "/museum.yaml");
  return w;
}

TEST(NavigationScan, StopsAtKnownSurfacesAndNeverBehindAMirror) {
  const Recording& r = recording();
  ASSERT_TRUE(r.played) << "the chain did not come up";
  const int scans = ros::NodeHandle("~").param("scans", 0);
  std::printf("navigation scan: %zu scans of %d, %zu truth, %zu classified\n", r.scans.size(),
              scans, r.truth.size(), r.classified.size());
  // At the scan rate: one for every scan the PostFilter classified.
  EXPECT_EQ(static_cast<int>(r.scans.size()), scans);
  EXPECT_EQ(r.scans.size(), r.classified.size());

  rc::evaluation::NavigationScore score;
  size_t scored = 0, with_surfaces = 0;
  for (const auto& [stamp, scan] : r.scans) {
    const auto truth = r.truth.find(stamp);
    const auto classified = r.classified.find(stamp);
    if (truth == r.truth.end() || classified == r.classified.end()) continue;
    const sensor_msgs::LaserScan& nav = *scan.navigation;
    // REP-138: the laser's frame and the scan's stamp, angles, timing and limits.
    const sensor_msgs::MultiEchoLaserScan& source = classified->second->scan;
    ASSERT_EQ(nav.header.frame_id, source.header.frame_id);
    ASSERT_EQ(nav.ranges.size(), source.ranges.size());
    EXPECT_EQ(nav.angle_min, source.angle_min);
    EXPECT_EQ(nav.angle_increment, source.angle_increment);
    EXPECT_EQ(nav.time_increment, source.time_increment);
    EXPECT_EQ(nav.scan_time, source.scan_time);
    EXPECT_EQ(nav.range_min, source.range_min);
    EXPECT_EQ(nav.range_max, source.range_max);
    // The first real returns of the scan, which only a surface may shorten.
    rc::EchoScan echoes;
    std::string error;
    ASSERT_TRUE(rc::fromMultiEchoScan(source, echoes, error)) << error;
    rc::NavigationScan unshortened;
    rc::navigationScan(echoes, classified->second->labels, std::vector<rc::SurfaceLine>(),
                       rc::NavigationScanOptions(), unshortened);
    rc::evaluation::scoreNavigationScan(world(), rc::fromPoseMsg(truth->second->sensor_pose),
                                        nav.angle_min, nav.angle_increment, nav.ranges,
                                        unshortened.ranges, *scan.known, 0.1, score);
    ++scored;
    with_surfaces += !scan.known->empty();
  }
  std::printf(
      "navigation scan: %zu scans scored, %zu with known surfaces; %zu of %zu beams onto known "
      "glass or specular surfaces stop there (%.2f %%); %zu of %zu ranges behind a specular "
      "surface (%.3f %%); %zu beams shortened by a surface, %zu where the world has none\n",
      scored, with_surfaces, score.stopped_at_surface.hits, score.stopped_at_surface.total,
      100 * score.stopped_at_surface.value(), score.behind_specular.hits,
      score.behind_specular.total,
      100.0 * score.behind_specular.hits / std::max<size_t>(score.behind_specular.total, 1),
      score.shortened, score.shortened_off_surface);
  EXPECT_GE(scored, r.scans.size() * 99 / 100);
  EXPECT_GT(score.stopped_at_surface.total, 10000u);
  EXPECT_GE(score.stopped_at_surface.value(), 0.99);
  EXPECT_LE(double(score.behind_specular.hits) / score.behind_specular.total, 0.001);
  EXPECT_EQ(score.shortened_off_surface, 0u);
}

// costmap_2d's obstacle layer with inf_is_valid on 5 cm cells, placed as tf places the scans
// (the mapper's poses, which the PostFilter's labelled scans carry). As a local costmap (5 m):
// after each scan, the points of the panes its sensor sees directly are occupied. Over the
// whole drive (20 m): no cell behind a mirror was ever marked.
TEST(NavigationScan, AnObstacleLayerFromItHasThePanesAndNoPhantom) {
  namespace ev = rc::evaluation;
  const Recording& r = recording();
  ASSERT_TRUE(r.played) << "the chain did not come up";
  const Eigen::Vector2d min(-2.0, -2.0), max(22.0, 14.0);  // the museum and 2 m around it
  ev::ObstacleRanges local, global;
  local.obstacle_range = local.raytrace_range = 5.0;
  // The navigation scan, and the first echoes a single-echo driver would give.
  ev::ObstacleGrid nav_local(0.05, min, max), raw_local(0.05, min, max);
  ev::ObstacleGrid nav_global(0.05, min, max), raw_global(0.05, min, max);
  const std::vector<ev::SurfacePoint> panes = ev::surfacePoints(world(), false, true, 0.1, 0.05);
  ev::TruthShare nav_panes, raw_panes;
  std::vector<Eigen::Vector2d> sensors;
  for (const auto& [stamp, scan] : r.scans) {
    const auto classified = r.classified.find(stamp);
    const auto truth = r.truth.find(stamp);
    if (classified == r.classified.end() || truth == r.truth.end()) continue;
    const rc::Pose2D pose = rc::fromPoseMsg(classified->second->sensor_pose);
    sensors.push_back(pose.translation());
    const sensor_msgs::LaserScan& nav = *scan.navigation;
    sensor_msgs::LaserScan first;
    rc::toLaserScan(classified->second->scan, rc::EchoSelection::kFirst, first);
    const auto add = [&](ev::ObstacleGrid& grid, const ev::ObstacleRanges& limits,
                         const sensor_msgs::LaserScan& s) {
      grid.addScan(pose, s.angle_min, s.angle_increment, s.ranges, s.range_min, s.range_max,
                   limits);
    };
    add(nav_local, local, nav);
    add(nav_global, global, nav);
    add(raw_local, local, first);
    add(raw_global, global, first);
    // What the sensor sees of the panes, from where it truly is; 20 cm inside the range, where
    // the end cells of beams beyond it are cleared and not marked.
    const rc::Pose2D true_pose = rc::fromPoseMsg(truth->second->sensor_pose);
    for (const ev::SurfacePoint& p : panes) {
      if (!ev::seesDirectly(world(), true_pose, nav.angle_min, nav.angle_max, p,
                            local.obstacle_range - 0.2, 0.26))
        continue;
      nav_panes.add(nav_local.occupiedNear(p.point, 1));
      raw_panes.add(raw_local.occupiedNear(p.point, 1));
    }
  }
  ASSERT_GT(sensors.size(), 100u);
  const size_t nav_phantoms = ev::phantomCells(nav_global.markedCells(), world(), sensors, 0.1);
  const size_t raw_phantoms = ev::phantomCells(raw_global.markedCells(), world(), sensors, 0.1);
  std::printf(
      "obstacle layer: pane points in view occupied %.2f %% of %zu (first echoes %.2f %%); "
      "cells ever marked behind mirrors %zu of %zu (first echoes %zu of %zu)\n",
      100 * nav_panes.value(), nav_panes.total, 100 * raw_panes.value(), nav_phantoms,
      nav_global.markedCells().size(), raw_phantoms, raw_global.markedCells().size());
  EXPECT_GT(nav_panes.total, 5000u);
  EXPECT_GE(nav_panes.value(), 0.99);
  EXPECT_EQ(nav_phantoms, 0u);
  // The check sees what it is meant to: the first echoes leave phantoms and holes in panes.
  EXPECT_GT(raw_phantoms, 20u);
  EXPECT_LT(raw_panes.value(), nav_panes.value() - 0.05);
}

}  // namespace

int main(int argc, char** argv) { return runRosTests(argc, argv, "test_navigation_scan"); }
