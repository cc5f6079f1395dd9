// The emulator's physics reproduces the relations measured in Koch et al. (2016).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/labels.h"

namespace rc = reflection_classifier::emulator;
namespace scip = reflection_classifier::scip;
using reflection_classifier::Pose2D;

namespace {

rc::World wallWorld(const std::string& material) {
  return rc::parseWorld("segments:\n  - {from: [-50, 0], to: [50, 0], material: " + material +
                            "}\ntrajectory: {waypoints: [[0, 2]]}\n",
                        "wall.yaml");
}

// Least-squares n of ln(I s^2) = ln k + n ln cos(theta) over the returns labelled `label`.
double fitPhongExponent(const rc::World& world, uint8_t label, int scans, double max_theta) {
  const rc::ScannerModel model(world, 3);
  std::vector<double> xs, ys;
  for (int s = 0; s < scans; ++s) {
    rc::SimulatedScan scan;
    model.scanFrom({0.0, 2.0, -M_PI / 2}, s, scan);
    for (size_t step = 0; step < scan.record.steps(); ++step) {
      for (uint32_t k = scan.record.offsets[step]; k < scan.record.offsets[step + 1]; ++k) {
        if (scan.labels[k] != label || scan.record.distance_mm[k] < 23) continue;
        const double range = scan.record.distance_mm[k] / 1000.0;
        const double theta = model.spec().stepAngle(step);  // sensor looks along the normal
        if (std::abs(theta) > max_theta) continue;
        xs.push_back(std::log(std::cos(theta)));
        ys.push_back(std::log(scan.record.intensity[k] * range * range));
      }
    }
  }
  EXPECT_GE(xs.size(), 10u);
  Eigen::MatrixXd a(xs.size(), 2);
  Eigen::VectorXd b(xs.size());
  for (size_t i = 0; i < xs.size(); ++i) {
    a(i, 0) = 1.0;
    a(i, 1) = xs[i];
    b(i) = ys[i];
  }
  return a.colPivHouseholderQr().solve(b)(1);
}

// Mean second-echo over mean first-echo intensity for beams whose first return has `label`.
double intensityFactor(const std::string& world_file, uint8_t surface_label) {
  const rc::ScannerModel model(rc::loadWorld(std::string(WORLDS_DIR) + "/" + world_file), 5);
  double sum1 = 0, sum2 = 0;
  int n = 0;
  for (int i = 0; i < 40; ++i) {
    rc::SimulatedScan scan;
    model.scanFrom({4.6 + 0.05 * i, 1.0, -M_PI / 2 + 0.3}, i, scan);
    for (size_t step = 0; step < scan.record.steps(); ++step) {
      const uint32_t k = scan.record.offsets[step];
      if (scan.record.offsets[step + 1] - k < 2 || scan.labels[k] != surface_label) continue;
      sum1 += scan.record.intensity[k];
      sum2 += scan.record.intensity[k + 1];
      ++n;
    }
  }
  EXPECT_GT(n, 50) << world_file;
  return sum2 / std::max(sum1, 1.0);
}

}  // namespace

TEST(ScannerModel, PhongExponentOfPaperNearFive) {
  const double n = fitPhongExponent(wallWorld("paper"), reflection_classifier::kValid, 3, M_PI / 2);
  EXPECT_NEAR(n, 5.0, 0.5);
}

TEST(ScannerModel, PhongExponentOfAluminiumInTheThousands) {
  // Metal answers on its own only inside its specular lobe; elsewhere the beam is reflected.
  const double n = fitPhongExponent(wallWorld("aluminium"), reflection_classifier::kMirror, 20,
                                    2.0 * M_PI / 180);
  EXPECT_GT(n, 1000.0);
  EXPECT_LT(n, 10000.0);
}

// A paper wall 2 m away, seen along its normal: with grazing_returns its returns reach beyond
// 75 degrees of incidence (7.5 m along the wall), where k cos / s^2 meets the detection
// threshold; detected by the cos^5 of the reported intensity they end before 60 degrees. The
// intensities it reports follow the same law either way.
TEST(ScannerModel, GrazingReturnsOfDiffuseWalls) {
  const auto widestReturn = [](bool lambert, double& intensity_at_30deg) {
    rc::World world = wallWorld("paper");
    world.scanner.grazing_returns = lambert;
    world.scanner.intensity_noise = 0.0;
    const rc::ScannerModel model(world, 3);
    rc::SimulatedScan scan;
    model.scanFrom({0.0, 2.0, -M_PI / 2}, 0, scan);
    double widest = 0.0;
    for (size_t step = 0; step < scan.record.steps(); ++step) {
      const uint32_t k = scan.record.offsets[step];
      if (scan.record.distance_mm[k] < 23) continue;
      const double theta = std::abs(model.spec().stepAngle(static_cast<int>(step)));
      widest = std::max(widest, theta);
      if (std::abs(theta - M_PI / 6) < 0.003) intensity_at_30deg = scan.record.intensity[k];
    }
    return widest;
  };
  double lobe_intensity = 0.0, lambert_intensity = 0.0;
  const double lobe = widestReturn(false, lobe_intensity);
  const double lambert = widestReturn(true, lambert_intensity);
  std::printf("widest return: %.1f deg detected by the lobe, %.1f deg by the received power\n",
              lobe * 180 / M_PI, lambert * 180 / M_PI);
  EXPECT_LT(lobe, 60.0 * M_PI / 180);
  EXPECT_GT(lambert, 75.0 * M_PI / 180);
  EXPECT_NEAR(lambert_intensity, lobe_intensity, 0.02 * lobe_intensity);
}

