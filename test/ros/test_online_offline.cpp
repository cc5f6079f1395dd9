// One chain online and offline: the same bag through replay.launch (the nodelets) and through
// classify_bag (the core's ReflectionChain) gives the same surfaces (material, ends within
// 10 cm), as many as the bag's world holds, and, for the stored scans after the last run, the same
// labels on >= 99.5 % of returns.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_srvs/Trigger.h>
#include <sys/wait.h>

#include <cstdio>
#include <map>
#include <mutex>

#include "reflection_classifier/ClassifiedHistory.h"
#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/ros/history_msg.h"
#include "replay_start.h"
#include "rostest_main.h"

namespace rc = reflection_classifier;

namespace {

double endDistance(const rc::ReflectiveSurface& a, const rc::ReflectiveSurface& b) {
  const auto d = [](const geometry_msgs::Point& p, const geometry_msgs::Point& q) {
    return std::hypot(p.x - q.x, p.y - q.y);
  };
  // Ends in either order.
  return std::min(std::max(d(a.start, b.start), d(a.end, b.end)),
                  std::max(d(a.start, b.end), d(a.end, b.start)));
}

// The online chain's final history and surfaces: the bag played to its end, then a last run.
struct Online {
  rc::ClassifiedHistory::ConstPtr history;
  rc::ReflectiveSurfaceArray::ConstPtr surfaces;
};

Online runOnline() {
  ros::NodeHandle nh;
  std::mutex mutex;
  Online online;
  size_t classified = 0;
  ros::WallTime last_message = ros::WallTime::now(), last_history = last_message;
  // The player waits for a subscriber on every topic of the bag, the truth's too.
  ros::Subscriber truth_sub = nh.subscribe<rc::ClassifiedScan>(
      "ground_truth/classified", 1, [&](const rc::ClassifiedScan::ConstPtr&) { (void)mutex; });
  ros::Subscriber classified_sub = nh.subscribe<rc::ClassifiedScan>(
      "postfilter/classified", 500, [&](const rc::ClassifiedScan::ConstPtr&) {
        std::lock_guard<std::mutex> lock(mutex);
        ++classified;
        last_message = ros::WallTime::now();
      });
  ros::Subscriber history_sub = nh.subscribe<rc::ClassifiedHistory>(
      "postfilter/history", 1, [&](const rc::ClassifiedHistory::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        online.history = msg;
        last_history = ros::WallTime::now();
      });
  ros::Subscriber surfaces_sub = nh.subscribe<rc::ReflectiveSurfaceArray>(
      "postfilter/surfaces", 1, [&](const rc::ReflectiveSurfaceArray::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        online.surfaces = msg;
      });
  EXPECT_TRUE(startPausedPlayback());
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(120.0);
  while (ros::WallTime::now() < deadline) {
    ros::WallDuration(0.2).sleep();
    std::lock_guard<std::mutex> lock(mutex);
    if (classified > 0 && ros::WallTime::now() - last_message > ros::WallDuration(3.0)) break;
  }
  std_srvs::Trigger trigger;
  EXPECT_TRUE(ros::service::call("postfilter/trigger", trigger) && trigger.response.success)
      << trigger.response.message;
  const ros::WallTime asked = ros::WallTime::now();
  // Runs are queued: the last history is the one after which none came for two seconds.
  for (int i = 0; i < 600; ++i) {
    ros::WallDuration(0.1).sleep();
    std::lock_guard<std::mutex> lock(mutex);
    if (online.history && last_history > asked &&
        ros::WallTime::now() - last_history > ros::WallDuration(2.0))
      break;
  }
  std::lock_guard<std::mutex> lock(mutex);
  std::printf("online: %zu scans classified, %zu in the history, %zu surfaces\n", classified,
              online.history ? rc::historyScans(*online.history) : 0,
              online.surfaces ? online.surfaces->surfaces.size() : 0);
  return online;
}

int runCommand(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(OnlineOffline, ReplayAndClassifyBagAgree) {
  ros::NodeHandle pnh("~");
  const std::string bag = pnh.param<std::string>("bag", "");
  const std::string initial_pose = pnh.param<std::string>("initial_pose", "[0, 0, 0]");
  const int expected_surfaces = pnh.param("surfaces", 0);
  const Online online = runOnline();
  ASSERT_TRUE(online.history) << "no history from the online chain";
  ASSERT_TRUE(online.surfaces) << "no surfaces from the online chain";

  const std::string out = ::testing::TempDir() + "/online_offline_out.bag";
  const std::string config = std::string(SOURCE_DIR) + "/config/";
  const std::string command = std::string(TOOLS_DIR) + "/classify_bag " + bag + " " + out +
                              " --map " + ::testing::TempDir() + "/online_offline_map" +
                              " --initial-pose \"" + initial_pose + "\" --params " + config +
                              "prefilter.yaml --params " + config + "postfilter.yaml --params " +
                              config + "tsd_mapper.yaml 2>&1 | tail -5";
  ASSERT_EQ(runCommand(command), 0) << command;

  rosbag::Bag offline(out);
  std::map<uint64_t, rc::ClassifiedScan::ConstPtr> labelled;
  rc::ReflectiveSurfaceArray::ConstPtr surfaces;
  for (const rosbag::MessageInstance& m : rosbag::View(offline)) {
    if (m.getTopic() == "/postfilter/classified") {
      const auto msg = m.instantiate<rc::ClassifiedScan>();
      labelled[msg->header.stamp.toNSec()] = msg;
    } else if (m.getTopic() == "/postfilter/surfaces") {
      surfaces = m.instantiate<rc::ReflectiveSurfaceArray>();
    }
  }
  ASSERT_TRUE(surfaces);

  // Every online surface has an offline twin of the same material with both ends within 10 cm (an
  // end is the outermost return taken onto the surface, so runs at other moments move it by a beam
  // spacing or two at the range it was seen), and no offline surface is left over.
  EXPECT_EQ(online.surfaces->surfaces.size(), static_cast<size_t>(expected_surfaces));
  ASSERT_EQ(online.surfaces->surfaces.size(), surfaces->surfaces.size());
  for (const rc::ReflectiveSurface& s : online.surfaces->surfaces) {
    double best = 1e9;
    const rc::ReflectiveSurface* twin = nullptr;
    for (const rc::ReflectiveSurface& t : surfaces->surfaces) {
      if (endDistance(s, t) < best) best = endDistance(s, t), twin = &t;
    }
    ASSERT_NE(twin, nullptr);
    std::printf("surface %u: material %u online, %u offline; ends %.3f m apart\n", s.id, s.material,
                twin->material, best);
    EXPECT_EQ(s.material, twin->material) << "surface " << s.id;
    EXPECT_LE(best, 0.1) << "surface " << s.id;
  }

  size_t returns = 0, same = 0, matched_scans = 0;
  ASSERT_EQ(rc::historyMsgError(*online.history), "");
  for (size_t i = 0; i < rc::historyScans(*online.history); ++i) {
    const rc::HistoryEntry entry = rc::historyEntry(*online.history, i);
    const auto it = labelled.find(static_cast<uint64_t>(entry.stamp_ns));
    if (it == labelled.end() || it->second->labels.size() != entry.labels.size()) continue;
    ++matched_scans;
    for (size_t k = 0; k < entry.labels.size(); ++k) {
      ++returns;
      same += entry.labels[k] == it->second->labels[k];
    }
  }
  const double agreement = returns ? static_cast<double>(same) / returns : 0.0;
  std::printf("labels: %zu of %zu stored scans matched by stamp, %.4f of %zu returns agree\n",
              matched_scans, rc::historyScans(*online.history), agreement, returns);
  EXPECT_GE(matched_scans, rc::historyScans(*online.history) * 95 / 100);
  EXPECT_GE(agreement, 0.995);
}

int main(int argc, char** argv) { return runRosTests(argc, argv, "test_online_offline"); }
