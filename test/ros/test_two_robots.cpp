// Two robots, one world: robot2 starts where only robot1 has been. From the first scans after
// robot1's surfaces reached it (on /shared_surfaces, latched) it labels the mirror robot1 found,
// and after a run of its own once it has passed the mirror (a set it shares on
// /shared_surfaces) both robots' surfaces agree: same material, ends within 10 cm. The test waits
// for these events, not for fixed times: on two loaded cores the latched set can reach robot2 a few
// scans after its driver starts.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <map>
#include <mutex>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/labels.h"
#include "rostest_main.h"

namespace rc = reflection_classifier;

namespace {

class TwoRobots : public ::testing::Test {
 protected:
  void SetUp() override {
    truth_sub_ = nh_.subscribe<rc::ClassifiedScan>(
        "robot2/ground_truth/classified", 100, [this](const rc::ClassifiedScan::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex_);
          truth_[msg->header.stamp.toNSec()] = msg->labels;
          if (msg->sensor_pose.position.x > kPastTheMirror && past_mirror_since_.isZero())
            past_mirror_since_ = ros::Time::now();
        });
    classified_sub_ = nh_.subscribe<rc::ClassifiedScan>(
        "robot2/postfilter/classified", 100,
        [this](const rc::ClassifiedScan::ConstPtr& msg) { addRobot2Scan(*msg); });
    for (int robot : {1, 2})
      surfaces_subs_.push_back(nh_.subscribe<rc::ReflectiveSurfaceArray>(
          "robot" + std::to_string(robot) + "/postfilter/surfaces", 5,
          [this, robot](const rc::ReflectiveSurfaceArray::ConstPtr& msg) {
            std::lock_guard<std::mutex> lock(mutex_);
            surfaces_[robot] = msg;
            // Robot2 republishes its surfaces when another robot's set is merged in.
            if (robot == 2 && !msg->surfaces.empty() && robot2_knows_since_.isZero())
              robot2_knows_since_ = ros::Time::now();
          }));
    shared_sub_ = nh_.subscribe("shared_surfaces", 5, &TwoRobots::onShared, this);
  }
  void TearDown() override {
    truth_sub_.shutdown();
    classified_sub_.shutdown();
    shared_sub_.shutdown();
    surfaces_subs_.clear();
  }

  // A set on /shared_surfaces: robot2's is that of a run of its own, and once robot2 is past
  // the mirror, of a run with its own pass. Earlier runs, with fewer observations than robot1's,
  // keep robot1's ends. (A MessageEvent, not a message pointer, so that the publisher's name
  // comes with it.)
  void onShared(const ros::MessageEvent<const rc::ReflectiveSurfaceArray>& event) {
    if (event.getPublisherName().find("robot2/") == std::string::npos) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (past_mirror_since_.isZero()) return;
    // robot2/postfilter/surfaces carries the same set, but may arrive later.
    surfaces_[2] = event.getConstMessage();
    robot2_ran_ = true;
  }

  // Robot2's first kFirstScans scans matched to the truth: its phantoms, and how many of them
  // its post-filter labelled.
  void addRobot2Scan(const rc::ClassifiedScan& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++robot2_scans_;
    if (robot2_knows_since_.isZero() || msg.header.stamp <= robot2_knows_since_) {
      ++before_shared_;
      return;
    }
    if (matched_ >= kFirstScans) return;
    constexpr uint64_t kSlack = 10'000'000;  // driver and emulator stamp the scan apart
    const uint64_t stamp = msg.header.stamp.toNSec();
    const auto it = truth_.lower_bound(stamp - kSlack);
    if (it == truth_.end() || it->first > stamp + kSlack || it->second.size() != msg.labels.size())
      return;
    size_t missed = 0;
    for (size_t k = 0; k < msg.labels.size(); ++k) {
      if (it->second[k] != rc::kMirrorAffected) continue;
      ++phantoms_;
      labelled_ += msg.labels[k] == rc::kMirrorAffected;
      missed += msg.labels[k] != rc::kMirrorAffected;
    }
    if (missed > 0)
      missed_by_scan_ += " " + std::to_string(matched_) + ":" + std::to_string(missed);
    ++matched_;
  }

