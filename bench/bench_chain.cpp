// The whole chain per scan, stage by stage, as the nodelets run it on a robot, without the
// emulator: the driver's decode (a SCIP NE frame of the scan, encoded once beforehand, parsed
// and turned into the core's EchoScan), the pre-filter (with the known surfaces placed at the
// mapper's prediction), the mapper (TsdMapperCore::addScan on the pre-filter's mapping scan)
// and the post-filter's per-scan labelling (PostFilter::addScan against the current
// surfaces). Scans: every scan of the real recording (../shared/data) when present, else (or
// with RC_BENCH_CHAIN_EMULATED=1) 1200 consecutive scans (30 s) of the emulated museum world
// (worlds/museum.yaml, seed 1), emulated before any timing. Options:
// the shipped config/*.yaml, as chain.launch loads them.
//
// The current surfaces are those of a first, untimed pass of the offline chain over the same
// scans (its last run): the labelling then works against the surfaces a robot has once it
// knows the place. Each timed pass starts a fresh chain; the classification runs the pass-by
// trigger asks for are not per-scan work (the PostFilter runs them on a worker thread) and are
// left out of the passes; "run_ms" is one run over the last pass's history, for scale.
//
// CPU time of the process (CLOCK_PROCESS_CPUTIME_ID) around each stage; per scan and stage the
// median over the passes, then the median and 99th percentile across scans. The share of a
// core at 40 Hz is the CPU time per scan over 25 ms. The load average is printed with them.
#include <benchmark/benchmark.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/MultiEchoLaserScan.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "reflection_classifier/chain.h"
#include "reflection_classifier/emulator/scanner_model.h"
#include "reflection_classifier/emulator/world.h"
#include "reflection_classifier/io/params_file.h"
#include "reflection_classifier/io/scip_scan.h"
#include "reflection_classifier/scip/codec.h"
#include "reflection_classifier/scip/device.h"
#include "reflection_classifier/scip/protocol.h"

namespace rc = reflection_classifier;
namespace scip = reflection_classifier::scip;
namespace emulator = reflection_classifier::emulator;

namespace {

constexpr double kScanPeriodMs = 25.0;  // 40 Hz
constexpr size_t kEmulatedScans = 1200;

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string line;
  std::getline(in, line);
  return line;
}

double cpuMs() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

// The scans as the wire carries them: one complete SCIP data reply each.
struct Frames {
  std::string source;
  bool recorded = false;
  scip::DeviceParameters device;
  scip::DataRequest request;
  std::vector<std::string> replies;
  std::vector<int64_t> stamps_ns;
};

// A distance in metres as a UTM distance code: "no object" for +inf, an error code (0) for NaN.
uint32_t distanceCode(float range) {
  if (std::isnan(range)) return 0;
  if (!std::isfinite(range)) return scip::kNoObjectCode;
  return static_cast<uint32_t>(std::lround(std::clamp(range, 0.0f, 262.0f) * 1000.0f));
}

bool recordingFrames(Frames& out) {
  const std::string path = std::string(SOURCE_DIR) + "/../shared/data/b0_deutsches_museum_tiny.bag";
  if (!std::ifstream(path).good()) return false;
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  const double step = 2.0 * M_PI / out.device.resolution;
  for (const rosbag::MessageInstance& m :
       rosbag::View(bag, rosbag::TopicQuery("horizontal_laser_2d"))) {
    const auto msg = m.instantiate<sensor_msgs::MultiEchoLaserScan>();
    if (!msg || msg->ranges.empty()) continue;
    // The recording's beams are UTM steps: angle_min -2.35183 rad is step 1, 1079 of them.
    out.request.name = "NE";
    out.request.start =
        out.device.front_step + static_cast<int>(std::lround(msg->angle_min / step));
    out.request.end = out.request.start + static_cast<int>(msg->ranges.size()) - 1;
    scip::EchoRecord record;
    record.timestamp_ms =
        static_cast<uint32_t>(msg->header.stamp.toNSec() / 1000000ULL) & 0xFFFFFFu;
    for (size_t i = 0; i < msg->ranges.size(); ++i) {
      record.offsets.push_back(record.distance_mm.size());
      const auto& echoes = msg->ranges[i].echoes;
      for (size_t e = 0; e < echoes.size(); ++e) {
        record.distance_mm.push_back(distanceCode(echoes[e]));
        const auto& intensities = msg->intensities;
        const float intensity = i < intensities.size() && e < intensities[i].echoes.size()
                                    ? intensities[i].echoes[e]
                                    : 0.0f;
        record.intensity.push_back(static_cast<uint32_t>(std::clamp(intensity, 0.0f, 262143.0f)));
      }
      if (echoes.empty()) {  // a beam without a return: "no object"
        record.distance_mm.push_back(scip::kNoObjectCode);
        record.intensity.push_back(0);
      }
    }
    record.offsets.push_back(record.distance_mm.size());
    out.replies.push_back(scip::formatDataReply(out.request, 0, scip::status::kStreaming, record));
    out.stamps_ns.push_back(static_cast<int64_t>(msg->header.stamp.toNSec()));
  }
  out.recorded = true;
  out.source = "real recording b0_deutsches_museum_tiny.bag (" +
               std::to_string(out.replies.size()) + " scans, " +
               std::to_string(out.request.steps()) + " steps)";
  return !out.replies.empty();
}

