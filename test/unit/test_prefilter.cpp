// The pre-filter on synthetic scans (emulator physics with truth) and on hand-made ones.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/evaluation/emulated_drive.h"
#include "reflection_classifier/prefilter.h"

namespace rc = reflection_classifier;
namespace emulator = reflection_classifier::emulator;

namespace {

struct TruthScan {
  rc::EchoScan scan;
  std::vector<uint8_t> truth;
};

TruthScan simulate(const emulator::ScannerModel& model, const rc::Pose2D& sensor, uint64_t seed) {
  rc::evaluation::EmulatedScan emulated = rc::evaluation::emulateScanFrom(model, sensor, seed);
  return {std::move(emulated.scan), std::move(emulated.truth)};
}

emulator::ScannerModel worldModel(const std::string& segments) {
  return emulator::ScannerModel(
      emulator::parseWorld("segments:\n" + segments + "trajectory: {waypoints: [[0, 0]]}\n",
                           "t.yaml"),
      2);
}

emulator::ScannerModel fileModel(const std::string& name) {
  return emulator::ScannerModel(emulator::loadWorld(std::string(WORLDS_DIR) + "/" + name), 3);
}

bool truthReflective(uint8_t t) { return rc::isSurfaceLabel(t) || rc::isAffectedLabel(t); }
bool predictedReflective(uint8_t p) { return p == rc::kReflective || p == rc::kAffected; }

// Share of returns with truth label `truth` that got label `expected`.
double share(const TruthScan& s, const rc::PreFilterResult& r, uint8_t truth, uint8_t expected) {
  size_t n = 0, hit = 0;
  for (size_t k = 0; k < s.truth.size(); ++k) {
    if (s.truth[k] != truth || !s.scan.measured(k)) continue;
    ++n;
    hit += r.labels[k] == expected;
  }
  EXPECT_GT(n, 0u) << "no return with truth label " << rc::labelName(truth);
  return n ? static_cast<double>(hit) / n : 0.0;
}

std::string describe(const rc::PreFilterResult& r) {
  std::string out;
  char line[160];
  for (const rc::SurfaceLine& s : r.surfaces) {
    std::snprintf(line, sizeof(line), "(%.2f, %.2f)-(%.2f, %.2f) inliers %d support %d; ",
                  s.start.x(), s.start.y(), s.end.x(), s.end.y(), s.inliers, s.support);
    out += line;
  }
  return out;
}

const char* kRoom =
    "  - {from: [-1, -3], to: [6, -3], material: wall}\n"
    "  - {from: [6, -3], to: [6, 3], material: wall}\n"
    "  - {from: [6, 3], to: [-1, 3], material: wall}\n"
    "  - {from: [-1, 3], to: [-1, -3], material: wall}\n";

}  // namespace

TEST(PreFilter, MirrorAtAnAngle) {
  // A mirror 2.5 m ahead, turned 30 degrees, a box between sensor and mirror.
  const emulator::ScannerModel model =
      worldModel(std::string(kRoom) +
                 "  - {from: [2.8, -1.2], to: [2.2, 1.2], material: mirror}\n"
                 "  - {from: [1.2, -0.1], to: [1.4, -0.1], material: paper}\n"
                 "  - {from: [1.4, -0.1], to: [1.4, 0.1], material: paper}\n"
                 "  - {from: [1.4, 0.1], to: [1.2, 0.1], material: paper}\n"
                 "  - {from: [1.2, 0.1], to: [1.2, -0.1], material: paper}\n");
  const TruthScan s = simulate(model, {0.0, 0.0, 0.0}, 1);
  rc::PreFilter filter;
  rc::PreFilterResult result;
  filter.process(s.scan, result);
  ASSERT_EQ(result.labels.size(), s.scan.returns());
  ASSERT_EQ(result.surfaces.size(), 1u) << describe(result);
  const rc::SurfaceLine& surface = result.surfaces[0];
  // The fitted line is the mirror's: its normal is 14 degrees off the x axis, 2.45 m out.
  const double expected_angle = std::atan2(0.6, 2.4);
  EXPECT_NEAR(std::atan2(surface.normal.y(), surface.normal.x()), expected_angle, 0.03);
  EXPECT_NEAR(surface.offset, 2.5 * std::cos(expected_angle), 0.03);
  EXPECT_GE(share(s, result, rc::kMirrorAffected, rc::kAffected), 0.97);
  EXPECT_GE(share(s, result, rc::kMirror, rc::kReflective), 0.9);
  // The box in front of the mirror and the walls stay VALID.
  EXPECT_GE(share(s, result, rc::kValid, rc::kValid), 0.99);
}

