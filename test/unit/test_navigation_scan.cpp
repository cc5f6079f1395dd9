// The navigation scan on a scan of a UTM-30LX-EW's geometry in a small room, built beam by
// beam: a pane of glass 2 m ahead with a wall 5 m ahead behind it, a mirror 3 m ahead with its
// phantom room behind, drop-outs on the pane, and beams where no surface is, which must keep
// their first real return to the millimetre.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "reflection_classifier/evaluation/obstacle_grid.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/navigation_scan.h"

namespace rc = reflection_classifier;

namespace {

constexpr double kAngleMin = -3.0 * M_PI / 4.0, kIncrement = 0.25 * M_PI / 180.0;
constexpr size_t kBeams = 1081;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kBand = 0.05;
const rc::NavigationScanOptions kOptions;  // band 5 cm, corners closed within 15 cm

double angleOf(size_t beam) { return kAngleMin + kIncrement * beam; }
size_t beamAt(double degrees) {
  return static_cast<size_t>(std::lround((degrees * M_PI / 180.0 - kAngleMin) / kIncrement));
}

// A scan filled beam by beam with (range, label) echoes.
struct Builder {
  rc::EchoScan scan;
  std::vector<uint8_t> labels;
  size_t next = 0;

  Builder() {
    scan.angle_min = kAngleMin;
    scan.angle_increment = kIncrement;
    scan.range_min = 0.023;
    scan.range_max = 60.0;
    scan.offsets.push_back(0);
  }
  void beam(std::initializer_list<std::pair<float, uint8_t>> echoes) {
    for (const auto& [range, label] : echoes) {
      scan.ranges.push_back(range);
      scan.intensities.push_back(1000.0f + scan.ranges.size());
      labels.push_back(label);
    }
    scan.offsets.push_back(static_cast<uint32_t>(scan.ranges.size()));
    ++next;
  }
};

// The scene, sensor frame: a wall at x = 5 for beams within 60 deg of ahead; glass from (2, 0.5)
// to (2, 1.5); a mirror from (3, -1.5) to (3, -0.5); behind 60 deg nothing answers.
rc::SurfaceLine pane() {
  rc::SurfaceLine s;
  s.start = {2.0, 0.5};
  s.end = {2.0, 1.5};
  s.normal = {1.0, 0.0};
  s.offset = 2.0;
  s.on_label = rc::kTransparent;
  s.behind_label = rc::kTransparentAffected;
  return s;
}
rc::SurfaceLine mirror() {
  rc::SurfaceLine s;
  s.start = {3.0, -1.5};
  s.end = {3.0, -0.5};
  s.normal = {1.0, 0.0};
  s.offset = 3.0;
  s.on_label = rc::kMirror;
  s.behind_label = rc::kMirrorAffected;
  return s;
}

// Where the centre of beam i meets the line x = `x` between y0 and y1, else NaN.
double hitAt(size_t i, double x, double y0, double y1) {
  const double a = angleOf(i);
  if (std::cos(a) <= 0.0) return NAN;
  const double y = x * std::tan(a);
  return y >= y0 && y <= y1 ? x / std::cos(a) : NAN;
}
bool crossesPane(size_t i) { return !std::isnan(hitAt(i, 2.0, 0.5, 1.5)); }
bool crossesMirror(size_t i) { return !std::isnan(hitAt(i, 3.0, -1.5, -0.5)); }
float wallAt(size_t i) {
  const double a = angleOf(i);
  return std::abs(a) < M_PI / 3.0 ? static_cast<float>(5.0 / std::cos(a)) : kInf;
}

// The scene's scan: what each beam returns, with the post-filter's labels. Beams on the pane
// cycle through the four things glass does: an echo on it and the wall behind, a drop-out on it
// with only the wall, no return at all (error code), "no object". Beams on the mirror: an echo
// on it and a phantom, only a phantom, "no object" gone into the mirror, and one a person in
// front of the mirror stops at 1.2 m.
struct Scene {
  Builder b;
  size_t person = beamAt(-20.0);
  size_t noise_only = beamAt(-50.0), phantom_only = beamAt(-45.0), error_only = beamAt(-40.0);

