// SensorStatistics on scans of known geometry, and the emulator's sensor curves held to those
// of the real UTM-30LX-EW recording in ../shared/data.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/MultiEchoLaserScan.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <random>

#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/evaluation/sensor_statistics.h"
#include "reflection_classifier/evaluation/statistics_plot.h"
#include "reflection_classifier/evaluation/statistics_report.h"
#include "reflection_classifier/io/scip_scan.h"
#include "reflection_classifier/ros/conversions.h"

namespace rc = reflection_classifier;
namespace ev = reflection_classifier::evaluation;

namespace {

constexpr double kStep = 0.25 * M_PI / 180.0;  // the UTM-30LX-EW's beam spacing
constexpr double kDeg = M_PI / 180.0;

// A scan of `beams` beams from `angle_min`, beam i returning `returns(i, angle)` (ranges in m;
// none is a drop-out), every return with intensity 1000.
rc::EchoScan makeScan(size_t beams, double angle_min,
                      const std::function<std::vector<float>(size_t, double)>& returns) {
  rc::EchoScan scan;
  scan.angle_min = angle_min;
  scan.angle_increment = kStep;
  scan.range_min = 0.023;
  scan.range_max = 60.0;
  for (size_t i = 0; i < beams; ++i) {
    scan.offsets.push_back(static_cast<uint32_t>(scan.ranges.size()));
    for (float r : returns(i, scan.angle(i))) {
      scan.ranges.push_back(r);
      scan.intensities.push_back(1000.0f);
    }
  }
  scan.offsets.push_back(static_cast<uint32_t>(scan.ranges.size()));
  return scan;
}

// Range along a beam at `angle` to the line at `distance` whose normal points along `normal`.
float wallRange(double angle, double normal, double distance) {
  return static_cast<float>(distance / std::cos(angle - normal));
}

std::string bagPath() {
  return std::string(SOURCE_DIR) + "/../shared/data/b0_deutsches_museum_tiny.bag";
}

}  // namespace

TEST(SensorStatistics, WallAtKnownIncidenceFillsThatBin) {
  // Beams -2..2 deg against a wall whose normal is at 62.5 deg: incidence 60.5 to 64.5 deg.
  ev::SensorStatistics statistics;
  statistics.add(makeScan(17, -2.0 * kDeg, [](size_t, double a) {
    return std::vector<float>{wallRange(a, 62.5 * kDeg, 2.0)};
  }));
  const int bin = ev::incidenceBins().find(62.5);
  ASSERT_EQ(bin, 12);
  // Every beam with two neighbours each side is expected, beams 2 to 14.
  EXPECT_EQ(statistics.returnShareByIncidence()[bin].expected, 13u);
  EXPECT_EQ(statistics.returnShareByIncidence()[bin].returned, 13u);
  for (size_t b = 0; b < ev::incidenceBins().size(); ++b) {
    if (static_cast<int>(b) != bin) {
      EXPECT_EQ(statistics.returnShareByIncidence()[b].expected, 0u);
    }
  }
  EXPECT_EQ(statistics.echoHistogram()[1], 17u);
}

TEST(SensorStatistics, DropOutsAtGrazingIncidenceLowerTheShare) {
  // Incidence 80.5 to 84.5 deg, beams 3, 7, 11 and 15 without a return.
  ev::SensorStatistics statistics;
  statistics.add(makeScan(17, -2.0 * kDeg, [](size_t i, double a) {
    if (i % 4 == 3) return std::vector<float>{};
    return std::vector<float>{wallRange(a, 82.5 * kDeg, 1.0)};
  }));
  const ev::ReturnShare& share =
      statistics.returnShareByIncidence()[ev::incidenceBins().find(82.5)];
  // Beam 14 has one neighbour on its right (16): beams 2 to 13 are expected, 3, 7, 11 missing.
  EXPECT_EQ(share.expected, 12u);
  EXPECT_EQ(share.returned, 9u);
  EXPECT_DOUBLE_EQ(share.share(), 0.75);
  EXPECT_EQ(statistics.echoHistogram()[0], 4u);
}

