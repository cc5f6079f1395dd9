// TSD mapping on the real UTM-30LX-EW recording (../shared/data): registration plus integration
// per scan at 2.5 cm cells, and the memory per square metre mapped. Skips when the data is absent.
#include <benchmark/benchmark.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/MultiEchoLaserScan.h>

#include <algorithm>
#include <chrono>
#include <fstream>

#include "reflection_classifier/tsd_mapper.h"

namespace rc = reflection_classifier;

namespace {

const std::vector<rc::RangeScan>& recording() {
  static const std::vector<rc::RangeScan> scans = [] {
    std::vector<rc::RangeScan> out;
    const std::string path =
        std::string(SOURCE_DIR) + "/../shared/data/b0_deutsches_museum_tiny.bag";
    if (!std::ifstream(path).good()) return out;
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    for (const rosbag::MessageInstance& m :
         rosbag::View(bag, rosbag::TopicQuery("horizontal_laser_2d"))) {
      const auto msg = m.instantiate<sensor_msgs::MultiEchoLaserScan>();
      rc::RangeScan scan;
      for (size_t i = 0; i < msg->ranges.size(); ++i) {
        const auto& echoes = msg->ranges[i].echoes;
        const float r = echoes.empty() ? std::numeric_limits<float>::infinity() : echoes.front();
        scan.angles.push_back(msg->angle_min + i * msg->angle_increment);
        scan.ranges.push_back(r < 59.9f ? r : std::numeric_limits<float>::infinity());
      }
      out.push_back(scan);
    }
    return out;
  }();
  return scans;
}

void BM_RegisterAndIntegratePerScan(benchmark::State& state) {
  const auto& scans = recording();
  if (scans.empty()) {
    state.SkipWithError("no ../shared/data recording");
    return;
  }
  rc::TsdMapperCore mapper;
  size_t i = 0;
  // Per-scan times as well, for the median that hector_mapping's figure is.
  std::vector<double> per_scan_ms;
  // Where the time goes: the scans that were also integrated into the grid against those only
  // registered (hector_mapping, too, updates its map only after the pose has moved).
  std::vector<double> integrated_ms, registered_only_ms;
  for (auto _ : state) {
    if (i == scans.size()) {
      state.PauseTiming();
      mapper.reset();
      i = 0;
      state.ResumeTiming();
    }
    const auto start = std::chrono::steady_clock::now();
    const rc::MapperUpdate update = mapper.addScan(scans[i++]);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    per_scan_ms.push_back(ms);
    (update.integrated ? integrated_ms : registered_only_ms).push_back(ms);
  }
  const auto median = [](std::vector<double>& v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  state.counters["median_ms"] = median(per_scan_ms);
  state.counters["p95_ms"] = per_scan_ms[per_scan_ms.size() * 95 / 100];
  state.counters["integrated_scans"] = integrated_ms.size();
  state.counters["integrated_median_ms"] = median(integrated_ms);
  state.counters["registered_only_median_ms"] = median(registered_only_ms);
  // Memory per square metre of observed cells.
  size_t observed = 0;
  int64_t min_x, min_y, max_x, max_y;
  if (mapper.grid().bounds(min_x, min_y, max_x, max_y)) {
    for (int64_t y = min_y; y < max_y; ++y)
      for (int64_t x = min_x; x < max_x; ++x) {
        const rc::TsdCell* c = mapper.grid().cell(x, y);
        observed += c && c->weight > 0;
      }
  }
  const double area = observed * 0.025 * 0.025;
  state.counters["observed_m2"] = area;
  state.counters["bytes_per_m2"] = area > 0 ? mapper.grid().bytes() / area : 0.0;
}

}  // namespace

BENCHMARK(BM_RegisterAndIntegratePerScan)->Unit(benchmark::kMillisecond)->Iterations(222);
BENCHMARK_MAIN();