  Scene() {
    for (size_t i = 0; i < kBeams; ++i) {
      const float wall = wallAt(i);
      if (crossesPane(i)) {
        const float on = static_cast<float>(hitAt(i, 2.0, 0.5, 1.5));
        switch (i % 4) {
          case 0:
            b.beam({{on + 0.004f, rc::kTransparent}, {wall, rc::kTransparentAffected}});
            break;
          case 1:
            b.beam({{wall, rc::kTransparentAffected}});
            break;
          case 2:
            b.beam({{kNaN, rc::kNoise}});
            break;
          default:
            b.beam({{kInf, rc::kValid}});
        }
      } else if (i == person) {
        b.beam({{1.2f, rc::kValid}, {4.6f, rc::kMirrorAffected}});
      } else if (crossesMirror(i)) {
        const float on = static_cast<float>(hitAt(i, 3.0, -1.5, -0.5));
        switch (i % 3) {
          case 0:
            b.beam({{on - 0.01f, rc::kMirror}, {on + 1.7f, rc::kMirrorAffected}});
            break;
          case 1:
            b.beam({{on + 2.3f, rc::kMirrorAffected}});
            break;
          default:
            b.beam({{kInf, rc::kMirrorAffected}});
        }
      } else if (i == noise_only) {
        b.beam({{3.3f, rc::kNoise}});
      } else if (i == phantom_only) {
        b.beam({{7.1f, rc::kAffected}});  // behind a surface no run has typed yet
      } else if (i == error_only) {
        b.beam({{kNaN, rc::kNoise}});
      } else {
        b.beam({{wall, rc::kValid}});
      }
    }
  }
  rc::NavigationScan navigation(const std::vector<rc::SurfaceLine>& surfaces) const {
    rc::NavigationScan out;
    rc::navigationScan(b.scan, b.labels, surfaces, kOptions, out);
    return out;
  }
};

}  // namespace

TEST(NavigationScan, ThePaneStopsEveryBeamThatCrossesIt) {
  const Scene scene;
  const rc::NavigationScan nav = scene.navigation({pane(), mirror()});
  ASSERT_EQ(nav.ranges.size(), kBeams);
  size_t crossing = 0, dropped_out = 0;
  for (size_t i = 0; i < kBeams; ++i) {
    if (!crossesPane(i)) continue;
    ++crossing;
    const double on = hitAt(i, 2.0, 0.5, 1.5);
    // The echo on the pane, 4 mm behind the crossing, is the pane measured: taken as it is.
    const double expected = i % 4 == 0 ? on + 0.004 : on;
    EXPECT_NEAR(nav.ranges[i], expected, 1e-4) << "beam " << i;
    dropped_out += i % 4 != 0;
  }
  // atan(0.25) to atan(0.75) rad: 22.8 deg of beams, 91 of them; 69 without an echo on it.
  EXPECT_EQ(crossing, 91u);
  EXPECT_EQ(dropped_out, 69u);
}

TEST(NavigationScan, AMirrorHidesItsPhantomsBehindItsCrossing) {
  const Scene scene;
  const rc::NavigationScan nav = scene.navigation({pane(), mirror()});
  size_t crossing = 0;
  for (size_t i = 0; i < kBeams; ++i) {
    if (!crossesMirror(i)) continue;
    ++crossing;
    const double on = hitAt(i, 3.0, -1.5, -0.5);
    if (i == scene.person) {
      EXPECT_FLOAT_EQ(nav.ranges[i], 1.2f);  // the person in front is the obstacle
      EXPECT_FLOAT_EQ(nav.intensities[i], scene.b.scan.intensities[scene.b.scan.offsets[i]]);
      continue;
    }
    // The echo on the mirror 1 cm in front of the crossing is taken; phantoms never are.
    EXPECT_NEAR(nav.ranges[i], i % 3 == 0 ? on - 0.01 : on, 1e-4) << "beam " << i;
    EXPECT_LE(nav.ranges[i], on + kBand) << "beam " << i;
  }
  // atan(-0.5) to atan(-1/6) rad: 17.1 deg, 69 beams.
  EXPECT_EQ(crossing, 69u);
}

TEST(NavigationScan, BeamsWhereNoSurfaceIsAreNeverShortened) {
  const Scene scene;
  const rc::NavigationScan with = scene.navigation({pane(), mirror()});
  const rc::NavigationScan without = scene.navigation({});
  size_t compared = 0;
  for (size_t i = 0; i < kBeams; ++i) {
    if (crossesPane(i) || crossesMirror(i)) continue;
    if (i == scene.noise_only || i == scene.phantom_only || i == scene.error_only) continue;
    ++compared;
    // Bit for bit the first real return: the wall at 5 m, or +inf past 60 deg.
    EXPECT_EQ(with.ranges[i], wallAt(i)) << "beam " << i;
    EXPECT_EQ(without.ranges[i], wallAt(i)) << "beam " << i;
  }
  EXPECT_EQ(compared, kBeams - 91 - 69 - 3);
  // The first and last beams next to the pane pass beside its ends.
  const size_t first = beamAt(std::atan(0.25) * 180.0 / M_PI) - 1;
  ASSERT_FALSE(crossesPane(first));
  EXPECT_FLOAT_EQ(with.ranges[first], wallAt(first));
  // Crossings are counted where they give the range, not where an echo on the surface does.
  size_t at_surfaces = 0;
  for (size_t i = 0; i < kBeams; ++i)
    at_surfaces +=
        (crossesPane(i) && i % 4 != 0) || (crossesMirror(i) && i % 3 != 0 && i != scene.person);
  EXPECT_EQ(with.at_surfaces, at_surfaces);
  EXPECT_EQ(without.at_surfaces, 0u);
}

