// Shared geometry: line fit, segment ends, the beam sector of a segment against a brute-force
// reference over a sweep (first and last beams included), degenerate scan geometry, verdicts.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "reflection_classifier/surface_geometry.h"

namespace rc = reflection_classifier;

TEST(SurfaceGeometry, LineFitNormalPointsAwayFromTheSensor) {
  std::vector<Eigen::Vector2d> points;
  std::vector<int> indices;
  for (int i = 0; i <= 10; ++i) {
    points.emplace_back(-1.0 + 0.2 * i, 2.0 + (i % 2 ? 0.001 : -0.001));
    indices.push_back(i);
  }
  const rc::LineFit fit = rc::fitLine(points, indices);
  EXPECT_NEAR(fit.normal.y(), 1.0, 1e-4);
  EXPECT_NEAR(fit.offset, 2.0, 1e-3);
  Eigen::Vector2d start, end;
  rc::segmentEnds(fit, points, indices, start, end);
  EXPECT_NEAR(std::abs(end.x() - start.x()), 2.0, 1e-3);
  EXPECT_NEAR(std::min(start.x(), end.x()), -1.0, 1e-3);
}

TEST(SurfaceGeometry, BeamSectorMatchesTheReferenceOverASweep) {
  const size_t beams = 1081;
  const double angle_min = -2.35619449, increment = 0.25 * M_PI / 180.0;
  int cases = 0;
  for (double from = -2.6; from < 2.6; from += 0.173) {
    for (double width : {0.001, 0.05, 0.7, 2.0}) {
      const double to = from + width;
      if (to > M_PI) continue;  // across the seam behind the sensor: the next test
      const Eigen::Vector2d a(3 * std::cos(from), 3 * std::sin(from)),
          b(2 * std::cos(to), 2 * std::sin(to));
      int64_t begin = 0, end = -1;
      const bool any = rc::beamSector(angle_min, increment, beams, a, b, begin, end);
      // Reference: beam i's footprint [angle - half, angle + half] meets [from, to].
      int64_t ref_begin = -1, ref_end = -2;
      for (size_t i = 0; i < beams; ++i) {
        const double angle = angle_min + increment * i;
        if (angle + 0.5 * increment >= from - 1e-12 && angle - 0.5 * increment <= to + 1e-12) {
          if (ref_begin < 0) ref_begin = static_cast<int64_t>(i);
          ref_end = static_cast<int64_t>(i);
        }
      }
      ++cases;
      ASSERT_EQ(any, ref_begin >= 0)
          << "from " << from << " width " << width << ": " << begin << ".." << end << ", reference "
          << ref_begin << ".." << ref_end;
      if (!any) continue;
      EXPECT_EQ(begin, ref_begin) << "from " << from << " width " << width;
      EXPECT_EQ(end, ref_end) << "from " << from << " width " << width;
    }
  }
  EXPECT_GT(cases, 100);
  // The first and the last beam.
  int64_t begin, end;
  ASSERT_TRUE(
      rc::beamSector(angle_min, increment, beams, {std::cos(angle_min), std::sin(angle_min)},
                     {std::cos(angle_min + 0.001), std::sin(angle_min + 0.001)}, begin, end));
  EXPECT_EQ(begin, 0);
  const double last = angle_min + increment * (beams - 1);
  ASSERT_TRUE(rc::beamSector(angle_min, increment, beams,
                             {std::cos(last - 0.001), std::sin(last - 0.001)},
                             {std::cos(last), std::sin(last)}, begin, end));
  EXPECT_EQ(end, static_cast<int64_t>(beams) - 1);
}

TEST(SurfaceGeometry, BeamSectorRejectsDegenerateScans) {
  int64_t begin, end;
  const Eigen::Vector2d a(1, -0.1), b(1, 0.1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(rc::beamSector(1e30, 0.004, 1081, a, b, begin, end));
  EXPECT_FALSE(rc::beamSector(-2.3, 1e-30, 1081, a, b, begin, end));
  EXPECT_FALSE(rc::beamSector(nan, 0.004, 1081, a, b, begin, end));
  EXPECT_FALSE(rc::beamSector(-2.3, 0.0, 1081, a, b, begin, end));
  EXPECT_FALSE(rc::beamSector(-2.3, 0.004, 0, a, b, begin, end));
  EXPECT_FALSE(rc::beamSector(-2.3, 0.004, 1081, {nan, 0}, b, begin, end));
  // Behind the sensor, across the +-pi seam: more than half a turn apart, not a sector.
  EXPECT_FALSE(rc::beamSector(-3.1, 0.004, 1550, {-1, 0.1}, {-1, -0.1}, begin, end));
}

TEST(SurfaceGeometry, SidesAndVerdicts) {
  EXPECT_EQ(rc::sideOf(1.9, 2.0, 0.05), rc::Side::kInFront);
  EXPECT_EQ(rc::sideOf(1.96, 2.0, 0.05), rc::Side::kOn);
  EXPECT_EQ(rc::sideOf(2.05, 2.0, 0.05), rc::Side::kOn);
  EXPECT_EQ(rc::sideOf(2.06, 2.0, 0.05), rc::Side::kBehind);
  uint8_t label = rc::kNoise;
  rc::applyVerdict(rc::kReflective, label);
  EXPECT_EQ(label, rc::kReflective);
  rc::applyVerdict(rc::kMirrorAffected, label);
  EXPECT_EQ(label, rc::kMirrorAffected);
  rc::applyVerdict(rc::kTransparent, label);  // weaker: stays
  EXPECT_EQ(label, rc::kMirrorAffected);
}
