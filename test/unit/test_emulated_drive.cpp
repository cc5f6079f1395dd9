// The emulated drive: the emulator's scans converted for the core, with their truth, stamps at the
// scan period and the poses of the trajectory.
#include "reflection_classifier/evaluation/emulated_drive.h"

#include <gtest/gtest.h>

#include <vector>

#include "room_world.h"

namespace rc = reflection_classifier;
namespace ev = reflection_classifier::evaluation;

TEST(EmulatedDrive, ScansWithTheirTruthAtTheScanPeriod) {
  const rc::emulator::ScannerModel model(rc::emulator::parseWorld(rc::testing::kRoom, "room.yaml"),
                                         1);
  std::vector<uint64_t> indices;
  ev::emulateDrive(model, 7, 3, [&](ev::EmulatedScan& s) {
    indices.push_back(s.index);
    EXPECT_EQ(s.stamp_ns, static_cast<int64_t>(s.index) * 25000000);
    EXPECT_GT(s.scan.beams(), 1000u);
    EXPECT_EQ(s.truth.size(), s.scan.returns());
    EXPECT_EQ(s.truth_surfaces.size(), s.scan.returns());
  });
  EXPECT_EQ(indices, (std::vector<uint64_t>{0, 3, 6}));
  // One scan alone is the drive's scan; the truth pose is the trajectory's.
  rc::emulator::SimulatedScan simulated;
  model.scan(3, simulated);
  const ev::EmulatedScan third = ev::emulateScan(model, 3);
  EXPECT_EQ(third.scan.ranges.size(), simulated.labels.size());
  EXPECT_EQ(third.truth, simulated.labels);
  EXPECT_DOUBLE_EQ(third.sensor_pose.x, simulated.sensor_pose.x);
  // From a pose of its own: that pose's scan.
  const ev::EmulatedScan from = ev::emulateScanFrom(model, {3.0, 1.0, 0.0}, 4);
  EXPECT_DOUBLE_EQ(from.sensor_pose.x, 3.0);
  EXPECT_EQ(from.truth.size(), from.scan.returns());
}
