// The reflected-points test on emulated drive-bys: what lies behind the mirror fits the real
// corridor once mirrored; what lies behind the glass does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "emulated_history.h"
#include "reflection_classifier/emulator/world.h"
#include "reflection_classifier/reflected_points.h"
#include "reflection_classifier/surface_labelling.h"

namespace rc = reflection_classifier;
using rc::testing::EmulatedHistory;
using rc::testing::recordHistory;

namespace {

// The share of tested scans whose mirrored behind points fit, for the true sample segment
// (5 .. 6.2 m along y = 0) of a drive-by world, fitted `turn` rad off about its middle; with
// steep_only, from the beams steeper than reflection_test_angle alone. `reflecting`: the line
// the test mirrors across; `reach`: how far the line search may move the line's ends.
rc::ReflectionFit fitOfTheSample(const char* world, bool steep_only = false, double turn = 0.0,
                                 rc::GlobalSurface* reflecting = nullptr,
                                 double reach = rc::PostFilterOptions().ransac_threshold) {
  const EmulatedHistory h = recordHistory(world, 1400);
  rc::GlobalSurface sample;
  const Eigen::Vector2d half = 0.6 * Eigen::Vector2d(std::cos(turn), std::sin(turn));
  sample.start = Eigen::Vector2d(5.6, 0.0) - half;
  sample.end = Eigen::Vector2d(5.6, 0.0) + half;
  std::vector<rc::SurfaceEvidence> evidence(1);
  std::vector<std::vector<uint8_t>> labels(h.scans.size());
  for (size_t i = 0; i < h.scans.size(); ++i)
    rc::labelScan(*h.scans[i], i, {sample}, rc::PostFilterOptions(), nullptr,
                  rc::PrefilterVerdicts::kDropped, labels[i], &evidence);
  const rc::ReflectionTest test(h.scans, labels);
  EXPECT_FALSE(test.empty());
  rc::PostFilterOptions options;
  options.ransac_threshold = reach;
  const rc::ReflectionFit fit = test.test(sample, evidence[0].behind, options, steep_only);
  if (reflecting) {
    std::vector<Eigen::Vector2d> behind;
    for (const rc::BehindPoints& b : evidence[0].behind) {
      const std::vector<Eigen::Vector2d> points = b.points(*h.scans[b.scan], b.returns.size());
      behind.insert(behind.end(), points.begin(), points.end());
    }
    *reflecting = test.reflectingLine(sample, behind, reach);
  }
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

// Fitted 2 deg off, a 1.2 m mirror's image turns by 4 deg, 0.2 m at 3 m: it still fits along the
// line it reflects along best, which turns back to within half a degree of the true one. Glass's
// line stays as fitted.
TEST(ReflectedPoints, AMirrorFittedDegreesOffFitsAlongTheLineItReflectsAlong) {
  const double turn = 2.0 * M_PI / 180.0;
  rc::GlobalSurface line;
  const rc::ReflectionFit fit = fitOfTheSample("drive_by_mirror.yaml", false, turn, &line);
  ASSERT_GE(fit.tested, 10);
  EXPECT_GE(fit.good, 0.8 * fit.tested);
  const double off = std::abs(std::atan2(line.direction().y(), line.direction().x()));
  std::printf("reflecting line %.2f deg off the mirror (fitted 2.00)\n", off * 180.0 / M_PI);
  EXPECT_LT(off, 0.5 * M_PI / 180.0);
  const rc::ReflectionFit unsearched =
      fitOfTheSample("drive_by_mirror.yaml", false, turn, nullptr, 0.0);
  EXPECT_LT(unsearched.good, 0.5 * unsearched.tested) << "fits without the line search as well";
  rc::GlobalSurface glass_line;
  fitOfTheSample("drive_by.yaml", false, turn, &glass_line);
  EXPECT_NEAR(std::atan2(glass_line.direction().y(), glass_line.direction().x()), turn, 1e-9);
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

// A glass case with an exhibit 0.2 m inside its panes, driven round. Glass reflects from 58 deg of
// incidence: a beam into the case near a corner grazes the next pane from inside, and the
// exhibit's image in that pane lies 0.2 m outside it, seen behind the first pane. The exhibit
// seen steeply through the pane, mirrored across it, lands right there; those returns were seen
// through the pane itself and do not count, so the pane is not taken for a mirror.
TEST(ReflectedPoints, AGlassCaseReflectingInsideIsNoMirror) {
  const std::string world = R"(
name: glass_case
materials:
  glass: {kind: transparent, reflectance: 0.026, pass_on: 0.725, surface_return_probability: 0.92,
          surface_return_factor: 0.143, grazing_angle_deg: 57.4}
segments:
  - {from: [0, -1], to: [9, -1], material: wall}
  - {from: [9, -1], to: [9, 6], material: wall}
  - {from: [9, 6], to: [0, 6], material: wall}
  - {from: [0, 6], to: [0, -1], material: wall}
  - {from: [4, 2], to: [5.2, 2], material: glass}
  - {from: [5.2, 2], to: [5.2, 3], material: glass}
  - {from: [5.2, 3], to: [4, 3], material: glass}
  - {from: [4, 3], to: [4, 2], material: glass}
  - {from: [4.2, 2.2], to: [5, 2.2], material: paper}
  - {from: [5, 2.2], to: [5, 2.8], material: paper}
  - {from: [5, 2.8], to: [4.2, 2.8], material: paper}
  - {from: [4.2, 2.8], to: [4.2, 2.2], material: paper}
sensor: {x: 0.1, y: 0, yaw: 0}
trajectory:
  speed: 0.5
  loop: true
  waypoints: [[2, 0.5], [7, 0.5], [7, 4.5], [2, 4.5]]
seed: 7
)";
  const EmulatedHistory h = recordHistory(rc::emulator::parseWorld(world, "glass_case"), 1440, 2);
  const Eigen::Vector2d corners[] = {{4, 2}, {5.2, 2}, {5.2, 3}, {4, 3}};
  std::vector<rc::GlobalSurface> panes(4);
  for (size_t i = 0; i < 4; ++i) {
    panes[i].id = static_cast<uint32_t>(i);
    panes[i].start = corners[i];
    panes[i].end = corners[(i + 1) % 4];
  }
  std::vector<rc::SurfaceEvidence> evidence(panes.size());
  std::vector<std::vector<uint8_t>> labels(h.scans.size());
  for (size_t i = 0; i < h.scans.size(); ++i)
    rc::labelScan(*h.scans[i], i, panes, rc::PostFilterOptions(), nullptr,
                  rc::PrefilterVerdicts::kDropped, labels[i], &evidence);
  const rc::ReflectionTest test(h.scans, labels);
  for (size_t i = 0; i < panes.size(); ++i) {
    const rc::ReflectionFit fit =
        test.test(panes[i], evidence[i].behind, rc::PostFilterOptions(), true);
    std::printf("pane %zu (steep): %d of %d tested scans fit\n", i, fit.good, fit.tested);
    ASSERT_GE(fit.tested, 10);
    EXPECT_LT(fit.good, rc::PostFilterOptions().reflection_fit_specular * fit.tested)
        << "pane " << i;
  }
}

TEST(ReflectedPoints, AnEmptyHistoryTestsNothing) {
  const std::vector<std::shared_ptr<const rc::StoredScan>> none;
  const rc::ReflectionTest test(none, {});
  EXPECT_TRUE(test.empty());
  rc::GlobalSurface s;
  s.end = {1, 0};
  EXPECT_EQ(test.test(s, {{0, {{0, 0}}, 1}}, rc::PostFilterOptions(), false).tested, 0);
}

namespace {

// A corridor 18.4 m long with a mirror on its far wall (0.4 .. 1.75 m across), driven towards it
// and back: seen head-on from 5 to 17 m away, its middle returns the beams' specular peak.
rc::testing::EmulatedHistory farWallMirror() {
  const std::string world = R"(
name: far_wall_mirror
materials:
  mirror: {kind: mirror, reflectance: 3.9, phong_exponent: 1500, pass_on: 0.8,
           surface_return_probability: 0.7, surface_return_factor: 0.67}
  wall: {kind: diffuse, reflectance: 1.6, phong_exponent: 1.0}
segments:
  - {from: [0, 0], to: [18.4, 0], material: wall}
  - {from: [18.4, 0], to: [18.4, 0.4], material: wall}
  - {from: [18.4, 0.4], to: [18.4, 1.75], material: mirror}
  - {from: [18.4, 1.75], to: [18.4, 2.6], material: wall}
  - {from: [18.4, 2.6], to: [0, 2.6], material: wall}
  - {from: [0, 2.6], to: [0, 0], material: wall}
sensor: {x: 0.1, y: 0, yaw: 0}
scanner: {grazing_returns: true}
trajectory:
  speed: 0.4
  waypoints: [[1.0, 1.2], [13.4, 1.3], [1.0, 1.2]]
seed: 16
)";
  return recordHistory(rc::emulator::parseWorld(world, "far_wall_mirror"), 2600, 2);
}

}  // namespace

// Of that mirror a run finds the lower 0.38 m, fitted 2.5 deg off (as held-out physics seed
// 1016's run did), and too short for the test: a few returns behind it per scan. Across the
// line refitted through the returns on it, the steep returns behind it of all scans are
// reflections, where across the fitted line they land metres off; those behind a glass pane
// are none. Refitted and grown, the piece covers the mirror.
TEST(ReflectedPoints, AFarWallMirrorsPieceShowsItsReflectionsAcrossItsRefittedLine) {
  const rc::testing::EmulatedHistory h = farWallMirror();
  std::vector<std::vector<uint8_t>> labels(h.scans.size());
  for (size_t i = 0; i < h.scans.size(); ++i) labels[i] = h.scans[i]->prefilterLabels();
  const rc::ReflectionTest test(h.scans, labels);
  const rc::PostFilterOptions o;
  rc::GlobalSurface piece;
  piece.start = {18.386, 0.77};
  piece.end = {18.369, 0.39};
  const auto landingAcross = [&](const rc::ReflectionTest& t,
                                 const std::vector<std::shared_ptr<const rc::StoredScan>>& scans,
                                 const rc::GlobalSurface& line, const char* what) {
    const std::vector<rc::ReflectionTest::Landing> landing =
        t.landings(scans, line.start, line.end, o.surface_band, std::sin(o.reflection_test_angle),
                   line.length());
    EXPECT_EQ(landing.size(), 1u);
    std::printf("%s: %zu of %zu steep returns behind are reflections\n", what,
                landing[0].reflections, landing[0].behind);
    EXPECT_GE(landing[0].behind, static_cast<size_t>(rc::kMinLandingReturns)) << what;
    return static_cast<double>(landing[0].reflections) / std::max<size_t>(1, landing[0].behind);
  };
  EXPECT_LT(landingAcross(test, h.scans, piece, "the piece as fitted"), 0.2);
  rc::GlobalSurface refitted = piece;
  rc::refitLine(h.scans, o.surface_band, std::sin(o.angle_threshold), refitted);
  const double turn = std::abs(std::atan2(refitted.direction().x(), -refitted.direction().y()));
  std::printf("refitted %.2f deg off the mirror's line (fitted 2.56)\n", turn * 180.0 / M_PI);
  EXPECT_LT(turn, 0.3 * M_PI / 180.0);
  EXPECT_GE(landingAcross(test, h.scans, refitted, "refitted"), rc::kSpecularLanding);

  rc::GlobalSurface grown = refitted;
  test.extendSpecular(h.scans, o.surface_band, std::sin(o.angle_threshold), grown);
  std::printf("grown to %.2f .. %.2f (the mirror: 0.40 .. 1.75)\n",
              std::min(grown.start.y(), grown.end.y()), std::max(grown.start.y(), grown.end.y()));
  EXPECT_NEAR(std::min(grown.start.y(), grown.end.y()), 0.4, 0.15);
  EXPECT_NEAR(std::max(grown.start.y(), grown.end.y()), 1.75, 0.15);

  const EmulatedHistory glass = recordHistory("drive_by.yaml", 1400);
  std::vector<std::vector<uint8_t>> glass_labels(glass.scans.size());
  for (size_t i = 0; i < glass.scans.size(); ++i)
    glass_labels[i] = glass.scans[i]->prefilterLabels();
  const rc::ReflectionTest glass_test(glass.scans, glass_labels);
  rc::GlobalSurface pane;
  pane.start = {5.0, 0.0};
  pane.end = {6.2, 0.0};
  EXPECT_LT(landingAcross(glass_test, glass.scans, pane, "the glass pane"), 0.1);
}