void emulatedFrames(Frames& out) {
  const emulator::ScannerModel model(emulator::loadWorld(std::string(WORLDS_DIR) + "/museum.yaml"),
                                     1);
  out.device = model.spec();
  out.request = scip::DataRequest();
  out.request.name = "NE";
  out.request.start = out.device.min_step;
  out.request.end = out.device.max_step;
  emulator::SimulatedScan simulated;
  for (uint64_t index = 0; index < kEmulatedScans; ++index) {
    model.scan(index, simulated);
    out.replies.push_back(
        scip::formatDataReply(out.request, 0, scip::status::kStreaming, simulated.record));
    out.stamps_ns.push_back(static_cast<int64_t>(simulated.time * 1e9));
  }
  out.source = "emulated museum world, seed 1 (" + std::to_string(out.replies.size()) +
               " consecutive scans)";
}

const Frames& frames() {
  static const Frames f = [] {
    Frames out;
    // RC_BENCH_CHAIN_EMULATED=1 takes the emulated scans even with the recording present.
    const char* force = std::getenv("RC_BENCH_CHAIN_EMULATED");
    const bool emulated = force && std::string(force) == "1";
    if (emulated || !recordingFrames(out)) {
      out = Frames();
      emulatedFrames(out);
    }
    return out;
  }();
  return f;
}

rc::ChainOptions shippedOptions() {
  rc::ChainOptions options;
  for (const char* name : {"prefilter.yaml", "postfilter.yaml", "tsd_mapper.yaml"}) {
    std::vector<std::string> errors;
    if (!rc::loadChainParams(std::string(SOURCE_DIR) + "/config/" + name, options, errors)) {
      for (const std::string& e : errors) std::cerr << "bench_chain: " << e << "\n";
      std::cerr << "bench_chain: config/" << name << " not used\n";
      options = rc::ChainOptions();
      break;
    }
  }
  return options;
}

bool decode(const Frames& f, size_t i, scip::EchoRecord& record, rc::EchoScan& scan) {
  std::string status, error;
  if (!scip::parseDataReply(f.replies[i], f.request, record, status, error)) return false;
  scip::toEchoScan(record, f.device, f.request, scan);
  return true;
}

// The surfaces a robot knows after the scans: the offline chain once over them, its last run.
const std::vector<rc::GlobalSurface>& knownSurfaces(const rc::ChainOptions& options) {
  static const std::vector<rc::GlobalSurface> surfaces = [&] {
    const Frames& f = frames();
    // Without the map refinement, so that its mapper's poses are those of the timed passes.
    rc::ChainOptions first_pass = options;
    first_pass.refine_map = false;
    rc::ReflectionChain chain(first_pass, true);
    scip::EchoRecord record;
    rc::EchoScan scan;
    for (size_t i = 0; i < f.replies.size(); ++i)
      if (decode(f, i, record, scan)) chain.process(scan, f.stamps_ns[i], std::nullopt);
    return chain.finish().surfaces;
  }();
  return surfaces;
}

enum Stage { kDecode, kPreFilter, kMapper, kPostFilter, kStages };
const std::array<const char*, kStages> kStageNames = {"decode", "prefilter", "mapper",
                                                      "postfilter"};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return 0.0;
  return v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
}

