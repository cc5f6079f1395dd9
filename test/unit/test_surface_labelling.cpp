// Labels of stored scans against global surfaces: on and behind by material, in front left
// alone, corners and beams beside a surface untouched, grazing glass seen as a mirror, and the
// evidence a pass collects.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

#include "emulated_history.h"
#include "reflection_classifier/emulator/world.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/surface_labelling.h"
#include "surface_along.h"

namespace rc = reflection_classifier;

namespace {

// A scan from the origin facing +x: beams from `from` to `to` (rad); each beam's returns from
// `ranges(angle)` with intensities 1000, 2000, ...
// `prefilter_label(k)` gives the pre-filter's label of return k (VALID when not given).
template <typename Ranges>
std::shared_ptr<rc::StoredScan> scanOf(double from, double to, double step, Ranges ranges,
                                       uint8_t (*prefilter_label)(size_t) = nullptr) {
  rc::EchoScan scan;
  scan.angle_min = from;
  scan.angle_increment = step;
  scan.offsets.push_back(0);
  for (double a = from; a <= to + 1e-9; a += step) {
    int echo = 0;
    for (float r : ranges(a)) {
      scan.ranges.push_back(r);
      scan.intensities.push_back(1000.0f * ++echo);
    }
    scan.offsets.push_back(static_cast<uint32_t>(scan.ranges.size()));
  }
  std::vector<uint8_t> labels(scan.returns(), rc::kValid);
  for (size_t k = 0; prefilter_label && k < labels.size(); ++k) labels[k] = prefilter_label(k);
  return rc::StoredScan::fromScan(scan, labels, rc::Pose2D(), 0);
}

// Two returns on every beam: a surface along x = 2 and what lies behind it along x = 3.
std::vector<float> twoLines(double a) {
  return {static_cast<float>(2 / std::cos(a)), static_cast<float>(3 / std::cos(a))};
}

using rc::testing::along;

// Second returns of two-return beams behind the pane along y = 1 (x from 0.5 to 12): how many
// are labelled reflections and how many seen through the glass.
std::pair<size_t, size_t> behindPaneAtY1(const rc::StoredScan& scan,
                                         const rc::PointDensity* real_returns) {
  std::vector<uint8_t> labels;
  rc::labelAgainstGlobalSurfaces(scan, {along({0.5, 1}, {12, 1}, rc::Material::kGlass)},
                                 rc::PostFilterOptions(), real_returns,
                                 rc::PrefilterVerdicts::kKept, labels);
  size_t reflections = 0, seen_through = 0;
  for (size_t b = 0; b < scan.beams(); ++b) {
    if (scan.echoes(b) != 2) continue;
    reflections += labels[scan.firstReturn(b) + 1] == rc::kMirrorAffected;
    seen_through += labels[scan.firstReturn(b) + 1] == rc::kTransparentAffected;
  }
  return {reflections, seen_through};
}

}  // namespace

TEST(SurfaceLabelling, GlassPaneOnAndBehindAndBeside) {
  // A pane at x = 2 (|y| <= 1) before a wall at x = 3.
  const auto scan = scanOf(-0.7, 0.7, 0.005, [](double a) {
    std::vector<float> r;
    if (std::abs(std::tan(a)) * 2 <= 1.0) r.push_back(static_cast<float>(2 / std::cos(a)));
    r.push_back(static_cast<float>(3 / std::cos(a)));
    return r;
  });
  std::vector<uint8_t> labels;
  rc::labelAgainstGlobalSurfaces(*scan, {along({2, -1}, {2, 1}, rc::Material::kGlass)},
                                 rc::PostFilterOptions(), nullptr, rc::PrefilterVerdicts::kKept,
                                 labels);
  size_t on = 0, behind = 0, beside_valid = 0, beside = 0;
  for (size_t b = 0; b < scan->beams(); ++b) {
    const double a = scan->angle(b);
    const uint32_t k = scan->firstReturn(b);
    if (std::abs(std::tan(a)) * 2 < 0.8) {  // away from the pane's corners
      on += labels[k] == rc::kTransparent;
      behind += labels[k + 1] == rc::kTransparentAffected;
    } else if (std::abs(std::tan(a)) * 2 > 1.05) {
      ++beside;
      beside_valid += labels[k] == rc::kValid;
    }
  }
  EXPECT_GT(on, 100u);
  EXPECT_EQ(on, behind);
  EXPECT_GT(beside, 20u);
  EXPECT_EQ(beside_valid, beside);
}