TEST(SensorStatistics, OccludedBeamIsNotExpected) {
  // A thin post at 1 m in front of beam 8 of a wall at 3 m: the wall had no chance to answer.
  ev::SensorStatistics statistics;
  statistics.add(makeScan(17, -2.0 * kDeg, [](size_t i, double a) {
    if (i == 8) return std::vector<float>{1.0f};
    return std::vector<float>{wallRange(a, 0.0, 3.0)};
  }));
  const ev::ReturnShare& share = statistics.returnShareByIncidence()[0];
  EXPECT_EQ(share.expected, 12u);  // 2..14 but 8
  EXPECT_EQ(share.returned, 12u);
  // Nor do the post and the wall make a line along the beams.
  size_t expected = 0;
  for (const ev::ReturnShare& s : statistics.returnShareByIncidence()) expected += s.expected;
  EXPECT_EQ(expected, 12u);
}

TEST(SensorStatistics, KnownRangeNoiseComesBack) {
  // A wall 4 m ahead, beams within 30 deg (ranges 4 to 4.6 m), noise 1.5 cm along the beam.
  const double sigma = 0.015;
  std::mt19937 rng(5);
  std::normal_distribution<double> gauss(0.0, sigma);
  ev::SensorStatistics statistics;
  for (int s = 0; s < 40; ++s)
    statistics.add(makeScan(241, -30.0 * kDeg, [&](size_t, double a) {
      return std::vector<float>{static_cast<float>(wallRange(a, 0.0, 4.0) + gauss(rng))};
    }));
  const ev::RangeNoise noise = statistics.rangeNoise(ev::rangeBins().find(4.3));
  std::printf("noise sigma %.4f m: std %.4f, robust %.4f from %zu residuals\n", sigma, noise.std,
              noise.robust, noise.count);
  EXPECT_GT(noise.count, 5000u);
  EXPECT_NEAR(noise.std, sigma, 0.2 * sigma);
  EXPECT_NEAR(noise.robust, sigma, 0.2 * sigma);
  // Noise is no drop-out: nearly every expected beam returns on its line.
  EXPECT_GT(statistics.returnShareByRange()[ev::rangeBins().find(4.3)].share(), 0.98);
}

TEST(SensorStatistics, IntensityLawSeparatesRangeFromIncidence) {
  // I = 5000 cos^2 / s^2 on walls 1.5, 3 and 6 m ahead, beams within 70 deg: near walls are
  // seen at all incidences, so the marginal curves alone would mix the two laws.
  ev::SensorStatistics statistics;
  for (double distance : {1.5, 3.0, 6.0}) {
    rc::EchoScan scan = makeScan(561, -70.0 * kDeg, [distance](size_t, double a) {
      return std::vector<float>{wallRange(a, 0.0, distance)};
    });
    for (size_t i = 0; i < scan.beams(); ++i) {
      const double c = std::cos(scan.angle(i)), r = scan.ranges[scan.offsets[i]];
      scan.intensities[scan.offsets[i]] = static_cast<float>(5000.0 * c * c / (r * r));
    }
    statistics.add(scan);
  }
  const ev::IntensityLaw law = statistics.intensityLaw();
  EXPECT_GT(law.count, 1000u);
  EXPECT_NEAR(law.range_exponent, -2.0, 0.02);
  EXPECT_NEAR(law.cos_exponent, 2.0, 0.02);
}

