// Decoding one full UTM-30LX-EW multi-echo reply (1081 steps, 3 echoes each, NE / HE format).
#include <benchmark/benchmark.h>

#include "reflection_classifier/scip/protocol.h"

namespace scip = reflection_classifier::scip;

namespace {

std::string threeEchoReply(const scip::DataRequest& request) {
  scip::EchoRecord record;
  record.timestamp_ms = 123456;
  for (int step = 0; step < request.steps(); ++step) {
    record.offsets.push_back(record.distance_mm.size());
    for (int echo = 0; echo < 3; ++echo) {
      record.distance_mm.push_back(1000 + 7 * step + 900 * echo);
      record.intensity.push_back(2000 + step);
    }
  }
  record.offsets.push_back(record.distance_mm.size());
  return scip::formatDataReply(request, 0, request.continuous() ? "99" : "00", record);
}

void decode(benchmark::State& state, const char* name) {
  scip::DataRequest request;
  request.name = name;
  const std::string reply = threeEchoReply(request);
  scip::EchoRecord record;
  std::string status, error;
  for (auto _ : state) {
    const bool ok = scip::parseDataReply(reply, request, record, status, error);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(record.distance_mm.data());
  }
  state.SetBytesProcessed(state.iterations() * reply.size());
  state.counters["reply_bytes"] = reply.size();
}

void BM_DecodeNE(benchmark::State& state) { decode(state, "NE"); }
void BM_DecodeHE(benchmark::State& state) { decode(state, "HE"); }

}  // namespace

BENCHMARK(BM_DecodeNE);
BENCHMARK(BM_DecodeHE);
BENCHMARK_MAIN();
