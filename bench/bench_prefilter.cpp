// One 1081-beam multi-echo scan through the PreFilter, whole stage and step by step.
// The scan is the emulator's view of the experiment1 room (glass pane and mirror in sight),
// with a third echo added to every beam so that each beam carries 3 returns.
#include <benchmark/benchmark.h>

#include "reflection_classifier/prefilter.h"
#include "reflection_classifier/scip/scanner_model.h"

namespace rc = reflection_classifier;
namespace scip = reflection_classifier::scip;

namespace {

const rc::EchoScan& benchScan() {
  static const rc::EchoScan scan = [] {
    const scip::ScannerModel model(scip::loadWorld(std::string(WORLDS_DIR) + "/experiment1.yaml"), 1);
    scip::SimulatedScan simulated;
    model.scanFrom({3.8, 2.0, -M_PI / 2 + 0.4}, 0, simulated);
    scip::EchoRecord& r = simulated.record;
    scip::EchoRecord padded;
    for (size_t s = 0; s < r.steps(); ++s) {
      padded.offsets.push_back(padded.distance_mm.size());
      for (int e = 0; e < 3; ++e) {
        const uint32_t k = std::min(r.offsets[s] + e, r.offsets[s + 1] - 1);
        padded.distance_mm.push_back(r.distance_mm[k] + (k - r.offsets[s] < static_cast<uint32_t>(e) ? 400 * e : 0));
        padded.intensity.push_back(r.intensity[k]);
      }
    }
    padded.offsets.push_back(padded.distance_mm.size());
    rc::EchoScan out;
    scip::DataRequest full;
    full.name = "HE";
    scip::toEchoScan(padded, model.spec(), full, out);
    return out;
  }();
  return scan;
}

void BM_PreFilterWholeStage(benchmark::State& state) {
  const rc::EchoScan& scan = benchScan();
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

void BM_Step1Points(benchmark::State& state) {
  std::vector<Eigen::Vector2f> points;
  for (auto _ : state) {
    rc::computePoints(benchScan(), points);
    benchmark::DoNotOptimize(points.data());
  }
}

void BM_Step2Isolated(benchmark::State& state) {
  std::vector<Eigen::Vector2f> points;
  rc::computePoints(benchScan(), points);
  std::vector<uint8_t> labels;
  for (auto _ : state) benchmark::DoNotOptimize(rc::markIsolated(benchScan(), points, {}, labels));
}

void BM_Step3Candidates(benchmark::State& state) {
  std::vector<Eigen::Vector2f> points;
  rc::computePoints(benchScan(), points);
  std::vector<uint8_t> labels;
  rc::markIsolated(benchScan(), points, {}, labels);
  std::vector<uint32_t> candidates;
  for (auto _ : state) {
    rc::findCandidates(benchScan(), labels, {}, candidates);
    benchmark::DoNotOptimize(candidates.data());
  }
}

void BM_Step4Ransac(benchmark::State& state) {
  std::vector<Eigen::Vector2f> points;
  rc::computePoints(benchScan(), points);
  std::vector<uint8_t> labels;
  rc::markIsolated(benchScan(), points, {}, labels);
  std::vector<uint32_t> candidates;
  rc::findCandidates(benchScan(), labels, {}, candidates);
  for (auto _ : state) benchmark::DoNotOptimize(rc::fitSurfaces(benchScan(), points, candidates, {}));
}

void BM_Step5Label(benchmark::State& state) {
  std::vector<Eigen::Vector2f> points;
  rc::computePoints(benchScan(), points);
  std::vector<uint8_t> labels;
  rc::markIsolated(benchScan(), points, {}, labels);
  std::vector<uint32_t> candidates;
  rc::findCandidates(benchScan(), labels, {}, candidates);
  const auto surfaces = rc::fitSurfaces(benchScan(), points, candidates, {});
  for (auto _ : state) {
    std::vector<uint8_t> copy = labels;
    rc::labelAgainstSurfaces(benchScan(), surfaces, 0.05, copy);
    benchmark::DoNotOptimize(copy.data());
  }
}

}  // namespace

BENCHMARK(BM_PreFilterWholeStage);
BENCHMARK(BM_Step1Points);
BENCHMARK(BM_Step2Isolated);
BENCHMARK(BM_Step3Candidates);
BENCHMARK(BM_Step4Ransac);
BENCHMARK(BM_Step5Label);
BENCHMARK_MAIN();