  static constexpr size_t kFirstScans = 40;      // the first second of the drive
  static constexpr double kPastTheMirror = 7.0;  // m: the mirror ends at x = 6.2
  ros::NodeHandle nh_;
  ros::Subscriber truth_sub_, classified_sub_, shared_sub_;
  std::vector<ros::Subscriber> surfaces_subs_;
  std::mutex mutex_;
  std::map<uint64_t, std::vector<uint8_t>> truth_;
  std::map<int, rc::ReflectiveSurfaceArray::ConstPtr> surfaces_;
  size_t matched_ = 0, phantoms_ = 0, labelled_ = 0, robot2_scans_ = 0, before_shared_ = 0;
  ros::Time robot2_knows_since_;  // when robot2 first published robot1's surfaces
  ros::Time past_mirror_since_;   // when robot2's sensor first was past the mirror
  bool robot2_ran_ = false;       // robot2 shared the surfaces of a run of its own
  std::string missed_by_scan_;    // "scan:phantoms missed" of robot2's first scans
};

double endDistance(const rc::ReflectiveSurface& a, const rc::ReflectiveSurface& b) {
  const auto d = [](const geometry_msgs::Point& p, const geometry_msgs::Point& q) {
    return std::hypot(p.x - q.x, p.y - q.y);
  };
  return std::min(std::max(d(a.start, b.start), d(a.end, b.end)),
                  std::max(d(a.start, b.end), d(a.end, b.start)));
}

TEST_F(TwoRobots, Robot2LabelsWhatRobot1FoundAndTheyAgree) {
  const auto waitFor = [&](const std::function<bool()>& done, double seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (done()) return true;
      }
      if (ros::WallTime::now() > end) return false;
      ros::WallDuration(0.1).sleep();
    }
  };
  ASSERT_TRUE(waitFor([&] { return matched_ >= kFirstScans; }, 60.0))
      << "robot2 published " << robot2_scans_ << " scans (" << before_shared_
      << " before it had robot1's surfaces), " << matched_ << " matched";
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::printf(
        "robot2: %zu scans before robot1's surfaces reached it; its first %zu scans after: %zu of "
        "%zu phantoms labelled; missed (scan:count):%s\n",
        before_shared_, matched_, labelled_, phantoms_, missed_by_scan_.c_str());
    EXPECT_GT(phantoms_, 200u);
    EXPECT_GE(labelled_, 0.98 * phantoms_);
  }
  // Robot2 drives past the mirror itself and runs (its pass-by trigger); then both robots'
  // surfaces agree.
  ASSERT_TRUE(waitFor([&] { return robot2_ran_; }, 60.0)) << "robot2 shared no run after its pass";
  std::lock_guard<std::mutex> lock(mutex_);
  ASSERT_TRUE(surfaces_[1] && surfaces_[2]);
  size_t typed = 0;
  for (const rc::ReflectiveSurface& one : surfaces_[1]->surfaces) {
    if (one.material == rc::ReflectiveSurface::UNKNOWN) continue;
    ++typed;
    double nearest = 1e9;
    const rc::ReflectiveSurface* match = nullptr;
    for (const rc::ReflectiveSurface& two : surfaces_[2]->surfaces)
      if (endDistance(one, two) < nearest) nearest = endDistance(one, two), match = &two;
    std::printf("robot1 surface %u (material %u): robot2's %u (material %u), ends %.3f m apart\n",
                one.id, one.material, match ? match->id : 0u, match ? match->material : 0u,
                nearest);
    ASSERT_TRUE(match);
    EXPECT_EQ(match->material, one.material);
    EXPECT_LT(nearest, 0.10);
  }
  EXPECT_GE(typed, 1u);
}

}  // namespace

int main(int argc, char** argv) { return runRosTests(argc, argv, "test_two_robots"); }