void BM_ChainPerScan(benchmark::State& state) {
  const Frames& f = frames();
  const rc::ChainOptions options = shippedOptions();
  const std::vector<rc::GlobalSurface>& surfaces = knownSurfaces(options);
  const std::string load_before = loadAverage();
  const size_t n = f.replies.size();
  // cpu[stage][scan] over the passes; total per scan and pass, and the wall time likewise.
  std::vector<std::vector<std::vector<double>>> cpu(kStages, std::vector<std::vector<double>>(n));
  std::vector<std::vector<double>> total(n), wall(n);
  size_t decode_failures = 0, registered = 0, stored = 0, runs_due = 0, rejected = 0;
  double run_ms = 0.0;
  for (auto _ : state) {
    rc::PreFilter prefilter(options.prefilter);
    rc::PreFilterResult result;
    rc::TsdMapperCore mapper(options.mapper);
    rc::PostFilter classifier(options.classifier);
    classifier.setSurfaces(surfaces);
    scip::EchoRecord record;
    rc::EchoScan scan;
    decode_failures = registered = stored = runs_due = rejected = 0;
    for (size_t i = 0; i < n; ++i) {
      const auto wall_start = std::chrono::steady_clock::now();
      double t[kStages + 1];
      t[0] = cpuMs();
      if (!decode(f, i, record, scan)) {
        ++decode_failures;
        continue;
      }
      t[1] = cpuMs();
      prefilter.setKnownSurfaces(
          rc::surfacesInSensorFrame(classifier.surfaces(), mapper.predict()));
      prefilter.process(scan, result);
      benchmark::DoNotOptimize(result.labels.data());
      t[2] = cpuMs();
      const rc::MapperUpdate update = mapper.addScan(rc::mappingScan(scan, result.labels));
      t[3] = cpuMs();
      rc::PostFilter::Added added;
      const bool taken =
          classifier.addScan(scan, result.labels, update.pose, f.stamps_ns[i], added);
      benchmark::DoNotOptimize(added.labels.data());
      t[4] = cpuMs();
      wall[i].push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall_start)
              .count());
      for (int s = 0; s < kStages; ++s) cpu[s][i].push_back(t[s + 1] - t[s]);
      total[i].push_back(t[kStages] - t[0]);
      registered += update.registered;
      stored += added.stored;
      runs_due += added.run_due;
      rejected += !taken;
    }
    state.PauseTiming();
    const double start = cpuMs();
    benchmark::DoNotOptimize(classifier.run(classifier.snapshot()).labels.data());
    run_ms = cpuMs() - start;
    state.ResumeTiming();
  }
  const std::string load_after = loadAverage();

  // Per scan the median over the passes, then across the scans.
  const auto perScan = [&](const std::vector<std::vector<double>>& samples) {
    std::vector<double> out;
    for (const auto& s : samples)
      if (!s.empty()) out.push_back(median(s));
    return out;
  };
  std::ostringstream table;
  char line[256];
  table << "bench_chain: " << f.source << ", " << state.iterations() << " passes\n";
  table << "bench_chain: load before " << load_before << " | after " << load_after << "\n";
  std::snprintf(line, sizeof(line), "  %-11s %12s %12s %12s %12s %14s\n", "stage (CPU)",
                "median ms", "p99 ms", "mean ms", "max ms", "core@40Hz med");
  table << line;
  const auto row = [&](const std::string& name, const std::vector<double>& per_scan) {
    const double med = median(per_scan), p99 = quantile(per_scan, 0.99);
    const double mean =
        per_scan.empty() ? 0.0
                         : std::accumulate(per_scan.begin(), per_scan.end(), 0.0) / per_scan.size();
    const double max = per_scan.empty() ? 0.0 : *std::max_element(per_scan.begin(), per_scan.end());
    std::snprintf(line, sizeof(line), "  %-11s %12.4f %12.4f %12.4f %12.4f %13.2f%%\n",
                  name.c_str(), med, p99, mean, max, 100.0 * med / kScanPeriodMs);
    table << line;
    state.counters[name + "_med_us"] = med * 1e3;
    state.counters[name + "_p99_us"] = p99 * 1e3;
    return std::array<double, 3>{med, p99, mean};
  };
  for (int s = 0; s < kStages; ++s) row(kStageNames[s], perScan(cpu[s]));
  const auto whole = row("total", perScan(total));
  const auto wall_row = row("total_wall", perScan(wall));
  (void)wall_row;
  std::snprintf(line, sizeof(line),
                "  share of one core at 40 Hz (CPU per scan / 25 ms): median %.2f %%, p99 %.2f "
                "%%, mean %.2f %%\n",
                100.0 * whole[0] / kScanPeriodMs, 100.0 * whole[1] / kScanPeriodMs,
                100.0 * whole[2] / kScanPeriodMs);
  table << line;
  std::snprintf(line, sizeof(line),
                "  per pass: %zu registered, %zu stored, %zu runs due (left out), %zu rejected, "
                "%zu decode failures; %zu known surfaces; one run over the history %.1f ms CPU\n",
                registered, stored, runs_due, rejected, decode_failures, surfaces.size(), run_ms);
  table << line;
  std::cerr << table.str() << std::flush;

  state.counters["scans"] = n;
  state.counters["surfaces"] = surfaces.size();
  state.counters["core_share_med_pct"] = 100.0 * whole[0] / kScanPeriodMs;
  state.counters["core_share_p99_pct"] = 100.0 * whole[1] / kScanPeriodMs;
  state.counters["core_share_mean_pct"] = 100.0 * whole[2] / kScanPeriodMs;
  state.counters["runs_due"] = runs_due;
  state.counters["run_ms"] = run_ms;
  state.SetLabel(std::string(f.recorded ? "recording" : "emulated museum") + ", load " +
                 load_after.substr(0, load_after.find(' ')));
}

}  // namespace

BENCHMARK(BM_ChainPerScan)->Unit(benchmark::kMillisecond)->Iterations(10);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("loadavg_at_start", loadAverage());
  std::cerr << "bench_chain: load at start " << loadAverage() << "\n";
  benchmark::RunSpecifiedBenchmarks();
  std::cerr << "bench_chain: load at end " << loadAverage() << "\n";
  benchmark::Shutdown();
  return 0;
}
