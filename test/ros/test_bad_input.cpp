// Malformed input to each filter and to the mapper: mismatched arrays, NaN and inf, absurd
// angles, too many echoes, wrong frames, tf missing, poses beyond the map. Each bad message must
// be dropped and counted in its node's diagnostics with the cause named, and the next good scan
// must come out of every node.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/MultiEchoLaserScan.h>
#include <tf2_ros/transform_broadcaster.h>
#include "rostest_main.h"

#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <set>

#include "reflection_classifier/ClassifiedScan.h"

namespace rc = reflection_classifier;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    echoes_pub_ = nh_.advertise<sensor_msgs::MultiEchoLaserScan>("echoes", 10);
    classified_pub_ = nh_.advertise<rc::ClassifiedScan>("prefilter/classified", 10);
    scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("prefilter/scan", 10);
    // Only the pre-filter's output counts, not what this test publishes on the same topic.
    pre_sub_ = nh_.subscribe<rc::ClassifiedScan>(
        "prefilter/classified", 50, [this](const ros::MessageEvent<rc::ClassifiedScan const>& e) {
          pre_out_ += e.getPublisherName() != ros::this_node::getName();
        });
    post_sub_ = nh_.subscribe<rc::ClassifiedScan>("postfilter/classified", 50,
                                                  [this](const rc::ClassifiedScan::ConstPtr& msg) {
                                                    std::lock_guard<std::mutex> lock(mutex_);
                                                    post_stamps_.insert(msg->header.stamp);
                                                    ++post_out_;
                                                  });
    pose_sub_ = nh_.subscribe<geometry_msgs::PoseStamped>(
        "pose", 50, [this](const geometry_msgs::PoseStamped::ConstPtr&) { ++mapper_out_; });
    diagnostics_sub_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 20, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex_);
          for (const auto& status : msg->status)
            for (const auto& kv : status.values) values_[status.name + "/" + kv.key] = kv.value;
        });
    ASSERT_TRUE(waitFor(
        [&] {
          return echoes_pub_.getNumSubscribers() > 0 && classified_pub_.getNumSubscribers() > 1 &&
                 scan_pub_.getNumSubscribers() > 0 && pre_sub_.getNumPublishers() > 1 &&
                 post_sub_.getNumPublishers() > 0 && pose_sub_.getNumPublishers() > 0;
        },
        20.0));
  }

  void TearDown() override {
    pre_sub_.shutdown();
    post_sub_.shutdown();
    pose_sub_.shutdown();
    diagnostics_sub_.shutdown();
  }

  static bool waitFor(const std::function<bool()>& done, double seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (!done() && ros::WallTime::now() < end) ros::WallDuration(0.02).sleep();
    return done();
  }

  // The latest diagnostics value of a task ("Processing" of the pre-filter, "History" of the
  // post-filter, "Mapper"): the nodelets report under the manager's name.
  std::string value(const std::string& status, const std::string& key) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [name, v] : values_)
      if (name.find(status) != std::string::npos && name.find("/" + key) != std::string::npos)
        return v;
    return "";
  }
  long count(const std::string& status, const std::string& key) {
    const std::string v = value(status, key);
    return v.empty() ? -1 : std::stol(v);
  }
  // Waits until the diagnostics counter has grown past `before`.
  bool counted(const std::string& status, const std::string& key, long before) {
    return waitFor([&] { return count(status, key) > before; }, 5.0);
  }

  ros::Time next() { return stamp_ += ros::Duration(0.05); }

  // The odometry pose of the sensor at `stamp`: the robot creeps along x.
  void sendTf(const ros::Time& stamp, double x = std::nan("")) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = stamp;
    t.header.frame_id = "odom";
    t.child_frame_id = "laser";
    t.transform.translation.x = std::isnan(x) ? 0.002 * (stamp - start_).toSec() : x;
    t.transform.rotation.w = 1.0;
    broadcaster_.sendTransform(t);
  }

  // A room 2 to 4 m around, two echoes where a pane would be.
  sensor_msgs::MultiEchoLaserScan goodScan(const ros::Time& stamp) {
    sensor_msgs::MultiEchoLaserScan scan;
    scan.header.stamp = stamp;
    scan.header.frame_id = "laser";
    scan.angle_min = -2.0f;
    scan.angle_increment = 0.01f;
    scan.angle_max = scan.angle_min + 400 * scan.angle_increment;
    scan.range_min = 0.1f;
    scan.range_max = 30.0f;
    for (int i = 0; i <= 400; ++i) {
      const float angle = scan.angle_min + i * scan.angle_increment;
      sensor_msgs::LaserEcho r, intensity;
      r.echoes = {3.0f / std::max(0.5f, std::abs(std::cos(angle)))};
      intensity.echoes = {2500.0f};
      scan.ranges.push_back(r);
      scan.intensities.push_back(intensity);
    }
    return scan;
  }

  // A good scan with its tf through the whole chain: out of the pre-filter, the post-filter and
  // the mapper.
  void expectGoodScanPasses(const std::string& after) {
    const int pre = pre_out_, post = post_out_, mapped = mapper_out_;
    const ros::Time stamp = next();
    sendTf(stamp);
    ros::WallDuration(0.02).sleep();
    echoes_pub_.publish(goodScan(stamp));
    EXPECT_TRUE(
        waitFor([&] { return pre_out_ > pre && post_out_ > post && mapper_out_ > mapped; }, 5.0))
        << "after " << after << ": pre-filter " << pre_out_ - pre << ", post-filter "
        << post_out_ - post << ", mapper " << mapper_out_ - mapped;
  }

  rc::ClassifiedScan classified(const sensor_msgs::MultiEchoLaserScan& scan) {
    rc::ClassifiedScan msg;
    msg.header = scan.header;
    msg.scan = scan;
    size_t returns = 0;
    for (const auto& r : scan.ranges) returns += r.echoes.size();
    msg.labels.assign(returns, 0);
    msg.sensor_pose.orientation.w = 1.0;
    return msg;
  }

  ros::NodeHandle nh_;
  ros::Publisher echoes_pub_, classified_pub_, scan_pub_;
  ros::Subscriber pre_sub_, post_sub_, pose_sub_, diagnostics_sub_;
  tf2_ros::TransformBroadcaster broadcaster_;
  std::atomic<int> pre_out_{0}, post_out_{0}, mapper_out_{0};
  std::mutex mutex_;
  std::map<std::string, std::string> values_;
  std::set<ros::Time> post_stamps_;  // of the post-filter's scans
  ros::Time start_ = ros::Time::now(), stamp_ = ros::Time::now();
};

