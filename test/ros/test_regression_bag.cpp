// Regression of the whole chain on a committed emulator bag (replay.launch): every stage's
// output against the bag's truth, compared with golden metrics within tolerances
// (test/bags/WORLD.yaml). A change that moves a metric on purpose updates the golden file.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <string>

#include "reflection_classifier/ClassifiedHistory.h"
#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/evaluation/label_scores.h"
#include "reflection_classifier/evaluation/trajectory_error.h"
#include "reflection_classifier/evaluation/world_truth.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/ros/history_msg.h"
#include "replay_start.h"
#include "rostest_main.h"

namespace rc = reflection_classifier;

namespace {

// Golden value and tolerance: ~golden/NAME is [value, tolerance].
void expectGolden(const std::string& name, double measured) {
  std::vector<double> golden;
  ASSERT_TRUE(ros::NodeHandle("~golden").getParam(name, golden) && golden.size() == 2)
      << "no [value, tolerance] for " << name;
  std::printf("regression: %-24s %10.4f  (golden %.4f +- %.4f)\n", name.c_str(), measured,
              golden[0], golden[1]);
  EXPECT_NEAR(measured, golden[0], golden[1]) << name;
}

TEST(RegressionBag, ChainMatchesTheGoldenMetrics) {
  ros::NodeHandle nh;
  std::mutex mutex;
  std::map<uint64_t, rc::ClassifiedScan::ConstPtr> truth;  // by stamp
  std::map<uint64_t, geometry_msgs::Pose> poses;
  rc::evaluation::TruthShare precision, recall;
  size_t prefiltered = 0, postfiltered = 0;
  std::set<uint64_t> prefiltered_stamps;
  rc::ClassifiedHistory::ConstPtr history;
  rc::ReflectiveSurfaceArray::ConstPtr surfaces;
  ros::WallTime last_message = ros::WallTime::now();
  ros::Subscriber truth_sub = nh.subscribe<rc::ClassifiedScan>(
      "ground_truth/classified", 500, [&](const rc::ClassifiedScan::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        truth[msg->header.stamp.toNSec()] = msg;
      });
  // The pre-filter's labels arrive after the truth of the same scan (the bag plays the truth
  // right after the echoes, the pre-filter needs a moment).
  ros::Subscriber prefilter_sub = nh.subscribe<rc::ClassifiedScan>(
      "prefilter/classified", 500, [&](const rc::ClassifiedScan::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        ++prefiltered;
        prefiltered_stamps.insert(msg->header.stamp.toNSec());
        last_message = ros::WallTime::now();
        const auto it = truth.find(msg->header.stamp.toNSec());
        if (it == truth.end() || it->second->labels.size() != msg->labels.size()) return;
        for (size_t k = 0; k < msg->labels.size(); ++k) {
          const uint8_t t = it->second->labels[k];
          const bool reflective = rc::isSurfaceLabel(t) || rc::isAffectedLabel(t);
          const bool predicted =
              rc::isSurfaceLabel(msg->labels[k]) || rc::isAffectedLabel(msg->labels[k]);
          if (predicted) precision.add(reflective);
          if (reflective) recall.add(predicted);
        }
      });
  ros::Subscriber postfilter_sub = nh.subscribe<rc::ClassifiedScan>(
      "postfilter/classified", 500, [&](const rc::ClassifiedScan::ConstPtr&) {
        std::lock_guard<std::mutex> lock(mutex);
        ++postfiltered;
      });
  ros::Subscriber pose_sub = nh.subscribe<geometry_msgs::PoseStamped>(
      "pose", 500, [&](const geometry_msgs::PoseStamped::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        poses[msg->header.stamp.toNSec()] = msg->pose;
      });
  ros::Subscriber history_sub = nh.subscribe<rc::ClassifiedHistory>(
      "postfilter/history", 1, [&](const rc::ClassifiedHistory::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        history = msg;
      });
  // The mapper's counts of the scans it dropped, and why (its "Mapper" diagnostics), and the
  // post-filter's ("History"), printed so that a failing run names where a scan was lost.
  std::map<std::string, std::string> mapper_status, history_status;
  ros::Subscriber diagnostics_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 50, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        const auto endsWith = [](const std::string& name, const std::string& suffix) {
          return name.size() >= suffix.size() &&
                 name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
        };
        for (const auto& status : msg->status) {
          auto* values = endsWith(status.name, ": Mapper")    ? &mapper_status
                         : endsWith(status.name, ": History") ? &history_status
                                                              : nullptr;
          if (values)
            for (const auto& kv : status.values) (*values)[kv.key] = kv.value;
        }
      });
  ros::Subscriber surfaces_sub = nh.subscribe<rc::ReflectiveSurfaceArray>(
      "postfilter/surfaces", 1, [&](const rc::ReflectiveSurfaceArray::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        surfaces = msg;
      });

  ASSERT_TRUE(startPausedPlayback());
  // The bag has ended when nothing came for three seconds after the first scan.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(150.0);
  while (ros::WallTime::now() < deadline) {
    ros::WallDuration(0.2).sleep();
    std::lock_guard<std::mutex> lock(mutex);
    if (prefiltered > 0 && ros::WallTime::now() - last_message > ros::WallDuration(3.0)) break;
  }
  // A last run over the whole history: its labels are the final ones.
  {
    std::lock_guard<std::mutex> lock(mutex);
    history.reset();
  }
  std_srvs::Trigger trigger;
  ASSERT_TRUE(ros::service::call("postfilter/trigger", trigger));
  ASSERT_TRUE(trigger.response.success) << trigger.response.message;
  for (int i = 0; i < 300; ++i) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (history) break;
    }
    ros::WallDuration(0.1).sleep();
  }

  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_TRUE(history) << "no post-filter history after the trigger";
  ASSERT_TRUE(surfaces);
  const int scans = ros::NodeHandle("~").param("scans", 0);
  std::printf(
      "regression: %zu truth scans, %zu pre-filtered, %zu post-filtered, %zu poses, "
      "%zu in the history\n",
      truth.size(), prefiltered, postfiltered, poses.size(), rc::historyScans(*history));
  // Every stage saw every scan of the bag.
  size_t index = 0;
  for (const auto& entry : truth) {
    if (!prefiltered_stamps.count(entry.first))
      std::printf("regression: scan %zu of the bag (%.3f s) was not pre-filtered\n", index,
                  entry.first * 1e-9);
    ++index;
  }
  for (const auto* values : {&mapper_status, &history_status})
    for (const auto& [key, value] : *values)
      std::printf("regression: %s: %s: %s\n", values == &mapper_status ? "mapper" : "post-filter",
                  key.c_str(), value.c_str());
  EXPECT_EQ(static_cast<int>(truth.size()), scans);
  EXPECT_EQ(static_cast<int>(prefiltered), scans);
  EXPECT_EQ(static_cast<int>(postfiltered), scans);
  // The mapper may drop a scan at 3x under a full CI's load (its odometry not yet in tf): never
  // silently. Every scan has a pose or a counted drop, and drops stay rare.
  size_t mapper_dropped = 0;
  for (const auto& [key, value] : mapper_status)
    if (key.rfind("Scans dropped:", 0) == 0)
      mapper_dropped += std::strtoul(value.c_str(), nullptr, 10);
  std::printf("regression: the mapper counted %zu dropped scans\n", mapper_dropped);
  EXPECT_FALSE(mapper_status.empty()) << "no Mapper diagnostics";
  EXPECT_EQ(static_cast<int>(poses.size() + mapper_dropped), scans);
  EXPECT_LE(mapper_dropped, 2u);

  // Final labels against the truth, return by return.
  rc::evaluation::LabelScores scores;
  size_t compared = 0;
  ASSERT_EQ(rc::historyMsgError(*history), "");
  for (size_t i = 0; i < rc::historyScans(*history); ++i) {
    const rc::HistoryEntry entry = rc::historyEntry(*history, i);
    const auto it = truth.find(static_cast<uint64_t>(entry.stamp_ns));
    if (it == truth.end()) continue;
    compared += scores.add(it->second->labels, entry.labels, entry.scan.ranges);
  }
  EXPECT_GE(compared, rc::historyScans(*history) * 9 / 10);

  // The mapper's sensor pose against the truth (the launch aligns the map with the world).
  rc::evaluation::TrajectoryError trajectory;
  for (const auto& entry : truth) {
    const auto it = poses.find(entry.first);
    if (it == poses.end()) continue;
    const geometry_msgs::Point &p = it->second.position, &t = entry.second->sensor_pose.position;
    trajectory.add({p.x, p.y, 0.0}, {t.x, t.y, 0.0});
  }
  ASSERT_GT(trajectory.poses(), 0u);

  size_t materials[4] = {0, 0, 0, 0};
  for (const auto& s : surfaces->surfaces) {
    ++materials[s.material < 4 ? s.material : 0];
    std::printf(
        "regression: surface %u material %u (%.0f %%) (%.2f, %.2f) - (%.2f, %.2f) I2/I1 %.2f "
        "reflection fit %.2f\n",
        s.id, s.material, 100.0 * s.confidence, s.start.x, s.start.y, s.end.x, s.end.y,
        s.intensity_factor, s.reflection_fit);
  }

  expectGolden("prefilter_precision", precision.value());
  expectGolden("prefilter_recall", recall.value());
  expectGolden("phantoms_removed", scores.phantoms_removed.value());
  expectGolden("behind_glass_kept", scores.behind_glass_kept.value());
  expectGolden("valid_kept", scores.valid_kept.value());
  expectGolden("surfaces_kept", scores.surfaces_kept.value());
  expectGolden("trajectory_rms", trajectory.rms());
  expectGolden("trajectory_largest_error", trajectory.largest());
  expectGolden("mirror_surfaces", materials[rc::ReflectiveSurface::MIRROR]);
  expectGolden("glass_surfaces", materials[rc::ReflectiveSurface::GLASS]);
  expectGolden("metal_surfaces", materials[rc::ReflectiveSurface::METAL]);
  expectGolden("unknown_surfaces", materials[rc::ReflectiveSurface::UNKNOWN]);
}

}  // namespace

int main(int argc, char** argv) { return runRosTests(argc, argv, "test_regression_bag"); }