TEST(PreFilter, TwoMirrorsOnOneWallAreTwoSurfaces) {
  const emulator::ScannerModel model = worldModel(
      "  - {from: [2, -4], to: [2, -2.5], material: wall}\n"
      "  - {from: [2, -2.5], to: [2, -1.3], material: mirror}\n"
      "  - {from: [2, -1.3], to: [2, 0.3], material: wall}\n"
      "  - {from: [2, 0.3], to: [2, 1.5], material: mirror}\n"
      "  - {from: [2, 1.5], to: [2, 4], material: wall}\n"
      "  - {from: [-3, -4], to: [-3, 4], material: wall}\n"
      "  - {from: [-3, 4], to: [2, 4], material: wall}\n"
      "  - {from: [-3, -4], to: [2, -4], material: wall}\n");
  const TruthScan s = simulate(model, {0.0, -0.5, 0.0}, 4);
  rc::PreFilter filter;
  rc::PreFilterResult result;
  filter.process(s.scan, result);
  ASSERT_EQ(result.surfaces.size(), 2u) << describe(result);
  for (const rc::SurfaceLine& surface : result.surfaces) {
    EXPECT_NEAR(surface.normal.x(), 1.0, 0.01);
    EXPECT_NEAR(surface.offset, 2.0, 0.02);
    const double length = (surface.end - surface.start).norm();
    EXPECT_GT(length, 0.8);
    EXPECT_LT(length, 1.25);
  }
  EXPECT_GE(share(s, result, rc::kMirrorAffected, rc::kAffected), 0.97);
}

TEST(PreFilter, GlassWithBackgroundIsAffected) {
  const emulator::ScannerModel model = fileModel("drive_by.yaml");
  const TruthScan s = simulate(model, {5.6, 1.0, -M_PI / 2}, 7);
  rc::PreFilter filter;
  rc::PreFilterResult result;
  filter.process(s.scan, result);
  ASSERT_GE(result.surfaces.size(), 1u);
  EXPECT_NEAR(result.surfaces[0].offset, 1.0, 0.03);
  EXPECT_GE(share(s, result, rc::kTransparentAffected, rc::kAffected), 0.95);
  EXPECT_GE(share(s, result, rc::kTransparent, rc::kReflective), 0.9);
}

TEST(PreFilter, NothingReflectiveStaysValid) {
  const emulator::ScannerModel model =
      worldModel(std::string(kRoom) +
                 "  - {from: [2, -0.5], to: [2.5, -0.5], material: paper}\n"
                 "  - {from: [2.5, -0.5], to: [2.5, 0.5], material: paper}\n");
  for (uint64_t seed = 0; seed < 5; ++seed) {
    const TruthScan s = simulate(model, {0.5, 0.3, 0.2}, seed);
    rc::PreFilter filter;
    rc::PreFilterResult result;
    filter.process(s.scan, result);
    EXPECT_TRUE(result.surfaces.empty());
    size_t valid = 0, measured = 0;
    for (size_t k = 0; k < s.truth.size(); ++k) {
      if (!s.scan.measured(k)) continue;
      ++measured;
      EXPECT_FALSE(predictedReflective(result.labels[k])) << k;
      valid += result.labels[k] == rc::kValid;
    }
    EXPECT_GE(static_cast<double>(valid) / measured, 0.99);
  }
}

