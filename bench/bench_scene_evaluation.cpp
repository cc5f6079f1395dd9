// The generalization evaluation over the 20 held-out scenes, one seed per benchmark, two at a
// time as evaluate_scenes --jobs 2 runs them: emulation, the chain with truth poses and with
// the mapper's, scoring. Reports each seed's wall time and scans, and the 20 seeds' total.
#include <benchmark/benchmark.h>

#include <chrono>
#include <thread>

#include "reflection_classifier/evaluation/scene_evaluation.h"

namespace rc = reflection_classifier;

namespace {

void BM_HeldOutScenesTwoAtATime(benchmark::State& state) {
  const std::vector<uint32_t> seeds = rc::emulator::heldOutSeeds();
  for (auto _ : state) {
    size_t scans[2] = {0, 0};
    std::vector<std::thread> workers;
    for (int w = 0; w < 2; ++w)
      workers.emplace_back([&, w] {
        for (size_t i = w; i < seeds.size(); i += 2)
          scans[w] +=
              rc::evaluation::evaluateScene(rc::emulator::generateScene(seeds[i]), {}).scans;
      });
    for (auto& t : workers) t.join();
    state.counters["seeds"] = static_cast<double>(seeds.size());
    state.counters["scans"] = static_cast<double>(scans[0] + scans[1]);
  }
}
BENCHMARK(BM_HeldOutScenesTwoAtATime)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_OneHeldOutScene(benchmark::State& state) {
  const rc::emulator::GeneratedScene scene = rc::emulator::generateScene(1001);
  for (auto _ : state) {
    const rc::evaluation::SceneEvaluation e = rc::evaluation::evaluateScene(scene, {});
    state.counters["scans"] = static_cast<double>(e.scans);
  }
}
BENCHMARK(BM_OneHeldOutScene)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
