// The mapper's localization mode: on the museum map of a first drive, a second drive (other
// noise) is tracked against the truth without changing the map; a start pose 0.5 m off is
// reported as lost while the fits pull it onto the map.
#include "reflection_classifier/tsd_mapper.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>

#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/evaluation/emulated_drive.h"
#include "reflection_classifier/evaluation/trajectory_error.h"
#include "reflection_classifier/occupancy_map.h"
#include "reflection_classifier/prefilter.h"

namespace rc = reflection_classifier;

namespace {

constexpr uint64_t kLoop = 3700;  // scans of one museum loop (92 s)
// Scans that never reach the mapper: 1.6 s of a sensor reconnecting while the robot walks on.
constexpr uint64_t kGapBegin = 900, kGapEnd = 964;

struct Drive {
  double rms = 0.0;
  int registered = 0, lost = 0, scans = 0;
  int first_lost = -1;      // scan index of the first lost report
  double last_error = 0.0;  // m, at the last scan
};

// `scans` scans of the museum (scanner noise `seed`) through `mapper`, against the truth.
// With `odometry` the mapper predicts from the true motion between scans, its translation
// `odometry_scale_error` too long and turning `odometry_turn_per_metre` rad less per metre.
// With `stamped` the mapper is given each scan's stamp; the scans [gap_begin, gap_end) never
// reach it (a sensor reconnecting), and `receipt` (when given) turns scan `index`'s stamp into
// the one it is given (a driver stamping on receipt); the odometry is then the truth at that
// stamp, as tf would give it.
using Receipt = std::function<int64_t(uint64_t index, int64_t stamp_ns)>;
Drive drive(rc::TsdMapperCore& mapper, int seed, uint64_t scans, bool start_at_truth,
            bool odometry = false, double odometry_scale_error = 0.0,
            double odometry_turn_per_metre = 0.0, bool stamped = false, uint64_t gap_begin = 0,
            uint64_t gap_end = 0, const Receipt& receipt = nullptr) {
  rc::Pose2D previous_truth;
  const rc::emulator::ScannerModel model(
      rc::emulator::loadWorld(std::string(WORLDS_DIR) + "/museum.yaml"), seed);
  rc::PreFilter prefilter;
  rc::PreFilterResult labels;
  Drive out;
  rc::evaluation::TrajectoryError trajectory;
  rc::evaluation::emulateDrive(model, scans, 1, [&](rc::evaluation::EmulatedScan& s) {
    if (s.index >= gap_begin && s.index < gap_end) return;
    prefilter.process(s.scan, labels);
    if (s.index == 0 && start_at_truth) mapper.reset(s.sensor_pose);
    const int64_t stamp_ns = receipt ? receipt(s.index, s.stamp_ns) : s.stamp_ns;
    // The odometry tf holds at the scan's stamp: the truth then, which is the scan's own pose
    // unless the stamp was taken on receipt of a scan delivered late.
    const rc::Pose2D odometry_truth =
        receipt ? model.sensorPoseOf(model.basePoseAt(static_cast<double>(stamp_ns) * 1e-9))
                : s.sensor_pose;
    std::optional<rc::Pose2D> delta;
    if (odometry && s.index > 0) {
      delta = previous_truth.inverse().compose(odometry_truth);
      delta->x *= 1.0 + odometry_scale_error;
      delta->y *= 1.0 + odometry_scale_error;
      delta->yaw -= odometry_turn_per_metre * delta->translation().norm();
    }
    previous_truth = odometry_truth;
    const rc::MapperUpdate update =
        mapper.addScan(rc::mappingScan(s.scan, labels.labels), delta,
                       stamped ? std::optional<int64_t>(stamp_ns) : std::nullopt);
    out.last_error = trajectory.add(update.pose, s.sensor_pose);
    out.registered += update.registered;
    out.lost += update.lost;
    if (update.lost && out.first_lost < 0) out.first_lost = static_cast<int>(s.index);
  });
  out.scans = static_cast<int>(trajectory.poses());
  out.rms = trajectory.rms();
  return out;
}

// Tracked the whole way: never lost, within 3 cm RMS and 5 cm at the end.
void expectTracked(const Drive& d) {
  EXPECT_EQ(d.lost, 0);
  EXPECT_LT(d.rms, 0.03);
  EXPECT_LT(d.last_error, 0.05);
}

// Stamps on receipt of a stream whose every `every`-th scan is held back `delay_ns`: the scans
// queued behind it arrive right after it, a microsecond apart.
Receipt heldBackEvery(uint64_t every, int64_t delay_ns = 300000000) {
  return [every, delay_ns, received = int64_t{0}](uint64_t index, int64_t stamp_ns) mutable {
    const int64_t delay = index > 0 && index % every == 0 ? delay_ns : 0;
    received = std::max(stamp_ns + delay, received + 1000);
    return received;
  };
}

std::string bytesOf(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

rc::Pose2D firstTruthPose() {
  const rc::emulator::ScannerModel model(
      rc::emulator::loadWorld(std::string(WORLDS_DIR) + "/museum.yaml"), 1);
  return rc::evaluation::emulateScan(model, 0).sensor_pose;
}

class Localization : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    rc::TsdMapperCore mapper;
    const Drive first = drive(mapper, 1, kLoop, true);
    std::printf("first drive (mapping): RMS %.4f m\n", first.rms);
    ASSERT_TRUE(mapper.grid().save(path()));
  }
  static std::string path() { return ::testing::TempDir() + "/museum_localization.tsd"; }