TEST(SurfaceLabelling, GlassAtGrazingIncidenceReflects) {
  // A pane along y = 1 from x = 1 to 6; beams at 15 degrees meet it within 20 degrees of its
  // plane (a reflection behind), beams at 40 degrees do not (seen through).
  const auto scan = scanOf(0.0, 0.8, 0.01, [](double a) {
    std::vector<float> r;
    if (a > 0.17 && a < 0.78) {
      r.push_back(static_cast<float>(1 / std::sin(a)));
      r.push_back(static_cast<float>(1 / std::sin(a) + 1.0));
    }
    return r;
  });
  std::vector<uint8_t> labels;
  const auto behindAt = [&](double angle) {
    const size_t b = static_cast<size_t>(std::lround(angle / 0.01));
    return labels[scan->firstReturn(b) + 1];
  };
  rc::labelAgainstGlobalSurfaces(*scan, {along({1, 1}, {6, 1}, rc::Material::kGlass)},
                                 rc::PostFilterOptions(), nullptr, rc::PrefilterVerdicts::kKept,
                                 labels);
  EXPECT_EQ(behindAt(0.26), rc::kMirrorAffected);
  EXPECT_EQ(behindAt(0.70), rc::kTransparentAffected);
  // Untyped (a display case's pane with no I2/I1 measured), a surface reflects there all the
  // same.
  rc::labelAgainstGlobalSurfaces(*scan, {along({1, 1}, {6, 1}, rc::Material::kUnknown)},
                                 rc::PostFilterOptions(), nullptr, rc::PrefilterVerdicts::kKept,
                                 labels);
  EXPECT_EQ(behindAt(0.26), rc::kMirrorAffected);
  EXPECT_EQ(behindAt(0.70), rc::kAffected);
}

// A mirror flush in a wall along y = 1, its ends found exactly (x = 1 and 3), seen from the
// origin with beams 0.02 rad apart. The beam at 0.32 rad crosses the line 1.9 cm past the end,
// with half of its angular cell on the mirror: its return behind is a phantom, while its return
// on the line is the wall and no evidence. The beam at 0.30 rad passes 23 cm beside the end:
// the surface says nothing about it.
TEST(SurfaceLabelling, BeamsMeetingAnEndWithPartOfTheirCell) {
  const auto crossing = [](double a) { return 1.0 / std::sin(a); };
  const auto scan = scanOf(0.1, 0.9, 0.02, [&](double a) {
    const float on = static_cast<float>(crossing(a)), behind = static_cast<float>(crossing(a) + 1);
    if (std::abs(a - 0.32) < 1e-6) return std::vector<float>{on, behind};
    if (std::abs(a - 0.30) < 1e-6) return std::vector<float>{behind};
    const double x = 1.0 / std::tan(a);
    return x >= 1.0 && x <= 3.0 ? std::vector<float>{behind} : std::vector<float>{on};
  });
  std::vector<rc::SurfaceEvidence> evidence(1);
  std::vector<uint8_t> labels;
  rc::labelScan(*scan, 0, {along({1, 1}, {3, 1}, rc::Material::kMirror)}, rc::PostFilterOptions(),
                nullptr, rc::PrefilterVerdicts::kDropped, labels, &evidence);
  const auto firstAt = [&](double angle) {
    return scan->firstReturn(static_cast<size_t>(std::lround((angle - 0.1) / 0.02)));
  };
  EXPECT_EQ(labels[firstAt(0.32)], rc::kValid);
  EXPECT_EQ(labels[firstAt(0.32) + 1], rc::kMirrorAffected);
  EXPECT_EQ(labels[firstAt(0.30)], rc::kValid);
  EXPECT_EQ(labels[firstAt(0.34)], rc::kMirrorAffected);
  // The behind points of the beams whose centre meets the mirror only.
  ASSERT_EQ(evidence[0].behind.size(), 1u);
  const rc::BehindPoints& behind = evidence[0].behind[0];
  for (const Eigen::Vector2d& p : behind.points(*scan, behind.returns.size()))
    EXPECT_LE(p.x() / p.y(), 3.0 + 1e-6) << p.transpose();
}