TEST(SensorStatistics, MixedPixelAtADepthEdgeIsCounted) {
  // A near wall 2 m ahead for beams 0..19, a far one at 4 m from beam 21 on; beam 20 is the
  // edge beam: a mixed pixel at 3 m, a clean return on the near wall, or both walls as echoes.
  const auto edge = [](std::vector<float> edge_beam) {
    return makeScan(41, -5.0 * kDeg, [edge_beam](size_t i, double a) {
      if (i == 20) return edge_beam;
      return std::vector<float>{wallRange(a, 0.0, i < 20 ? 2.0 : 4.0)};
    });
  };
  const double a20 = -5.0 * kDeg + 20 * kStep;
  ev::SensorStatistics statistics;
  statistics.add(edge({3.0f}));
  EXPECT_EQ(statistics.depthEdges(), 1u);
  EXPECT_EQ(statistics.mixedPixels(), 1u);
  statistics.add(edge({wallRange(a20, 0.0, 2.0)}));
  EXPECT_EQ(statistics.depthEdges(), 2u);
  EXPECT_EQ(statistics.mixedPixels(), 1u);
  statistics.add(edge({wallRange(a20, 0.0, 2.0), wallRange(a20, 0.0, 4.0)}));
  EXPECT_EQ(statistics.depthEdges(), 3u);
  EXPECT_EQ(statistics.mixedPixels(), 1u);
  EXPECT_NEAR(statistics.mixedPixelShare(), 1.0 / 3.0, 1e-12);
  EXPECT_EQ(statistics.echoHistogram()[2], 1u);
  EXPECT_EQ(statistics.echoHistogram()[1], 3u * 41u - 1u);
}

TEST(SensorStatistics, CsvHasEveryBin) {
  ev::SensorStatistics statistics;
  statistics.add(makeScan(17, -2.0 * kDeg, [](size_t, double a) {
    return std::vector<float>{wallRange(a, 0.0, 2.0)};
  }));
  const std::string path = ::testing::TempDir() + "/sensor_statistics_test.csv";
  ASSERT_TRUE(ev::writeStatisticsCsv(statistics, path));
  std::ifstream in(path);
  std::string line;
  size_t lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, 1 + ev::statisticRows(statistics).size());
  const size_t incidence = ev::incidenceBins().size(), range = ev::rangeBins().size();
  EXPECT_EQ(ev::statisticRows(statistics).size(),
            incidence + range + 2 * range + 3 * range + 3 * incidence + 2 + 1 + 4);
}

