// The reflected-points test on emulated drive-bys: what lies behind the mirror fits the real
// corridor once mirrored; what lies behind the glass does not.
#include <gtest/gtest.h>

#include <cstdio>

#include "emulated_history.h"
#include "reflection_classifier/reflected_points.h"
#include "reflection_classifier/surface_labelling.h"

namespace rc = reflection_classifier;
using rc::testing::EmulatedHistory;
using rc::testing::recordHistory;

namespace {

// The share of tested scans whose mirrored behind points fit, for the true sample segment
// (5 .. 6.2 m along y = 0) of a drive-by world; with steep_only, from the beams steeper than
// reflection_test_angle alone.
rc::ReflectionFit fitOfTheSample(const char* world, bool steep_only = false) {
  const EmulatedHistory h = recordHistory(world, 1400);
  rc::GlobalSurface sample;
  sample.start = {5.0, 0.0};
  sample.end = {6.2, 0.0};
  std::vector<rc::SurfaceEvidence> evidence(1);
  std::vector<std::vector<uint8_t>> labels(h.scans.size());
  for (size_t i = 0; i < h.scans.size(); ++i)
    rc::labelScan(*h.scans[i], i, {sample}, rc::PostFilterOptions(), nullptr,
                  rc::PrefilterVerdicts::kDropped, labels[i], &evidence);
  const rc::ReflectionTest test(h.scans, labels);
  EXPECT_FALSE(test.empty());
  const rc::ReflectionFit fit =
      test.test(sample, evidence[0].behind, rc::PostFilterOptions(), steep_only);
  std::printf("%s%s: %d of %d tested scans fit\n", world, steep_only ? " (steep)" : "", fit.good,
              fit.tested);
  return fit;
}

}  // namespace

TEST(ReflectedPoints, MirrorReflectionsFit) {
  const rc::ReflectionFit fit = fitOfTheSample("drive_by_mirror.yaml");
  ASSERT_GE(fit.tested, 10);
  EXPECT_GE(fit.good, 0.8 * fit.tested);
}

TEST(ReflectedPoints, ObjectsBehindGlassDoNot) {
  const rc::ReflectionFit fit = fitOfTheSample("drive_by.yaml");
  ASSERT_GE(fit.tested, 10);
  EXPECT_LE(fit.good, 0.2 * fit.tested);
}

// A mirror reflects at every incidence: its steep views alone fit as well; glass's do not.
TEST(ReflectedPoints, SteepViewsAloneTellMirrorFromGlass) {
  const rc::ReflectionFit mirror = fitOfTheSample("drive_by_mirror.yaml", true);
  ASSERT_GE(mirror.tested, 10);
  EXPECT_GE(mirror.good, 0.8 * mirror.tested);
  const rc::ReflectionFit glass = fitOfTheSample("drive_by.yaml", true);
  ASSERT_GE(glass.tested, 10);
  EXPECT_LE(glass.good, 0.2 * glass.tested);
}

TEST(ReflectedPoints, AnEmptyHistoryTestsNothing) {
  const rc::ReflectionTest test({}, {});
  EXPECT_TRUE(test.empty());
  rc::GlobalSurface s;
  s.end = {1, 0};
  EXPECT_EQ(test.test(s, {{0, {{0.5, -1.0}}, 1}}, rc::PostFilterOptions(), false).tested, 0);
}