TEST(SurfaceLabelling, EvidenceOfAPass) {
  const auto scan = scanOf(-0.3, 0.3, 0.005, twoLines);
  std::vector<rc::SurfaceEvidence> evidence(1);
  std::vector<uint8_t> labels;
  rc::labelScan(*scan, 7, {along({2, -1}, {2, 1}, rc::Material::kUnknown)}, rc::PostFilterOptions(),
                nullptr, rc::PrefilterVerdicts::kDropped, labels, &evidence);
  EXPECT_EQ(evidence[0].observations, 1);
  EXPECT_GT(evidence[0].phong.samples(), 100u);
  ASSERT_EQ(evidence[0].factors.size(), 1u);
  EXPECT_NEAR(evidence[0].factors[0], 2.0, 1e-6);  // I2 / I1 = 2000 / 1000
  ASSERT_EQ(evidence[0].behind.size(), 1u);
  EXPECT_EQ(evidence[0].behind[0].scan, 7u);
  EXPECT_NEAR(evidence[0].behind[0].points(*scan, 1).front().x(), 3.0, 0.01);
  EXPECT_EQ(labels[scan->firstReturn(60)], rc::kReflective);
  EXPECT_EQ(labels[scan->firstReturn(60) + 1], rc::kAffected);
}

TEST(SurfaceLabelling, NoViewFromOnTheLine) {
  const auto scan = scanOf(-0.3, 0.3, 0.005, [](double) { return std::vector<float>{1.0f}; });
  rc::SegmentView view;
  EXPECT_FALSE(rc::viewSegment(*scan, {-1, 0}, {1, 0}, view));
  EXPECT_TRUE(rc::viewSegment(*scan, {2, -1}, {2, 1}, view));
  EXPECT_NEAR(view.offset, 2.0, 1e-9);
}

// Glass reflects from about 62 degrees of incidence on, before angle_threshold: behind a pane
// along y = 1, a return 21 to 25 degrees off its plane is a reflection when its mirror image
// lies on what the same scan sees directly (a wall along y = -1), and seen through the pane
// when nothing is there.
TEST(SurfaceLabelling, BehindGlassWhatMirrorsOntoTheScanIsAReflection) {
  const auto labelled = [](double behind_y) {
    const auto scan = scanOf(-1.2, 0.8, 0.004, [&](double a) {
      std::vector<float> r;
      if (a < -0.08) r.push_back(static_cast<float>(1 / std::sin(-a)));  // the wall, y = -1
      if (a > 0.37 && a < 0.44) {
        r.push_back(static_cast<float>(1 / std::sin(a)));         // the pane
        r.push_back(static_cast<float>(behind_y / std::sin(a)));  // behind it
      }
      return r;
    });
    return behindPaneAtY1(*scan, nullptr);
  };
  const auto [mirrored, none] = labelled(3.0);  // the image of y = 3 is y = -1
  EXPECT_GT(mirrored, 12u);
  EXPECT_LE(none, mirrored / 10);
  const auto [no_image, through] = labelled(2.5);  // y = -0.5: nothing there
  EXPECT_EQ(no_image, 0u);
  EXPECT_GT(through, 12u);
}

// A type the pre-filter took from an early run's surface gives way to the current surfaces.
TEST(SurfaceLabelling, StaleTypesFromKnownSurfacesAreRetyped) {
  // An early run took the pane for a mirror; the pre-filter typed its returns so.
  auto scan = scanOf(-0.3, 0.3, 0.01, twoLines, [](size_t k) {
    return k % 2 == 0 ? uint8_t{rc::kMirror} : uint8_t{rc::kMirrorAffected};
  });
  std::vector<uint8_t> labels;
  rc::labelAgainstGlobalSurfaces(*scan, {along({2, -1}, {2, 1}, rc::Material::kGlass)},
                                 rc::PostFilterOptions(), nullptr, rc::PrefilterVerdicts::kKept,
                                 labels);
  size_t through = 0, on = 0;
  for (size_t k = 0; k < labels.size(); ++k) {
    through += labels[k] == rc::kTransparentAffected;
    on += labels[k] == rc::kTransparent;
  }
  EXPECT_EQ(through, scan->beams());
  EXPECT_GE(on, scan->beams() - 4);  // all but the corners' returns
}

