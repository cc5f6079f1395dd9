// The PreFilter per scan. "BenchmarkScans": the per-scan median, 99th percentile and largest
// time over every 10th scan of one lap of each shipped world and of the 20 training scenes,
// and every scan of the real recording (../shared/data, when present). Then one 1081-beam scan,
// whole stage and step by step. "Typical": the emulator's view of the experiment1 room with the
// glass pane and the mirror in sight (1 to 3 echoes per beam as the physics gives them).
// "Worst": every beam with three echoes far apart, so every beam is a candidate.
#include <benchmark/benchmark.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/MultiEchoLaserScan.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <utility>

#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/emulator/scene_generator.h"
#include "reflection_classifier/evaluation/emulated_drive.h"
#include "reflection_classifier/io/scip_scan.h"
#include "reflection_classifier/prefilter.h"
#include "reflection_classifier/ros/conversions.h"

namespace rc = reflection_classifier;
namespace scip = reflection_classifier::scip;
namespace emulator = reflection_classifier::emulator;

namespace {

rc::EchoScan emulatedScan(bool three_echoes_everywhere) {
  const emulator::ScannerModel model(
      emulator::loadWorld(std::string(WORLDS_DIR) + "/experiment1.yaml"), 1);
  emulator::SimulatedScan simulated;
  model.scanFrom({3.8, 2.0, -M_PI / 2 + 0.4}, 0, simulated);
  scip::EchoRecord record = simulated.record;
  if (three_echoes_everywhere) {
    scip::EchoRecord padded;
    for (size_t s = 0; s < record.steps(); ++s) {
      padded.offsets.push_back(padded.distance_mm.size());
      const uint32_t first = record.distance_mm[record.offsets[s]];
      for (uint32_t e = 0; e < 3; ++e) {
        padded.distance_mm.push_back(first > 23 ? first + 500 * e : first);
        padded.intensity.push_back(record.intensity[record.offsets[s]]);
      }
    }
    padded.offsets.push_back(padded.distance_mm.size());
    record = padded;
  }
  rc::EchoScan out;
  scip::DataRequest full;
  full.name = "HE";
  scip::toEchoScan(record, model.spec(), full, out);
  return out;
}

const rc::EchoScan& typicalScan() {
  static const rc::EchoScan scan = emulatedScan(false);
  return scan;
}
const rc::EchoScan& worstScan() {
  static const rc::EchoScan scan = emulatedScan(true);
  return scan;
}

void wholeStage(benchmark::State& state, const rc::EchoScan& scan) {
  rc::PreFilter filter;
  rc::PreFilterResult result;
  for (auto _ : state) {
    filter.process(scan, result);
    benchmark::DoNotOptimize(result.labels.data());
  }
  state.counters["returns"] = scan.returns();
  state.counters["surfaces"] = result.surfaces.size();
  state.counters["candidates"] = result.candidates;
}

struct BenchmarkScans {
  std::vector<rc::EchoScan> scans;
  size_t recorded = 0;  // of them from the real recording
};

const BenchmarkScans& benchmarkScans() {
  static const BenchmarkScans set = [] {
    BenchmarkScans out;
    const auto lapOf = [&](const emulator::World& world) {
      const emulator::ScannerModel model(world, 3);
      const auto scans = static_cast<uint64_t>(model.duration() * 40.0);
      rc::evaluation::emulateDrive(model, scans, 10, [&](rc::evaluation::EmulatedScan& s) {
        out.scans.push_back(std::move(s.scan));
      });
    };
    for (const char* name : {"museum", "experiment1", "drive_by", "corridor", "hall"})
      lapOf(emulator::loadWorld(std::string(WORLDS_DIR) + "/" + name + ".yaml"));
    for (uint32_t seed : emulator::trainingSeeds()) lapOf(emulator::generateScene(seed).world);
    const std::string path =
        std::string(SOURCE_DIR) + "/../shared/data/b0_deutsches_museum_tiny.bag";
    if (std::ifstream(path).good()) {
      rosbag::Bag bag(path, rosbag::bagmode::Read);
      for (const rosbag::MessageInstance& m :
           rosbag::View(bag, rosbag::TopicQuery("horizontal_laser_2d"))) {
        rc::EchoScan scan;
        std::string error;
        if (!rc::fromMultiEchoScan(*m.instantiate<sensor_msgs::MultiEchoLaserScan>(), scan, error))
          continue;
        out.scans.push_back(std::move(scan));
        ++out.recorded;
      }
    }
    return out;
  }();
  return set;
}

// Each scan's fastest time over the iterations: the figure of the code, not of the scheduler.
void BM_WholeStageBenchmarkScans(benchmark::State& state) {
  const BenchmarkScans& set = benchmarkScans();
  std::vector<double> fastest_us(set.scans.size(), 1e300);
  rc::PreFilter filter;
  rc::PreFilterResult result;
  for (auto _ : state) {
    for (size_t i = 0; i < set.scans.size(); ++i) {
      const auto start = std::chrono::steady_clock::now();
      filter.process(set.scans[i], result);
      benchmark::DoNotOptimize(result.labels.data());
      fastest_us[i] = std::min(fastest_us[i], std::chrono::duration<double, std::micro>(
                                                  std::chrono::steady_clock::now() - start)
                                                  .count());
    }
  }
  std::sort(fastest_us.begin(), fastest_us.end());
  const auto at = [&](double q) {
    return fastest_us[std::min(fastest_us.size() - 1, static_cast<size_t>(q * fastest_us.size()))];
  };
  state.counters["scans"] = set.scans.size();
  state.counters["recorded"] = set.recorded;
  state.counters["median_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = fastest_us.back();
}

void BM_WholeStageTypical(benchmark::State& state) { wholeStage(state, typicalScan()); }
void BM_WholeStageWorst(benchmark::State& state) { wholeStage(state, worstScan()); }

// The steps on the typical scan, each with the output of the steps before it.
struct Steps {
  rc::BeamDirections directions;
  std::vector<Eigen::Vector2f> points;
  std::vector<uint8_t> labels;
  std::vector<uint32_t> candidates;
  std::vector<rc::SurfaceLine> surfaces;
  Steps() {
    const rc::EchoScan& scan = typicalScan();
    directions.update(scan);
    rc::computePoints(scan, directions, points);
    rc::markIsolated(scan, points, {}, labels);
    rc::findCandidates(scan, labels, {}, candidates);
    surfaces = rc::fitSurfaces(scan, directions, points, candidates, {});
  }
};
const Steps& steps() {
  static const Steps s;
  return s;
}

void BM_Step1Points(benchmark::State& state) {
  std::vector<Eigen::Vector2f> points;
  for (auto _ : state) {
    rc::computePoints(typicalScan(), steps().directions, points);
    benchmark::DoNotOptimize(points.data());
  }
}

void BM_Step2Isolated(benchmark::State& state) {
  std::vector<uint8_t> labels;
  for (auto _ : state)
    benchmark::DoNotOptimize(rc::markIsolated(typicalScan(), steps().points, {}, labels));
}

void BM_Step3Candidates(benchmark::State& state) {
  std::vector<uint32_t> candidates;
  for (auto _ : state) {
    rc::findCandidates(typicalScan(), steps().labels, {}, candidates);
    benchmark::DoNotOptimize(candidates.data());
  }
}

void BM_Step4Ransac(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(
        rc::fitSurfaces(typicalScan(), steps().directions, steps().points, steps().candidates, {}));
  state.counters["candidates"] = steps().candidates.size();
}

void BM_Step5Label(benchmark::State& state) {
  std::vector<uint8_t> labels;
  for (auto _ : state) {
    labels = steps().labels;
    rc::labelAgainstSurfaces(typicalScan(), steps().directions, steps().surfaces, 0.05, labels);
    benchmark::DoNotOptimize(labels.data());
  }
  state.counters["surfaces"] = steps().surfaces.size();
}

}  // namespace

BENCHMARK(BM_WholeStageBenchmarkScans)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_WholeStageTypical);
BENCHMARK(BM_WholeStageWorst);
BENCHMARK(BM_Step1Points);
BENCHMARK(BM_Step2Isolated);
BENCHMARK(BM_Step3Candidates);
BENCHMARK(BM_Step4Ransac);
BENCHMARK(BM_Step5Label);
BENCHMARK_MAIN();