TEST_F(BadInput, EachBadMessageIsDroppedCountedAndTheNextGoodScanPasses) {
  // A few good scans first: the mapper has its first scan and odometry, diagnostics are up.
  for (int i = 0; i < 5; ++i) expectGoodScanPasses("start");
  ASSERT_TRUE(waitFor(
      [&] {
        return count("Processing", "Scans rejected") >= 0 &&
               count("History", "Rejected scans") >= 0 && count("Mapper", "Scans mapped") >= 0;
      },
      10.0));

  // The pre-filter: each case dropped with its cause.
  struct PreCase {
    const char* what;
    std::function<void(sensor_msgs::MultiEchoLaserScan&)> spoil;
    const char* cause;
  };
  const PreCase pre_cases[] = {
      {"fewer intensities than ranges", [](auto& s) { s.intensities.resize(100); }, "intensities"},
      {"a beam with more intensities", [](auto& s) { s.intensities[7].echoes.push_back(1.0f); },
       "beam 7"},
      {"NaN angle_min", [](auto& s) { s.angle_min = kNaN; }, "not finite"},
      {"inf angle_increment", [](auto& s) { s.angle_increment = kInf; }, "not finite"},
      {"angle_min 1e30", [](auto& s) { s.angle_min = 1e30f; }, "beyond one turn"},
      {"angle_increment 0", [](auto& s) { s.angle_increment = 0.0f; }, "angle_increment is 0"},
      {"beams over 100 turns", [](auto& s) { s.angle_increment = 1.6f; }, "more than one turn"},
      {"17 echoes in a beam",
       [](auto& s) {
         s.ranges[3].echoes.assign(17, 2.0f);
         s.intensities[3].echoes.assign(17, 100.0f);
       },
       "17 echoes"},
  };
  for (const PreCase& c : pre_cases) {
    const long before = count("Processing", "Scans rejected");
    const ros::Time stamp = next();
    sendTf(stamp);
    sensor_msgs::MultiEchoLaserScan bad = goodScan(stamp);
    c.spoil(bad);
    echoes_pub_.publish(bad);
    EXPECT_TRUE(counted("Processing", "Scans rejected", before)) << c.what;
    EXPECT_NE(value("Processing", "Last rejection").find(c.cause), std::string::npos)
        << c.what << ": " << value("Processing", "Last rejection");
    expectGoodScanPasses(c.what);
  }

  // NaN and inf ranges and intensities are readings (REP 117: no return, an error code), not
  // bad messages: the scan goes through and those returns are not measured.
  {
    const ros::Time stamp = next();
    sendTf(stamp);
    sensor_msgs::MultiEchoLaserScan odd = goodScan(stamp);
    for (size_t i = 0; i < odd.ranges.size(); i += 3) {
      odd.ranges[i].echoes = {kNaN, kInf};
      odd.intensities[i].echoes = {kNaN, -kInf};
    }
    const int post = post_out_;
    echoes_pub_.publish(odd);
    EXPECT_TRUE(waitFor([&] { return post_out_ > post; }, 5.0)) << "NaN and inf readings";
  }

  // The post-filter, on its own input.
  {
    const long before = count("History", "Rejected scans");
    const ros::Time stamp = next();
    sendTf(stamp);
    rc::ClassifiedScan bad = classified(goodScan(stamp));
    bad.fixed_frame = "map";  // this scan reaches no mapper, so tf would have no pose for it
    bad.labels.resize(10);
    classified_pub_.publish(bad);
    EXPECT_TRUE(counted("History", "Rejected scans", before)) << "labels of the wrong length";
    EXPECT_NE(value("History", "Last rejection").find("10 labels for 401 returns"),
              std::string::npos)
        << value("History", "Last rejection");
    expectGoodScanPasses("labels of the wrong length");
  }
  {
    // A pose beyond the map's extent, carried by the message in the fixed frame.
    const long before = count("History", "Rejected scans");
    rc::ClassifiedScan bad = classified(goodScan(next()));
    bad.fixed_frame = "map";
    bad.sensor_pose.position.x = 1e18;
    classified_pub_.publish(bad);
    EXPECT_TRUE(counted("History", "Rejected scans", before)) << "pose at 1e18 m";
    EXPECT_NE(value("History", "Last rejection").find("beyond the map's extent"), std::string::npos)
        << value("History", "Last rejection");
    expectGoodScanPasses("pose at 1e18 m");
  }
  {
    // Wrong frames: an empty one at once, an unknown one when tf's queue gives up on it.
    const long before = count("History", "Dropped without pose");
    rc::ClassifiedScan empty = classified(goodScan(next()));
    empty.header.frame_id = "";
    classified_pub_.publish(empty);
    EXPECT_TRUE(counted("History", "Dropped without pose", before)) << "empty frame";
    const long unknown_before = count("History", "Dropped without pose");
    for (int i = 0; i < 7; ++i) {
      rc::ClassifiedScan unknown = classified(goodScan(next()));
      unknown.header.frame_id = "nowhere";
      classified_pub_.publish(unknown);
    }
    EXPECT_TRUE(counted("History", "Dropped without pose", unknown_before))
        << "unknown frame, past the tf queue of 5";
    expectGoodScanPasses("wrong frames");
  }

  // The mapper, on its own input.
  {
    const long before = count("Mapper", "Scans dropped: bad angles, lengths or odometry");
    const ros::Time stamp = next();
    sendTf(stamp);
    sensor_msgs::LaserScan bad;
    bad.header.stamp = stamp;
    bad.header.frame_id = "laser";
    bad.angle_min = -1.0f;
    bad.angle_increment = 0.01f;
    bad.ranges.assign(200, 3.0f);
    bad.intensities.assign(150, 100.0f);
    scan_pub_.publish(bad);
    EXPECT_TRUE(counted("Mapper", "Scans dropped: bad angles, lengths or odometry", before));
    EXPECT_NE(value("Mapper", "Last rejection").find("200 ranges but 150 intensities"),
              std::string::npos)
        << value("Mapper", "Last rejection");
    expectGoodScanPasses("mapper: mismatched intensities");
  }
  {
    // Odometry jumping to 1e18 m: the scan is dropped, the mapper keeps its pose.
    const long before = count("Mapper", "Scans dropped: bad angles, lengths or odometry");
    const ros::Time stamp = next();
    sendTf(stamp, 1e18);
    ros::WallDuration(0.02).sleep();
    sensor_msgs::MultiEchoLaserScan jumped = goodScan(stamp);
    echoes_pub_.publish(jumped);
    EXPECT_TRUE(counted("Mapper", "Scans dropped: bad angles, lengths or odometry", before));
    EXPECT_NE(value("Mapper", "Last rejection").find("odometry: the pose"), std::string::npos)
        << value("Mapper", "Last rejection");
    expectGoodScanPasses("odometry at 1e18 m");
  }
  {
    // tf missing: a scan with no odometry at its stamp is dropped once odometry was seen.
    const long before = count("Mapper", "Scans dropped: odometry missing");
    const long post_before = count("History", "Dropped without pose");
    for (int i = 0; i < 7; ++i) echoes_pub_.publish(goodScan(next() + ros::Duration(100.0)));
    EXPECT_TRUE(counted("Mapper", "Scans dropped: odometry missing", before));
    EXPECT_TRUE(counted("History", "Dropped without pose", post_before));
    stamp_ += ros::Duration(100.0);
    expectGoodScanPasses("tf missing");
  }
  {
    // Odometry later than the mapper's odom_wait: the mapper drops the scan and counts it, but
    // still gives map->odom at its stamp, so that the post-filter poses the scan once its
    // odometry comes, with no later scan's correction to bridge the gap (the last scan of a bag).
    const long before = count("Mapper", "Scans dropped: odometry missing");
    const ros::Time stamp = next();
    echoes_pub_.publish(goodScan(stamp));
    EXPECT_TRUE(counted("Mapper", "Scans dropped: odometry missing", before));
    sendTf(stamp);
    EXPECT_TRUE(waitFor(
        [&] {
          std::lock_guard<std::mutex> lock(mutex_);
          return post_stamps_.count(stamp) > 0;
        },
        3.0))
        << "late odometry";
    expectGoodScanPasses("late odometry");
  }
}

}  // namespace

int main(int argc, char** argv) { return runRosTests(argc, argv, "test_bad_input"); }
