// A robot back in the museum with the surfaces of its first visit: written by the core chain
// over one loop with truth poses (classify_bag's code) before the online chain starts, loaded by
// the PostFilter from ~surfaces_file. From its first scan on, the online chain labels the mirror
// wall's phantoms; save_surfaces writes the surfaces back with the ids they were loaded with.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <algorithm>
#include <map>
#include <mutex>

#include "reflection_classifier/ClassifiedScan.h"
#include "reflection_classifier/chain.h"
#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/evaluation/emulated_drive.h"
#include "reflection_classifier/io/surface_file.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/material.h"
#include "reflection_classifier/ros/conversions.h"
#include "rostest_main.h"

namespace rc = reflection_classifier;

namespace {

std::string surfaces_file, world_file;
rc::SurfacesFile first_visit;
std::string first_visit_error;

// The first visit: one loop of the museum (92 s) through the offline chain with truth poses.
void writeFirstVisit() {
  const rc::emulator::ScannerModel model(rc::emulator::loadWorld(world_file), 3);
  rc::ReflectionChain chain(rc::ChainOptions(), false);
  rc::evaluation::emulateDrive(model, 3700, 2, [&](rc::evaluation::EmulatedScan& s) {
    chain.process(s.scan, s.stamp_ns, s.sensor_pose);
  });
  first_visit.frame_id = "map";
  first_visit.surfaces = chain.finish().surfaces;
  rc::writeSurfacesFile(surfaces_file, first_visit, first_visit_error);
}

struct Truth {
  std::vector<uint8_t> labels;
  std::vector<bool> mirror_wall_phantom;
};

class KnownSurfaces : public ::testing::Test {
 protected:
  void SetUp() override {
    truth_sub_ = nh_.subscribe<rc::ClassifiedScan>(
        "ground_truth/classified", 100,
        [this](const rc::ClassifiedScan::ConstPtr& msg) { addTruth(*msg); });
    classified_sub_ = nh_.subscribe<rc::ClassifiedScan>(
        "postfilter/classified", 100,
        [this](const rc::ClassifiedScan::ConstPtr& msg) { addClassified(*msg); });
  }
  void TearDown() override {
    truth_sub_.shutdown();
    classified_sub_.shutdown();
  }

  // The museum's mirror wall runs along y = 12 between x = 8 and 13: a return the truth calls a
  // mirror phantom whose beam crosses that stretch is one of its phantoms (not one of the
  // aluminium panels' or of a glass case's reflections).
  void addTruth(const rc::ClassifiedScan& msg) {
    const rc::Pose2D pose = rc::fromPoseMsg(msg.sensor_pose);
    Truth truth;
    truth.labels = msg.labels;
    for (size_t b = 0; b < msg.scan.ranges.size(); ++b) {
      const double angle = msg.scan.angle_min + b * msg.scan.angle_increment;
      for (float range : msg.scan.ranges[b].echoes) {
        const Eigen::Vector2d p = pose.apply({range * std::cos(angle), range * std::sin(angle)});
        const size_t k = truth.mirror_wall_phantom.size();
        const Eigen::Vector2d sensor(pose.x, pose.y);
        const double crossing_x =
            sensor.x() + (12.0 - sensor.y()) * (p.x() - sensor.x()) / (p.y() - sensor.y());
        truth.mirror_wall_phantom.push_back(k < msg.labels.size() &&
                                            msg.labels[k] == rc::kMirrorAffected && p.y() > 12.05 &&
                                            crossing_x > 8.0 && crossing_x < 13.0);
      }
    }
    std::lock_guard<std::mutex> lock(mutex_);
    truth_[msg.header.stamp.toNSec()] = std::move(truth);
  }

