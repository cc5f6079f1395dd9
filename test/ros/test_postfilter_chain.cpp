// The whole chain on drive_by_mirror: the pass-by trigger finds the mirror, its phantoms are
// relabelled, the trigger service starts another run, every output is published; a threshold
// changed through dynamic_reconfigure decides the next run.
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>

#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include "rostest_main.h"

#include <atomic>
#include <mutex>

#include "reflection_classifier/ClassifiedHistory.h"
#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/ReflectiveSurfaceArray.h"
#include "reflection_classifier/labels.h"

namespace rc = reflection_classifier;

namespace {

class PostFilterChain : public ::testing::Test {
 protected:
  void SetUp() override {
    surfaces_sub_ = nh_.subscribe<rc::ReflectiveSurfaceArray>(
        "postfilter/surfaces", 5, [this](const rc::ReflectiveSurfaceArray::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex_);
          surfaces_ = msg;
          ++surface_messages_;
        });
    classified_sub_ = nh_.subscribe<rc::ClassifiedScan>(
        "postfilter/classified", 50, [this](const rc::ClassifiedScan::ConstPtr& msg) {
          ++classified_;
          for (uint8_t l : msg->labels) mirror_affected_ += l == rc::kMirrorAffected;
        });
    history_sub_ = nh_.subscribe<rc::ClassifiedHistory>(
        "postfilter/history", 1, [this](const rc::ClassifiedHistory::ConstPtr& msg) {
          history_scans_ = static_cast<int>(msg->stamps.size());
        });
    layer_sub_ = nh_.subscribe<sensor_msgs::PointCloud2>(
        "postfilter/mirror_affected", 1, [this](const sensor_msgs::PointCloud2::ConstPtr& msg) {
          layer_points_ = static_cast<int>(msg->width * msg->height);
        });
  }

  // Subscriptions end before the members their callbacks use are destroyed.
  void TearDown() override {
    surfaces_sub_.shutdown();
    classified_sub_.shutdown();
    history_sub_.shutdown();
    layer_sub_.shutdown();
  }

  // Calls postfilter/trigger until a run starts (the service refuses while one is in progress)
  // and waits for its surfaces.
  bool runAgain() {
    ros::ServiceClient trigger = nh_.serviceClient<std_srvs::Trigger>("postfilter/trigger");
    if (!trigger.waitForExistence(ros::Duration(5.0))) return false;
    const int before = surface_messages_;
    std_srvs::Trigger call;
    const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(10.0);
    do {
      if (!trigger.call(call)) return false;
      if (!call.response.success) ros::WallDuration(0.2).sleep();
    } while (!call.response.success && ros::WallTime::now() < give_up);
    if (!call.response.success) return false;
    const ros::WallTime again = ros::WallTime::now() + ros::WallDuration(20.0);
    while (ros::WallTime::now() < again && surface_messages_ == before)
      ros::WallDuration(0.1).sleep();
    return surface_messages_ > before;
  }

  // Material of the surface on the sample (5.0 .. 6.2 m on y = 0), 255 when none.
  int sampleMaterial() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!surfaces_) return 255;
    for (const auto& s : surfaces_->surfaces) {
      const double mid_x = 0.5 * (s.start.x + s.end.x);
      if (std::abs(s.start.y) < 0.05 && std::abs(s.end.y) < 0.05 && mid_x > 5.0 && mid_x < 6.2)
        return s.material;
    }
    return 255;
  }

  ros::NodeHandle nh_;
  ros::Subscriber surfaces_sub_, classified_sub_, history_sub_, layer_sub_;
  std::mutex mutex_;
  rc::ReflectiveSurfaceArray::ConstPtr surfaces_;
  std::atomic<int> surface_messages_{0}, classified_{0}, history_scans_{0}, layer_points_{0};
  std::atomic<long> mirror_affected_{0};
};

TEST_F(PostFilterChain, PassByFindsTheMirror) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::WallTime::now() < deadline && surface_messages_ == 0) ros::WallDuration(0.1).sleep();
  ASSERT_GT(surface_messages_.load(), 0) << "no classification run within 60 s";
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSERT_TRUE(surfaces_);
    bool found = false;
    for (const auto& s : surfaces_->surfaces) {
      std::printf(
          "surface %u (%.2f, %.2f)-(%.2f, %.2f) material %u confidence %.2f f %.2f fit %.2f\n",
          s.id, s.start.x, s.start.y, s.end.x, s.end.y, s.material, s.confidence,
          s.intensity_factor, s.reflection_fit);
      const double mid_x = 0.5 * (s.start.x + s.end.x);
      if (std::abs(s.start.y) < 0.05 && std::abs(s.end.y) < 0.05 && mid_x > 5.0 && mid_x < 6.2 &&
          s.material == rc::ReflectiveSurface::MIRROR && s.confidence > 0.5)
        found = true;
    }
    EXPECT_TRUE(found) << "no MIRROR surface on the sample (5.0 .. 6.2, 0)";
  }
  EXPECT_TRUE(runAgain()) << "the trigger service started no run";
  EXPECT_GT(classified_.load(), 100);
  EXPECT_GT(layer_points_.load(), 50);
  EXPECT_GT(history_scans_.load(), 20);
  std::printf(
      "classified %d scans, %ld MIRROR_AFFECTED returns, history %d scans, %d phantom layer "
      "points\n",
      classified_.load(), mirror_affected_.load(), history_scans_.load(), layer_points_.load());
}

// The mirror's first returns leave about 0.37 about their law (metal's leave the intensity
// noise): with metal_law_residual raised above it, live, the next run calls the same surface
// metal; back at the default, a mirror again.
TEST_F(PostFilterChain, ReconfiguredMetalLawDecidesTheNextRun) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::WallTime::now() < deadline && surface_messages_ == 0) ros::WallDuration(0.1).sleep();
  ASSERT_GT(surface_messages_.load(), 0) << "no classification run within 60 s";
  ros::ServiceClient reconfigure =
      nh_.serviceClient<dynamic_reconfigure::Reconfigure>("postfilter/set_parameters");
  ASSERT_TRUE(reconfigure.waitForExistence(ros::Duration(5.0)));
  const auto setMetalLaw = [&](double value) {
    dynamic_reconfigure::Reconfigure call;
    dynamic_reconfigure::DoubleParameter parameter;
    parameter.name = "metal_law_residual";
    parameter.value = value;
    call.request.config.doubles.push_back(parameter);
    if (!reconfigure.call(call)) return -1.0;
    for (const auto& d : call.response.config.doubles)
      if (d.name == "metal_law_residual") return d.value;
    return -1.0;
  };
  EXPECT_DOUBLE_EQ(setMetalLaw(1.5), 1.5);
  ASSERT_TRUE(runAgain());
  EXPECT_EQ(sampleMaterial(), rc::ReflectiveSurface::METAL);
  // Out of range (0 .. 10): clamped by dynamic_reconfigure, not taken as it is.
  EXPECT_DOUBLE_EQ(setMetalLaw(50.0), 10.0);
  EXPECT_DOUBLE_EQ(setMetalLaw(0.1), 0.1);
  ASSERT_TRUE(runAgain());
  EXPECT_EQ(sampleMaterial(), rc::ReflectiveSurface::MIRROR);
}

}  // namespace

int main(int argc, char** argv) { return runRosTests(argc, argv, "test_postfilter_chain"); }