  rc::TsdGrid loadMap() {
    rc::TsdGrid grid{rc::TsdOptions()};
    std::string error;
    EXPECT_TRUE(grid.load(path(), error)) << error;
    return grid;
  }
};

}  // namespace

TEST_F(Localization, ASecondDriveIsTrackedAndTheMapStaysAsItWas) {
  const std::string before = bytesOf(path());
  ASSERT_FALSE(before.empty());
  rc::TsdMapperCore mapper;
  mapper.localizeIn(loadMap(), firstTruthPose());
  const Drive second = drive(mapper, 5, kLoop, false);
  std::printf("second drive (localization): RMS %.4f m, %d of %d registered, %d lost\n", second.rms,
              second.registered, second.scans, second.lost);
  EXPECT_LE(second.rms, 0.03);
  EXPECT_GE(second.registered, 0.95 * second.scans);
  EXPECT_EQ(second.lost, 0);
  // Nothing integrated: the map is cell for cell the loaded one, and the file is untouched.
  const rc::OccupancyMap loaded = rc::toOccupancy(loadMap()),
                         after = rc::toOccupancy(mapper.grid());
  EXPECT_EQ(after.width, loaded.width);
  EXPECT_EQ(after.origin_x, loaded.origin_x);
  EXPECT_TRUE(after.cells == loaded.cells) << "localization changed the map";
  EXPECT_TRUE(bytesOf(path()) == before);
}

// Reported lost from the first scans, and for as long as the pose stays off: odometry holds it
// 0.38 m off where part of the scan lines up, and the share of points on the map (0.8 instead
// of 0.97 and more) keeps it reported; without odometry the fits may pull it back onto the map,
// and then the report ends within a few scans.
TEST_F(Localization, AStartHalfAMetreOffIsLost) {
  rc::Pose2D start = firstTruthPose();
  start.x += 0.5;
  for (bool odometry : {false, true}) {
    rc::TsdMapperCore mapper;
    mapper.localizeIn(loadMap(), start);
    const Drive off = drive(mapper, 5, 200, false, odometry);
    std::printf(
        "start 0.5 m off, %s odometry: first lost at scan %d, lost in %d of %d scans, "
        "RMS %.3f m, %.3f m off at the end\n",
        odometry ? "with" : "without", off.first_lost, off.lost, off.scans, off.rms,
        off.last_error);
    EXPECT_GE(off.first_lost, 0);
    EXPECT_LE(off.first_lost, rc::TsdMapperCore::kLostAfter);
    if (off.last_error > 0.1) {
      EXPECT_GE(off.lost, 0.9 * off.scans);
    } else {
      EXPECT_GE(off.lost, 3);
      EXPECT_LE(off.lost, 2 * rc::TsdMapperCore::kLostAfter);
    }
  }
}

// With odometry, tracked from the right start, it is never lost.
TEST_F(Localization, TrackedWithOdometryIsNotLost) {
  rc::TsdMapperCore mapper;
  mapper.localizeIn(loadMap(), firstTruthPose());
  const Drive second = drive(mapper, 5, kLoop, false, true);
  std::printf("second drive with odometry: RMS %.4f m, %d lost\n", second.rms, second.lost);
  EXPECT_LE(second.rms, 0.03);
  EXPECT_EQ(second.lost, 0);
}

// Odometry read at receipt stamps, every 200th scan held back 0.4 s: each fit's correction is
// counted from where it started, the last motion for the scans whose odometry was not their
// motion. Counted from the odometry's prediction, one such delivery adds more than max_jump
// (0.3 m) over the last 10 scans, and this drive is reported lost 9 times.
TEST_F(Localization, ScansHeldBackWithTheOdometryOfTheirReceiptAreNotLost) {
  rc::TsdMapperCore mapper;
  mapper.localizeIn(loadMap(), firstTruthPose());
  const Drive held =
      drive(mapper, 5, 1400, false, true, 0.0, 0.0, true, 0, 0, heldBackEvery(200, 400000000));
  std::printf("localizing, scans held back: RMS %.4f m, %d lost\n", held.rms, held.lost);
  EXPECT_LE(held.rms, 0.03);
  EXPECT_EQ(held.lost, 0);
}