TEST(PreFilter, NaNInfAndOutOfRangeReturns) {
  rc::EchoScan scan;
  scan.angle_min = -1.0;
  scan.angle_increment = 0.01;
  scan.range_min = 0.023;
  scan.range_max = 30.0;
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 50; ++i) {
    scan.offsets.push_back(scan.ranges.size());
    scan.ranges.push_back(2.0f);
    if (i == 10) scan.ranges.push_back(nan);
    if (i == 20) scan.ranges.push_back(inf);
    if (i == 30) scan.ranges.push_back(-inf);
    if (i == 40) scan.ranges.push_back(100.0f);
    if (i == 45) scan.ranges.push_back(0.001f);
  }
  scan.offsets.push_back(scan.ranges.size());
  rc::PreFilter filter;
  rc::PreFilterResult result;
  filter.process(scan, result);
  ASSERT_EQ(result.labels.size(), scan.ranges.size());
  for (size_t i = 0; i < scan.beams(); ++i) {
    const uint32_t first = scan.offsets[i];
    EXPECT_EQ(result.labels[first], rc::kValid) << "beam " << i;
    if (scan.offsets[i + 1] - first == 2) {
      const uint8_t expected = std::isnan(scan.ranges[first + 1]) ? rc::kNoise : rc::kValid;
      EXPECT_EQ(result.labels[first + 1], expected) << "beam " << i;
    }
  }
  EXPECT_TRUE(result.surfaces.empty());

  rc::EchoScan empty;
  filter.process(empty, result);
  EXPECT_TRUE(result.labels.empty());
  rc::EchoScan lone;
  lone.offsets = {0, 1};
  lone.ranges = {1.0f};
  filter.process(lone, result);
  ASSERT_EQ(result.labels.size(), 1u);
  EXPECT_EQ(result.labels[0], rc::kNoise);  // a single return has no neighbour
}

// A map holds what the beams hit directly. Neither a drop-out of a pane nor a beam that went
// into a mirror clears space along it.
TEST(PreFilter, MappingRangesHoldWhatTheBeamsHit) {
  rc::EchoScan scan;
  scan.angle_increment = 0.01;
  scan.range_max = 30.0;
  scan.offsets = {0, 2, 3, 4, 5, 7};
  scan.ranges = {1.0f,
                 3.0f,  // a pane, the object behind it
                 3.0f,  // a drop-out of the pane: only the object behind it
                 std::numeric_limits<float>::infinity(),  // no return, gone into a mirror
                 2.0f,                                    // a wall
                 0.5f,
                 2.5f};  // a phantom behind a mirror
  const std::vector<uint8_t> labels = {rc::kTransparent,
                                       rc::kTransparentAffected,
                                       rc::kTransparentAffected,
                                       rc::kMirrorAffected,
                                       rc::kValid,
                                       rc::kMirror,
                                       rc::kMirrorAffected};
  std::vector<float> ranges;
  rc::mappingRanges(scan, labels, ranges);
  ASSERT_EQ(ranges.size(), 5u);
  EXPECT_FLOAT_EQ(ranges[0], 1.0f);
  EXPECT_TRUE(std::isnan(ranges[1]));
  EXPECT_TRUE(std::isnan(ranges[2]));
  EXPECT_FLOAT_EQ(ranges[3], 2.0f);
  EXPECT_FLOAT_EQ(ranges[4], 0.5f);
}

// A pane along y = 1 seen from the origin: every other beam echoes on it, all see an exhibit
// 0.5 m behind. Steep beams (around the pane's normal) bring the exhibit, with the pane's range
// where it echoed; beams under 30 degrees to the pane (where glass reflects) bring nothing.
TEST(PreFilter, ThroughGlassRangesOnlyFromBeamsSteeperThanTheGlassReflectionAngle) {
  rc::EchoScan scan;
  scan.angle_min = 0.05;
  scan.angle_increment = 0.05;
  scan.range_max = 30.0;
  std::vector<uint8_t> labels;
  for (int i = 0; i < 60; ++i) {
    const double a = scan.angle(i);
    scan.offsets.push_back(static_cast<uint32_t>(scan.ranges.size()));
    if (i % 2 == 0) {
      scan.ranges.push_back(static_cast<float>(1.0 / std::sin(a)));
      labels.push_back(rc::kTransparent);
    }
    scan.ranges.push_back(static_cast<float>(1.5 / std::sin(a)));
    labels.push_back(rc::kTransparentAffected);
  }
  scan.offsets.push_back(static_cast<uint32_t>(scan.ranges.size()));
  std::vector<float> through, pane;
  rc::throughGlassRanges(scan, labels, through, pane);
  ASSERT_EQ(through.size(), 60u);
  int steep = 0, grazing = 0;
  for (size_t i = 0; i < 60; ++i) {
    const double to_pane = std::min(scan.angle(i), M_PI - scan.angle(i));  // beam to the plane
    if (to_pane > 0.6) {
      ++steep;
      EXPECT_NEAR(through[i], 1.5 / std::sin(scan.angle(i)), 1e-4) << "beam " << i;
      if (i % 2 == 0) EXPECT_NEAR(pane[i], 1.0 / std::sin(scan.angle(i)), 1e-4) << "beam " << i;
      if (i % 2 == 1) EXPECT_TRUE(std::isnan(pane[i])) << "beam " << i;
    } else if (to_pane < 0.45) {
      ++grazing;
      EXPECT_TRUE(std::isinf(through[i])) << "beam " << i;
    }
  }
  EXPECT_GT(steep, 20);
  EXPECT_GT(grazing, 10);
}

