// Confidence calibration: each real surface a report lies on goes to the band of that report's
// confidence, typed right or not; a mirror typed metal is wrong.
#include <gtest/gtest.h>

#include <cstdio>

#include "reflection_classifier/evaluation/confidence_calibration.h"

namespace ev = reflection_classifier::evaluation;
using reflection_classifier::GlobalSurface;
using reflection_classifier::Material;

namespace {

ev::SurfaceOutcome outcome(Material truth, Material typed, int report) {
  ev::SurfaceOutcome o;
  o.truth = truth;
  o.material = typed;
  o.report = report;
  o.reported = report >= 0;
  return o;
}

GlobalSurface reportWith(double confidence) {
  GlobalSurface s;
  s.confidence = confidence;
  return s;
}

}  // namespace

TEST(ConfidenceCalibration, EachSurfaceCountsInTheBandOfItsReport) {
  ev::SurfaceScore score;
  score.real = {outcome(Material::kMirror, Material::kMirror, 0),
                outcome(Material::kMirror, Material::kMetal, 1),  // wrong
                outcome(Material::kGlass, Material::kGlass, 2),
                outcome(Material::kGlass, Material::kGlass, 3),
                outcome(Material::kMetal, Material::kMetal, -1)};  // not reported: not counted
  const std::vector<GlobalSurface> reported = {reportWith(0.9), reportWith(0.3), reportWith(1.0),
                                               reportWith(0.5)};
  ev::ConfidenceCalibration calibration;
  calibration.add(score, reported);
  const auto& bands = calibration.bands();
  ASSERT_EQ(bands.size(), 4u);
  EXPECT_EQ(bands[0].typed_right.total, 0u);
  EXPECT_EQ(bands[1].typed_right.total, 1u);  // 0.3, the mirror typed metal
  EXPECT_EQ(bands[1].typed_right.hits, 0u);
  EXPECT_EQ(bands[2].typed_right.total, 1u);  // 0.5 opens the third band
  EXPECT_EQ(bands[3].typed_right.total, 2u);  // 0.9 and 1.0: the last band holds 1
  EXPECT_EQ(bands[3].typed_right.hits, 2u);
  const std::string path = ::testing::TempDir() + "/confidence.png";
  EXPECT_TRUE(calibration.writeImage(path));
  std::FILE* file = std::fopen(path.c_str(), "rb");
  ASSERT_NE(file, nullptr);
  std::fclose(file);
}

TEST(ConfidenceCalibration, AReportIndexOutsideTheReportsIsSkipped) {
  ev::SurfaceScore score;
  score.real = {outcome(Material::kMirror, Material::kMirror, 5)};
  ev::ConfidenceCalibration calibration;
  calibration.add(score, {reportWith(0.9)});
  for (const auto& band : calibration.bands()) EXPECT_EQ(band.typed_right.total, 0u);
}