// Mapping the museum with an odometry 3 % long: the mapper measures the error where the scan
// alone fixes the pose, to 0.5 %, and tracks the loop within 3 cm RMS, closer to the truth than
// when the odometry is taken as it comes (2.1 against 2.4 cm; the scan corrects most of it
// anyway).
TEST(OdometryCalibration, TheMapperMeasuresAnOdometryThreePercentLong) {
  rc::TsdMapperOptions calibrating, trusting;
  trusting.calibrate_odometry = false;
  rc::TsdMapperCore calibrated(calibrating), uncorrected(trusting);
  const Drive with = drive(calibrated, 3, kLoop, true, true, 0.03);
  const Drive without = drive(uncorrected, 3, kLoop, true, true, 0.03);
  const rc::OdometryCalibration& c = calibrated.odometryCalibration();
  std::printf("odometry 3 %% long: scale %.4f from %.1f m; RMS %.4f m calibrated, %.4f m not\n",
              c.scale(), c.observedDistance(), with.rms, without.rms);
  ASSERT_TRUE(c.calibrated());
  EXPECT_NEAR(c.scale(), 1.0 / 1.03, 0.005);
  EXPECT_LE(with.rms, 0.03);
  EXPECT_LT(with.rms, without.rms);
}

// An odometry that turns 0.01 rad/m less than the truth, five times its stated noise, and is not
// calibrated: the mapper reads the missed turn from its fits, widens the odometry's yaw noise by
// it, and tracks the loop within 3 cm RMS.
TEST(UnexplainedTurn, TheMapperMeasuresAnOdometryTurningTooLittle) {
  rc::TsdMapperOptions trusting;
  trusting.calibrate_odometry = false;
  rc::TsdMapperCore mapper(trusting);
  const Drive biased = drive(mapper, 3, kLoop, true, true, 0.0, 0.01);
  std::printf("odometry missing 0.01 rad/m: %.4f rad/m read; RMS %.4f m\n",
              mapper.unexplainedTurn().perMetre(), biased.rms);
  EXPECT_NEAR(mapper.unexplainedTurn().perMetre(), 0.01, 0.003);
  EXPECT_LE(biased.rms, 0.03);
}

TEST(Mapping, TheLastMotionCarriesTheMapperAcrossASensorGap) {
  // 1.6 s without scans while the robot walks on (the emulator dropping the connection): the
  // stamps show the gap, and constant velocity over it puts the next scan within reach of a fit.
  rc::TsdMapperCore stamped;
  const Drive bridged = drive(stamped, 1, 1400, true, false, 0.0, 0.0, true, kGapBegin, kGapEnd);
  EXPECT_EQ(bridged.lost, 0);
  EXPECT_LT(bridged.last_error, 0.05);
  EXPECT_LT(bridged.rms, 0.03);
  // Without stamps the mapper cannot know the gap: from one period's step the fits settle a
  // quarter of a metre behind, and stay there.
  rc::TsdMapperCore unstamped;
  const Drive behind = drive(unstamped, 1, 1400, true, false, 0.0, 0.0, false, kGapBegin, kGapEnd);
  EXPECT_GT(behind.last_error, 0.15);
}

TEST(Mapping, AScanStampedLateIsNoGap) {
  // Every 100th scan stamped 0.6 s late, a delivery held back and stamped on receipt (the
  // driver's default): it is one period on, and the one-period fit says so. Taken for a gap,
  // the museum drive ends 1.2 m off.
  rc::TsdMapperCore mapper;
  const Drive late = drive(mapper, 1, 1400, true, false, 0.0, 0.0, true, 0, 0,
                           [](uint64_t index, int64_t stamp_ns) {
                             return stamp_ns + (index % 100 == 0 ? int64_t{600000000} : 0);
                           });
  expectTracked(late);
}

TEST(Mapping, TheBurstAfterADeliveryHeldBackIsTheRate) {
  // Every 200th scan held back 0.3 s, and the 12 scans behind it delivered in a burst right
  // after, all stamped on receipt: the burst's intervals are no period, and the scans after it
  // are one period apart again. Learnt from every interval, the period shrank to a fraction of
  // a scan's, every later scan looked like a gap, and the museum drive was lost.
  rc::TsdMapperCore mapper;
  const Drive held = drive(mapper, 1, 1400, true, false, 0.0, 0.0, true, 0, 0, heldBackEvery(200));
  expectTracked(held);
}

TEST(Mapping, OdometryAtTheReceiptOfAScanHeldBackIsNotItsMotion) {
  // The same deliveries with odometry, which tf gives at the stamps taken on receipt: the scan
  // held back meets the odometry of 13 periods on, the burst behind it the odometry of nearly
  // one pose, while each of these scans is one period after the one before.
  rc::TsdMapperCore mapper;
  const Drive held = drive(mapper, 1, 1400, true, true, 0.0, 0.0, true, 0, 0, heldBackEvery(200));
  std::printf("odometry at the receipt of scans held back: RMS %.4f m, last %.4f m, %d lost\n",
              held.rms, held.last_error, held.lost);
  expectTracked(held);
  // Across a true gap the odometry is the scan's motion, and its fit is the one taken.
  rc::TsdMapperCore across;
  const Drive gap = drive(across, 1, 1400, true, true, 0.0, 0.0, true, kGapBegin, kGapEnd);
  std::printf("odometry across a 1.6 s gap: RMS %.4f m, last %.4f m, %d lost\n", gap.rms,
              gap.last_error, gap.lost);
  expectTracked(gap);
}