TEST(NavigationScan, UntrustedReturnsAreNaNAndNothingIsInfinity) {
  const Scene scene;
  const rc::NavigationScan nav = scene.navigation({pane(), mirror()});
  EXPECT_TRUE(std::isnan(nav.ranges[scene.noise_only]));
  EXPECT_TRUE(std::isnan(nav.ranges[scene.phantom_only]));
  EXPECT_TRUE(std::isnan(nav.ranges[scene.error_only]));
  EXPECT_EQ(nav.ranges[beamAt(-100.0)], kInf);
  EXPECT_EQ(nav.intensities[beamAt(-100.0)], 0.0f);
  // Without known surfaces the beams through the pane keep what they saw through it, those
  // into the mirror keep the echo on it, and phantoms stay out.
  const rc::NavigationScan unknown = scene.navigation({});
  for (size_t i = 0; i < kBeams; ++i) {
    if (crossesPane(i) && i % 4 == 1) {
      EXPECT_EQ(unknown.ranges[i], wallAt(i));
    }
    if (crossesMirror(i) && i != scene.person) {
      if (i % 3 == 0)
        EXPECT_NEAR(unknown.ranges[i], hitAt(i, 3.0, -1.5, -0.5) - 0.01, 1e-4);
      else
        EXPECT_TRUE(std::isnan(unknown.ranges[i])) << "beam " << i;
    }
  }
}

TEST(NavigationScan, SurfacesInTheFixedFramePlacedByThePose) {
  const Scene scene;
  // The sensor at (10, 4) facing +y: its x axis is the map's y axis.
  const rc::Pose2D pose{10.0, 4.0, M_PI / 2};
  const auto toMap = [&](const rc::SurfaceLine& s, rc::Material material) {
    rc::GlobalSurface g;
    g.id = 1;
    g.start = pose.apply(s.start);
    g.end = pose.apply(s.end);
    g.material = material;
    return g;
  };
  rc::NavigationScan in_map, in_sensor;
  rc::navigationScan(scene.b.scan, scene.b.labels,
                     {toMap(pane(), rc::Material::kGlass), toMap(mirror(), rc::Material::kMetal)},
                     pose, kOptions, in_map);
  in_sensor = scene.navigation({pane(), mirror()});
  for (size_t i = 0; i < kBeams; ++i) {
    if (!std::isfinite(in_sensor.ranges[i])) {
      EXPECT_EQ(std::isnan(in_map.ranges[i]), std::isnan(in_sensor.ranges[i])) << "beam " << i;
      EXPECT_EQ(std::isinf(in_map.ranges[i]), std::isinf(in_sensor.ranges[i])) << "beam " << i;
    } else {
      EXPECT_NEAR(in_map.ranges[i], in_sensor.ranges[i], 1e-4) << "beam " << i;
    }
  }
  // A surface whose material no run has decided stops no beam.
  rc::NavigationScan untyped;
  rc::navigationScan(scene.b.scan, scene.b.labels, {toMap(pane(), rc::Material::kUnknown)}, pose,
                     kOptions, untyped);
  EXPECT_EQ(untyped.at_surfaces, 0u);
}

TEST(NavigationScan, CrossingRange) {
  const rc::SurfaceLine s = pane();
  EXPECT_NEAR(rc::crossingRange(Eigen::Vector2d(2.0, 1.0).normalized(), s), std::sqrt(5.0), 1e-12);
  EXPECT_EQ(rc::crossingRange({1.0, 0.0}, s), HUGE_VAL);  // beside its end
  EXPECT_EQ(rc::crossingRange({-2.0 / std::sqrt(5.0), -1.0 / std::sqrt(5.0)}, s), HUGE_VAL);
  EXPECT_EQ(rc::crossingRange({0.0, 1.0}, s), HUGE_VAL);  // parallel
  // Beyond the scanner's range a surface stops nothing: REP-117's +inf says the same.
  rc::SurfaceLine far = s;
  far.start *= 40.0;
  far.end *= 40.0;
  Builder b;
  for (size_t i = 0; i < kBeams; ++i) b.beam({{kInf, rc::kValid}});
  rc::NavigationScan nav;
  rc::navigationScan(b.scan, b.labels, {far}, kOptions, nav);
  EXPECT_EQ(nav.at_surfaces, 0u);
  EXPECT_EQ(nav.ranges[beamAt(20.0)], kInf);
}