TEST(PreFilter, DeterministicLabels) {
  const emulator::ScannerModel model = fileModel("experiment1.yaml");
  const TruthScan s = simulate(model, {4.5, 3.0, M_PI / 2}, 9);
  rc::PreFilter a, b;
  rc::PreFilterResult ra, rb;
  a.process(s.scan, ra);
  b.process(s.scan, rb);
  a.process(s.scan, rb);
  EXPECT_EQ(ra.labels, rb.labels);
  ASSERT_EQ(ra.surfaces.size(), rb.surfaces.size());
  ASSERT_GE(ra.surfaces.size(), 1u);
  EXPECT_EQ(ra.surfaces[0].start, rb.surfaces[0].start);
}

TEST(PreFilter, KnownSurfacesGiveFinalLabels) {
  const emulator::ScannerModel model = fileModel("drive_by_mirror.yaml");
  const TruthScan s = simulate(model, {5.6, 1.0, -M_PI / 2}, 2);
  rc::SurfaceLine known;  // the mirror, as the post-filter would send it, in the sensor frame
  known.start = {1.0, 0.6};
  known.end = {1.0, -0.6};
  known.normal = {1.0, 0.0};
  known.offset = 1.0;
  known.on_label = rc::kMirror;
  known.behind_label = rc::kMirrorAffected;
  rc::PreFilter filter;
  filter.setKnownSurfaces({known});
  rc::PreFilterResult result;
  filter.process(s.scan, result);
  EXPECT_GE(share(s, result, rc::kMirrorAffected, rc::kMirrorAffected), 0.97);
  EXPECT_GE(share(s, result, rc::kMirror, rc::kMirror), 0.9);
}

TEST(PreFilter, AccuracyAgainstEmulatorTruth) {
  for (const char* world : {"experiment1.yaml", "museum.yaml", "drive_by_aluminium.yaml"}) {
    const emulator::ScannerModel model = fileModel(world);
    size_t tp = 0, fp = 0, fn = 0, recall_tp = 0;
    rc::evaluation::emulateDrive(model, 4000, 40, [&](rc::evaluation::EmulatedScan& s) {
      rc::PreFilter filter;
      rc::PreFilterResult result;
      filter.process(s.scan, result);
      // Recall counts the returns on and behind surfaces seen with at least 40 points: returns
      // on the surface followed by a later echo, which is what the echo principle can see.
      // (Polished metal far from anything it reflects shows single weak returns only; those
      // are the post-filter's to find.)
      std::map<int, size_t> on_surface;
      for (size_t i = 0; i < s.scan.beams(); ++i) {
        const uint32_t k = s.scan.offsets[i];
        if (s.scan.offsets[i + 1] - k >= 2 && rc::isSurfaceLabel(s.truth[k]) && s.scan.measured(k))
          ++on_surface[s.truth_surfaces[k]];
      }
      for (size_t k = 0; k < s.truth.size(); ++k) {
        if (!s.scan.measured(k)) continue;
        const bool truth = truthReflective(s.truth[k]);
        const bool predicted = predictedReflective(result.labels[k]);
        tp += truth && predicted;
        fp += !truth && predicted;
        if (truth && on_surface[s.truth_surfaces[k]] >= 40) {
          fn += !predicted;
          recall_tp += predicted;
        }
      }
    });
    const double precision = static_cast<double>(tp) / std::max<size_t>(1, tp + fp);
    const double recall = static_cast<double>(recall_tp) / std::max<size_t>(1, recall_tp + fn);
    std::printf("%s: precision %.4f recall %.4f (%zu true positives)\n", world, precision, recall,
                tp);
    EXPECT_GE(precision, 0.95) << world;
    EXPECT_GE(recall, 0.90) << world;
  }
}