// The emulator against the real scanner. The buildings differ (an emulated museum hall, the
// real Deutsches Museum), so only what belongs to the sensor is compared, each with a tolerance
// wide enough for the building and narrow enough for the physics:
// - return share of diffuse surfaces at 60-85 deg within 0.15: painted walls return nearly
//   every beam at grazing incidence on the real scanner (0.985 to 0.998); the building's darker
//   or shinier surfaces may cost some, a detection threshold that drops grazing returns costs
//   most.
// - expected beams at 75-85 deg per expected beam at 60-75 deg at least a quarter of the real
//   recording's: a wall seen along its length offers beams at every incidence, so a model whose
//   walls vanish beyond some incidence shows almost none there (and its few beams at the edge
//   of vanishing decide the share above alone).
// - range noise within a factor of 2 at 1-10 m, robust sigma: the real residuals hold the walls'
//   roughness and the building's non-flat surfaces besides the sensor's noise (its std at 5-10
//   m is up to 1.4 times its robust sigma), the emulated walls are flat.
// - the intensity law I ~ s^a cos^b over 1-10 m is printed, not held (see below).
// - mixed-pixel share at depth edges within 0.15: it depends on the edges' ranges and jumps.
// The echoes per beam depend on how much glass and how many mirrors a building has and are only
// printed.
TEST(SensorStatistics, EmulatorFollowsTheRealRecording) {
  if (!std::ifstream(bagPath()).good()) GTEST_SKIP() << "no shared data at " << bagPath();
  ev::SensorStatistics real;
  {
    rosbag::Bag bag(bagPath(), rosbag::bagmode::Read);
    rc::EchoScan scan;
    for (const rosbag::MessageInstance& m :
         rosbag::View(bag, rosbag::TopicQuery("horizontal_laser_2d"))) {
      const auto msg = m.instantiate<sensor_msgs::MultiEchoLaserScan>();
      ASSERT_TRUE(msg);
      std::string error;
      ASSERT_TRUE(rc::fromMultiEchoScan(*msg, scan, error)) << error;
      real.add(scan);
    }
  }
  ASSERT_EQ(real.scans(), 222u);

  // One lap of the museum hall with the UTM-30LX-EW (the default device), every 8th scan: a
  // hall whose walls are seen from metres away, as in the real recording.
  // The emulator's physics of the real sensor: diffuse surfaces detected by their received
  // power (grazing_returns).
  rc::emulator::World world = rc::emulator::loadWorld(std::string(WORLDS_DIR) + "/museum.yaml");
  world.scanner.grazing_returns = true;
  const rc::emulator::ScannerModel model(world, world.seed);
  rc::scip::DataRequest request;
  request.name = "HE";
  ev::SensorStatistics emulated;
  const uint64_t lap = static_cast<uint64_t>(model.duration() / model.spec().scanPeriod());
  for (uint64_t index = 0; index < lap; index += 8) {
    rc::emulator::SimulatedScan simulated;
    model.scan(index, simulated);
    rc::EchoScan scan;
    rc::scip::toEchoScan(simulated.record, model.spec(), request, scan);
    emulated.add(scan);
  }

  std::printf("first: the real recording (%zu scans), second: the emulated museum (%zu scans)\n%s",
              real.scans(), emulated.scans(), ev::statisticsTable(real, &emulated).c_str());
  const std::string png = ::testing::TempDir() + "/sensor_statistics_real_vs_emulated.png";
  if (ev::writeStatisticsPlot(real, "real recording", &emulated, "emulated museum", png))
    std::printf("plot: %s\n", png.c_str());

  const ev::Bins& incidence = ev::incidenceBins();
  for (int deg = 60; deg < 85; deg += 5) {
    const int b = incidence.find(deg + 2.5);
    const ev::ReturnShare& r = real.returnShareByIncidence()[b];
    const ev::ReturnShare& e = emulated.returnShareByIncidence()[b];
    if (r.expected < 200) continue;  // too little of the real building at this incidence
    EXPECT_NEAR(e.share(), r.share(), 0.15)
        << "return share at incidence " << incidence.label(b) << " deg";
  }
  const auto grazingPerOblique = [&incidence](const ev::SensorStatistics& s) {
    size_t grazing = 0, oblique = 0;
    for (size_t b = 0; b < incidence.size(); ++b) {
      const double c = incidence.centre(b);
      if (c > 60.0 && c < 75.0) oblique += s.returnShareByIncidence()[b].expected;
      if (c > 75.0 && c < 85.0) grazing += s.returnShareByIncidence()[b].expected;
    }
    return oblique ? static_cast<double>(grazing) / oblique : 0.0;
  };
  std::printf(
      "expected beams at 75-85 deg per expected beam at 60-75 deg: real %.3f, "
      "emulated %.3f\n",
      grazingPerOblique(real), grazingPerOblique(emulated));
  EXPECT_GE(grazingPerOblique(emulated), 0.25 * grazingPerOblique(real))
      << "the emulated walls hardly show beyond 75 deg";

  size_t noise_bins = 0;
  for (size_t b = 0; b < ev::rangeBins().size(); ++b) {
    const double centre = ev::rangeBins().centre(b);
    const ev::RangeNoise r = real.rangeNoise(b), e = emulated.rangeNoise(b);
    if (centre < 1.0 || centre > 10.0 || r.count < 100 || e.count < 100) continue;
    ++noise_bins;
    EXPECT_GT(e.robust, 0.5 * r.robust) << "range noise at " << ev::rangeBins().label(b) << " m";
    EXPECT_LT(e.robust, 2.0 * r.robust) << "range noise at " << ev::rangeBins().label(b) << " m";
  }
  EXPECT_GE(noise_bins, 4u);

  // Not held: the emulator reports the paper's k cos^n / s^2 (about s^-2 cos^2 here), the real
  // recording's intensities fall far more slowly (about s^-0.45 cos^0.25); docs/DESIGN.md
  // section 7 says what that leaves untested.
  const ev::IntensityLaw real_law = real.intensityLaw(), emulated_law = emulated.intensityLaw();
  std::printf("intensity law I ~ s^a cos^b: real a %.2f b %.2f, emulated a %.2f b %.2f\n",
              real_law.range_exponent, real_law.cos_exponent, emulated_law.range_exponent,
              emulated_law.cos_exponent);

  EXPECT_NEAR(emulated.mixedPixelShare(), real.mixedPixelShare(), 0.15);
}