TEST(ScannerModel, IntensityFactorsAsMeasured) {
  using reflection_classifier::kMirror;
  using reflection_classifier::kTransparent;
  const double glass_near = intensityFactor("drive_by_glass_05.yaml", kTransparent);
  const double glass_mid = intensityFactor("drive_by.yaml", kTransparent);
  const double glass_far = intensityFactor("drive_by_glass_16.yaml", kTransparent);
  const double aluminium = intensityFactor("drive_by_aluminium.yaml", kMirror);
  const double mirror = intensityFactor("drive_by_mirror.yaml", kMirror);
  std::printf("f: glass 0.5 m %.2f, 1.1 m %.2f, 1.6 m %.2f; aluminium %.2f; mirror %.2f\n",
              glass_near, glass_mid, glass_far, aluminium, mirror);
  EXPECT_GT(glass_far, 1.2);
  EXPECT_GT(glass_near, glass_mid);
  EXPECT_GT(glass_mid, glass_far);
  EXPECT_LT(aluminium, 0.9);
  EXPECT_NEAR(mirror, 1.0, 0.25);
}

TEST(ScannerModel, MirrorShowsPhantomsBehindItAndWallIsAtItsRange) {
  const rc::ScannerModel model(rc::loadWorld(std::string(WORLDS_DIR) + "/drive_by_mirror.yaml"), 1);
  rc::SimulatedScan scan;
  model.scanFrom({5.6, 1.0, -M_PI / 2}, 0, scan);
  // The beam straight down hits the mirror head-on: a strong return at 1 m.
  const size_t front = model.spec().front_step;
  const uint32_t k = scan.record.offsets[front];
  EXPECT_NEAR(scan.record.distance_mm[k], 1000, 40);
  EXPECT_EQ(scan.labels[k], reflection_classifier::kMirror);
  // A beam 30 degrees off hits the mirror and returns from a phantom behind it.
  int phantoms = 0;
  for (size_t step = front + 100; step < front + 130; ++step) {
    for (uint32_t j = scan.record.offsets[step]; j < scan.record.offsets[step + 1]; ++j) {
      if (scan.labels[j] != reflection_classifier::kMirrorAffected) continue;
      const double angle = model.spec().stepAngle(step) - M_PI / 2;
      const double y = 1.0 + std::sin(angle) * scan.record.distance_mm[j] / 1000.0;
      EXPECT_LT(y, -0.05) << step;  // behind the mirror line y = 0
      ++phantoms;
    }
  }
  EXPECT_GE(phantoms, 20);
}

TEST(ScannerModel, DeterministicForSeedAndIndex) {
  const rc::World world = rc::loadWorld(std::string(WORLDS_DIR) + "/experiment1.yaml");
  const rc::ScannerModel a(world, 11), b(world, 11), c(world, 12);
  rc::SimulatedScan sa, sb, sc;
  a.scan(42, sa);
  b.scan(42, sb);
  c.scan(42, sc);
  EXPECT_EQ(sa.record.distance_mm, sb.record.distance_mm);
  EXPECT_EQ(sa.labels, sb.labels);
  EXPECT_NE(sa.record.distance_mm, sc.record.distance_mm);
  EXPECT_EQ(sa.record.steps(), 1081u);
}

TEST(ScannerModel, TrajectoryFollowsWaypointsAtSpeed) {
  const rc::ScannerModel model(rc::loadWorld(std::string(WORLDS_DIR) + "/drive_by.yaml"), 1);
  const Pose2D start = model.basePoseAt(0.0);
  EXPECT_NEAR(start.x, 1.0, 1e-9);
  const Pose2D later = model.basePoseAt(10.0);
  EXPECT_NEAR(later.x, 5.0, 1e-9);
  EXPECT_NEAR(later.y, 1.0, 1e-9);
  EXPECT_NEAR(model.basePoseAt(1000.0).x, 11.0, 1e-9);  // stays at the end
}
