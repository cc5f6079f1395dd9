// One classification run over 10 000 stored scans of the museum world (keyframing off, so
// every scan of 2.7 laps is kept) on the default run_threads, its wall time and the CPU time of
// all its threads, with the memory the run takes on top of the history; and the relabelling of
// one new scan with known surfaces.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "../test/unit/emulated_history.h"
#include "reflection_classifier/postfilter.h"

namespace rc = reflection_classifier;

namespace {

const rc::testing::EmulatedHistory& museum() {
  static const rc::testing::EmulatedHistory h = [] {
    rc::HistoryOptions options;
    options.keyframe_distance = 0.0;
    options.keyframe_angle = 0.0;
    return rc::testing::recordHistory(
        rc::emulator::loadWorld(std::string(WORLDS_DIR) + "/museum.yaml"), 10000, 1, options);
  }();
  return h;
}

// A line of /proc/self/status in MB ("VmRSS", "VmHWM").
double statusMb(const std::string& key) {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind(key + ":", 0) == 0) return std::stod(line.substr(key.size() + 1)) / 1024.0;
  return 0.0;
}

void BM_ClassificationRun10000Scans(benchmark::State& state) {
  const auto& h = museum();
  rc::ClassificationRun run;
  double run_peak_mb = 0.0;
  for (auto _ : state) {
    run = rc::ClassificationRun();
    // The peak RSS is reset to the current one (Linux clear_refs 5): the run's high-water mark
    // above what the process holds with the history in memory.
    std::ofstream("/proc/self/clear_refs") << "5";
    const double before = statusMb("VmRSS");
    run = rc::classify(h.scans, {}, rc::PostFilterOptions());
    benchmark::DoNotOptimize(run.labels.data());
    run_peak_mb = std::max(run_peak_mb, statusMb("VmHWM") - before);
  }
  size_t bytes = 0;
  for (const auto& scan : h.scans) bytes += scan->bytes();
  state.counters["scans"] = h.scans.size();
  state.counters["run_threads"] = rc::PostFilterOptions().run_threads;
  state.counters["surfaces"] = run.surfaces.size();
  state.counters["bytes_per_scan"] = static_cast<double>(bytes) / h.scans.size();
  state.counters["history_MB"] = bytes / 1e6;
  state.counters["run_peak_MB"] = run_peak_mb;
}

void BM_LabelNewScanWithKnownSurfaces(benchmark::State& state) {
  const auto& h = museum();
  static const rc::ClassificationRun run = rc::classify(
      std::vector<std::shared_ptr<const rc::StoredScan>>(h.scans.begin(), h.scans.begin() + 2000),
      {}, rc::PostFilterOptions());
  std::vector<uint8_t> labels;
  size_t i = 0;
  for (auto _ : state) {
    rc::labelAgainstGlobalSurfaces(*h.scans[i++ % h.scans.size()], run.surfaces,
                                   rc::PostFilterOptions(), run.real_returns.get(),
                                   rc::PrefilterVerdicts::kKept, labels);
    benchmark::DoNotOptimize(labels.data());
  }
  state.counters["surfaces"] = run.surfaces.size();
}

}  // namespace

BENCHMARK(BM_ClassificationRun10000Scans)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK(BM_LabelNewScanWithKnownSurfaces)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