// The same reflections when this scan does not see what they mirror (the wall along y = -1 lies
// outside its beams): the history's real returns hold the image. A point that itself lies on
// solidly real returns is a wall seen through the pane, also where its image is real.
TEST(SurfaceLabelling, BehindGlassWhatMirrorsOntoTheHistoryIsAReflection) {
  const auto scan = scanOf(0.3, 0.5, 0.004, [&](double a) {
    std::vector<float> r;
    if (a > 0.37 && a < 0.44) {
      r.push_back(static_cast<float>(1 / std::sin(a)));  // the pane, y = 1
      r.push_back(static_cast<float>(3 / std::sin(a)));  // behind it, y = 3
    }
    return r;
  });
  const auto reflectionsWith = [&](const rc::PointDensity* real) {
    return behindPaneAtY1(*scan, real);
  };
  // Real returns every centimetre along y = -1, and then also along y = 3.
  std::vector<Eigen::Vector2d> wall;
  for (double x = 0.0; x < 12.0; x += 0.01) wall.emplace_back(x, -1.0);
  const rc::PointDensity below(wall, 0.05);
  // The same wall seen only behind another surface (through a glass partition): still there.
  const rc::PointDensity below_seen_behind({}, 0.05, wall);
  for (double x = 0.0; x < 12.0; x += 0.01) wall.emplace_back(x, 3.0);
  const rc::PointDensity both(wall, 0.05);

  const auto [alone, through_alone] = reflectionsWith(nullptr);
  EXPECT_EQ(alone, 0u);
  EXPECT_GT(through_alone, 12u);
  const auto [mirrored, through] = reflectionsWith(&below);
  EXPECT_GT(mirrored, 12u);
  EXPECT_EQ(through, 0u);
  const auto [mirrored_behind, through_behind] = reflectionsWith(&below_seen_behind);
  EXPECT_GT(mirrored_behind, 12u);
  EXPECT_EQ(through_behind, 0u);
  const auto [on_real, through_real] = reflectionsWith(&both);
  EXPECT_EQ(on_real, 0u);
  EXPECT_GT(through_real, 12u);
}

// Where no global surface lies, a run drops the pre-filter's verdicts of one scan; a scan no run
// has covered keeps them. NOISE stays either way.
TEST(SurfaceLabelling, PrefilterVerdictsGoInARunAndStayBeforeIt) {
  auto scan = scanOf(-0.3, 0.3, 0.01, twoLines, [](size_t k) {
    return k == 0       ? uint8_t{rc::kNoise}
           : k % 2 == 0 ? uint8_t{rc::kReflective}
                        : uint8_t{rc::kAffected};
  });
  std::vector<uint8_t> kept, dropped;
  rc::labelAgainstGlobalSurfaces(*scan, {}, rc::PostFilterOptions(), nullptr,
                                 rc::PrefilterVerdicts::kKept, kept);
  rc::labelAgainstGlobalSurfaces(*scan, {}, rc::PostFilterOptions(), nullptr,
                                 rc::PrefilterVerdicts::kDropped, dropped);
  EXPECT_EQ(kept, scan->prefilterLabels());
  EXPECT_EQ(dropped[0], rc::kNoise);
  for (size_t k = 1; k < dropped.size(); ++k) EXPECT_EQ(dropped[k], rc::kValid) << k;
}

TEST(CountCrossings, BeamsThatMeetTheLineAndBeamsThatPassItOpen) {
  // The wall along x = 4 answers except for |y| < 0.3, where beams bring nothing back or a
  // return 2 m behind; beams toward |y| > 0.55 meet a box 1 m in front.
  const auto scan = scanOf(-0.3, 0.3, 0.25 * M_PI / 180.0, [](double a) {
    const double wall = 4.0 / std::cos(a), y = 4.0 * std::tan(a);
    if (std::abs(y) > 0.55) return std::vector<float>{static_cast<float>(wall - 1.0)};
    if (std::abs(y) >= 0.3) return std::vector<float>{static_cast<float>(wall)};
    return y < 0 ? std::vector<float>{std::numeric_limits<float>::infinity()}
                 : std::vector<float>{static_cast<float>(wall + 2.0)};
  });
  const rc::LineCrossings counts =
      rc::countCrossings({scan}, {4, -0.8}, {4, 0.8}, 0.05, 0.5, 0.1, 100);
  ASSERT_EQ(counts.on.size(), 16u);
  for (size_t i = 0; i < 16; ++i) {
    const double y = -0.8 + 0.1 * (i + 0.5);
    if (std::abs(y) > 0.6) {
      EXPECT_EQ(counts.on[i] + counts.open[i], 0) << "bin at y " << y;
    } else if (std::abs(y) < 0.25) {
      EXPECT_EQ(counts.on[i], 0) << "bin at y " << y;
      EXPECT_GT(counts.open[i], 4) << "bin at y " << y;
    } else if (std::abs(y) > 0.35 && std::abs(y) < 0.5) {
      EXPECT_EQ(counts.open[i], 0) << "bin at y " << y;
      EXPECT_GT(counts.on[i], 4) << "bin at y " << y;
    }
  }
}