// A glass case's corner as a run fits it: both panes end 5 cm before the corner at (2, 1). A
// beam through the gap is stopped once the corner is closed; the panes' free ends stay.
TEST(NavigationScan, FittedPanesMeetAtTheirCorner) {
  rc::SurfaceLine front = pane(), side;  // front: x = 2 from y = 0.5 to 1.5
  front.end = {2.0, 0.95};
  side.start = {2.05, 1.0};
  side.end = {3.5, 1.0};
  const std::vector<rc::SurfaceLine> closed = rc::closeCorners({front, side}, 0.15);
  ASSERT_EQ(closed.size(), 2u);
  // Both reach 1 cm past the corner, along their own lines.
  EXPECT_NEAR((closed[0].end - Eigen::Vector2d(2.0, 1.01)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((closed[1].start - Eigen::Vector2d(1.99, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(closed[0].start, front.start);
  EXPECT_EQ(closed[1].end, side.end);
  // Ends farther from the corner than the margin are not the corner's.
  const std::vector<rc::SurfaceLine> apart = rc::closeCorners({front, side}, 0.04);
  EXPECT_EQ(apart[0].end, front.end);
  EXPECT_EQ(apart[1].start, side.start);
  // Nearly parallel surfaces (a pane and the next one along a wall) have no corner.
  rc::SurfaceLine along = front;
  along.start = {2.01, 1.0};
  along.end = {2.02, 2.0};
  EXPECT_EQ(rc::closeCorners({front, along}, 0.15)[0].end, front.end);

  // The beam at 26.57 deg runs through the gap (y = 0.9975 at x = 2, x = 2.0 at y = 1).
  Builder b;
  for (size_t i = 0; i < kBeams; ++i) b.beam({{kInf, rc::kValid}});
  const size_t gap = beamAt(std::atan2(1.0, 2.0) * 180.0 / M_PI);
  rc::NavigationScan open, shut;
  rc::NavigationScanOptions no_corners;
  no_corners.corner = 0.0;
  rc::navigationScan(b.scan, b.labels, {front, side}, no_corners, open);
  rc::navigationScan(b.scan, b.labels, {front, side}, kOptions, shut);
  EXPECT_EQ(open.ranges[gap], kInf);
  EXPECT_NEAR(shut.ranges[gap],
              rc::crossingRange({std::cos(angleOf(gap)), std::sin(angleOf(gap))}, closed[0]), 1e-5);
  EXPECT_LT(shut.ranges[gap], 2.25f);
}

// The obstacle layer the rostest builds from the scan: a wall 2 m ahead marked, the cells on
// the way cleared, +inf clearing to the raytrace range, NaN doing nothing.
TEST(NavigationScan, ObstacleGridClearsThenMarksAsACostmap) {
  namespace ev = rc::evaluation;
  ev::ObstacleGrid grid(0.05, {-5.0, -5.0}, {5.0, 5.0});
  ev::ObstacleRanges limits;
  limits.obstacle_range = limits.raytrace_range = 4.0;
  // Three beams: ahead to a wall at 2 m, +inf to the left, NaN to the right.
  const std::vector<float> first = {kNaN, 2.0f, kInf};
  grid.addScan({0.0, 0.0, 0.0}, -M_PI / 2, M_PI / 2, first, 0.02, 30.0, limits);
  EXPECT_TRUE(grid.occupied({2.01, 0.01}));
  EXPECT_EQ(grid.occupiedCells().size(), 1u);
  // Something seen once at 1 m to the right and at 3 m to the left...
  grid.addScan({0.0, 0.0, 0.0}, -M_PI / 2, M_PI / 2, {1.0f, kNaN, 3.0f}, 0.02, 30.0, limits);
  EXPECT_TRUE(grid.occupied({0.01, -0.99}));
  EXPECT_TRUE(grid.occupied({0.01, 3.01}));
  // ...is kept by NaN and cleared by +inf; the wall ahead stays, 2 m is within its cell's
  // neighbourhood.
  grid.addScan({0.0, 0.0, 0.0}, -M_PI / 2, M_PI / 2, first, 0.02, 30.0, limits);
  EXPECT_TRUE(grid.occupied({0.01, -0.99}));
  EXPECT_FALSE(grid.occupied({0.01, 3.01}));
  EXPECT_TRUE(grid.occupiedNear({1.97, 0.0}, 1));
  EXPECT_FALSE(grid.occupiedNear({1.5, 0.0}, 1));
}

// Labels of another scan (one short) judge none of this one's beams.
TEST(NavigationScan, LabelsThatAreNotTheScansGiveNaN) {
  Scene scene;
  std::vector<uint8_t> labels = scene.b.labels;
  labels.pop_back();
  rc::NavigationScan nav;
  rc::navigationScan(scene.b.scan, labels, {pane(), mirror()}, kOptions, nav);
  ASSERT_EQ(nav.ranges.size(), kBeams);
  for (float r : nav.ranges) EXPECT_TRUE(std::isnan(r));
}