  void addClassified(const rc::ClassifiedScan& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const uint64_t stamp = msg.header.stamp.toNSec();
    if (first_stamp_ == 0) first_stamp_ = stamp;
    if (stamp > first_stamp_ + 10'000'000'000ull) {
      done_ = true;
      return;
    }
    // The driver stamps a scan when it arrives, the emulator when it sends it.
    constexpr uint64_t kSlack = 10'000'000;
    const auto it = truth_.lower_bound(stamp - kSlack);
    if (it == truth_.end() || it->first > stamp + kSlack ||
        it->second.labels.size() != msg.labels.size()) {
      ++unmatched_;
      return;
    }
    ++matched_;
    for (size_t k = 0; k < msg.labels.size(); ++k) {
      if (!it->second.mirror_wall_phantom[k]) continue;
      ++phantoms_;
      labelled_ += msg.labels[k] == rc::kMirrorAffected;
    }
  }

  ros::NodeHandle nh_;
  ros::Subscriber truth_sub_, classified_sub_;
  std::mutex mutex_;
  std::map<uint64_t, Truth> truth_;
  uint64_t first_stamp_ = 0;
  size_t matched_ = 0, unmatched_ = 0, phantoms_ = 0, labelled_ = 0;
  bool done_ = false;
};

TEST_F(KnownSurfaces, LabelledFromTheFirstScanAndSavedWithTheirIds) {
  ASSERT_TRUE(first_visit_error.empty()) << first_visit_error;
  const auto mirror =
      std::find_if(first_visit.surfaces.begin(), first_visit.surfaces.end(),
                   [](const rc::GlobalSurface& s) { return s.material == rc::Material::kMirror; });
  ASSERT_NE(mirror, first_visit.surfaces.end()) << "the first visit found no mirror";

  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (done_) break;
    }
    ASSERT_LT(ros::WallTime::now(), deadline) << "no 10 s of postfilter/classified";
    ros::WallDuration(0.1).sleep();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  std::printf(
      "first 10 s online: %zu scans matched to the truth (%zu not), %zu of %zu mirror "
      "wall phantoms labelled\n",
      matched_, unmatched_, labelled_, phantoms_);
  EXPECT_GT(matched_, 300u);
  ASSERT_GT(phantoms_, 300u);
  EXPECT_GE(labelled_, 0.98 * phantoms_);

  ros::ServiceClient save = nh_.serviceClient<std_srvs::Trigger>("postfilter/save_surfaces");
  ASSERT_TRUE(save.waitForExistence(ros::Duration(5.0)));
  std_srvs::Trigger call;
  ASSERT_TRUE(save.call(call));
  EXPECT_TRUE(call.response.success) << call.response.message;
  rc::SurfacesFile saved;
  std::vector<std::string> errors;
  ASSERT_TRUE(rc::readSurfacesFile(surfaces_file, saved, errors)) << errors.front();
  EXPECT_EQ(saved.frame_id, "map");
  const auto same = std::find_if(saved.surfaces.begin(), saved.surfaces.end(),
                                 [&](const rc::GlobalSurface& s) { return s.id == mirror->id; });
  ASSERT_NE(same, saved.surfaces.end()) << "the mirror lost its id " << mirror->id;
  EXPECT_EQ(same->material, rc::Material::kMirror);
  // A second visit adds no surface: every saved one is one of the first visit's. Those it did
  // add are named, to tell a duplicate from a spurious one.
  EXPECT_EQ(saved.surfaces.size(), first_visit.surfaces.size());
  for (const rc::GlobalSurface& s : saved.surfaces) {
    const bool known = std::any_of(first_visit.surfaces.begin(), first_visit.surfaces.end(),
                                   [&](const rc::GlobalSurface& f) { return f.id == s.id; });
    if (!known)
      std::printf("added: surface %u (%s) from (%.2f, %.2f) to (%.2f, %.2f), %d observations\n",
                  s.id, rc::materialName(s.material), s.start.x(), s.start.y(), s.end.x(),
                  s.end.y(), s.evidence.observations);
  }
}

}  // namespace

int main(int argc, char** argv) {
  return runRosTests(argc, argv, "test_known_surfaces", [](ros::NodeHandle& pnh) {
    surfaces_file = pnh.param<std::string>("surfaces_file", "");
    world_file = pnh.param<std::string>("world", "");
    writeFirstVisit();
  });
}