namespace {

// The drive-by along a 1.2 m pane (5 .. 6.2 m along y = 0) with an aisle behind it
// (worlds/drive_by.yaml), the pane's glass turning into a mirror from `grazing_deg` of incidence
// on.
rc::testing::EmulatedHistory paneDriveBy(double grazing_deg) {
  rc::emulator::World world = rc::emulator::loadWorld(std::string(WORLDS_DIR) + "/drive_by.yaml");
  for (rc::emulator::Segment& segment : world.segments)
    if (segment.material_name == "glass") segment.material.grazing_angle_deg = grazing_deg;
  return rc::testing::recordHistory(world, 1000);
}

struct PaneVerdicts {
  double reflection_angle = 0.0;
  size_t phantoms = 0, phantoms_kept = 0, seen_through = 0, seen_through_kept = 0;
  size_t kept_at_fixed_angle = 0;  // phantoms kept with glass_reflection_angle alone
};

// A run's view of the pane: the evidence pass, the real returns, the measured angle, and the
// final labels with it against the truth.
PaneVerdicts paneVerdicts(double grazing_deg) {
  const rc::testing::EmulatedHistory h = paneDriveBy(grazing_deg);
  rc::GlobalSurface pane;
  pane.start = {5.0, 0.0};
  pane.end = {6.2, 0.0};
  const rc::PostFilterOptions options;
  std::vector<rc::SurfaceEvidence> evidence(1);
  std::vector<std::vector<uint8_t>> labels(h.scans.size());
  for (size_t i = 0; i < h.scans.size(); ++i)
    rc::labelScan(*h.scans[i], i, {pane}, options, nullptr, rc::PrefilterVerdicts::kScanOwn,
                  labels[i], &evidence);
  const rc::ReflectionTest reflections(h.scans, labels);
  PaneVerdicts out;
  out.reflection_angle =
      rc::reflectionAngleOf(pane, evidence[0].behind, h.scans, *reflections.realReturns(), options);
  pane.material = rc::Material::kGlass;
  rc::GlobalSurface fixed_angle = pane;
  pane.reflection_angle = out.reflection_angle;
  std::vector<uint8_t> at_fixed_angle;
  for (size_t i = 0; i < h.scans.size(); ++i) {
    rc::labelScan(*h.scans[i], i, {pane}, options, reflections.realReturns().get(),
                  rc::PrefilterVerdicts::kDropped, labels[i], nullptr);
    rc::labelScan(*h.scans[i], i, {fixed_angle}, options, reflections.realReturns().get(),
                  rc::PrefilterVerdicts::kDropped, at_fixed_angle, nullptr);
    for (size_t k = 0; k < labels[i].size(); ++k) {
      const bool kept = rc::keptAsReal(labels[i][k]);
      if (h.truth[i][k] == rc::kMirrorAffected)
        out.kept_at_fixed_angle += rc::keptAsReal(at_fixed_angle[k]);
      if (h.truth[i][k] == rc::kMirrorAffected) {
        ++out.phantoms;
        out.phantoms_kept += kept;
      } else if (h.truth[i][k] == rc::kTransparentAffected) {
        ++out.seen_through;
        out.seen_through_kept += kept;
      }
    }
  }
  std::printf(
      "glass mirroring from %.0f deg: reflects within %.1f deg of its plane, %zu of %zu "
      "phantoms kept (%zu at glass_reflection_angle), %zu of %zu returns seen through it "
      "kept\n",
      grazing_deg, out.reflection_angle * 180.0 / M_PI, out.phantoms_kept, out.phantoms,
      out.kept_at_fixed_angle, out.seen_through_kept, out.seen_through);
  return out;
}

}  // namespace

// Glass mirrors from an incidence its coating decides. A pane mirroring from 55 deg (35 deg to
// its plane) shows it in its own returns behind: the run measures the angle, and the phantoms
// between 30 and 35 deg go, which glass_reflection_angle (30 deg) kept as objects. A pane
// mirroring from 70 deg keeps glass_reflection_angle. The objects seen through either stay.
TEST(SurfaceLabelling, APaneReflectsUpToTheAngleItsReturnsShow) {
  const double deg = M_PI / 180.0;
  const PaneVerdicts wide = paneVerdicts(55.0);
  EXPECT_GT(wide.reflection_angle, 33.0 * deg);
  EXPECT_LT(wide.reflection_angle, 37.0 * deg);
  ASSERT_GT(wide.phantoms, 200u);
  EXPECT_GT(wide.kept_at_fixed_angle, 0.1 * wide.phantoms);
  EXPECT_LT(wide.phantoms_kept, 0.02 * wide.phantoms);
  EXPECT_GT(wide.seen_through_kept, 0.95 * wide.seen_through);
  const PaneVerdicts narrow = paneVerdicts(70.0);
  EXPECT_DOUBLE_EQ(narrow.reflection_angle, rc::PostFilterOptions().glass_reflection_angle);
  EXPECT_GT(narrow.seen_through_kept, 0.95 * narrow.seen_through);
}
