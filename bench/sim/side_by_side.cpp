// One side of bench/sim/side_by_side.sh: bench/sim's resting scenes on the sim of one revision,
// compiled in a namespace of its own (-Dgraspsim=graspsim_SIDE), so that the sims of several
// revisions link into one Google Benchmark program and run interleaved in one process. Not
// built by CMake: the script compiles it once per revision.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "tests/sim/sim_scenes.hpp"

#define SBS_STR2(x) #x
#define SBS_STR(x) SBS_STR2(x)

namespace graspsim::sim {
namespace {

void report_tails(benchmark::State& bench, std::vector<double>& us) {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  auto at = [&](double q) { return us[std::min(us.size() - 1, static_cast<std::size_t>(q * static_cast<double>(us.size())))]; };
  bench.counters["median_us"] = at(0.5);
  bench.counters["p99_us"] = at(0.99);
  bench.counters["p999_us"] = at(0.999);
  bench.counters["max_us"] = us.back();
}

void timed(benchmark::State& bench, const Model& model, State& state) {
  std::vector<double> us;
  us.reserve(1 << 20);
  for (auto _ : bench) {
    const auto t0 = std::chrono::steady_clock::now();
    step(model, state);
    const auto t1 = std::chrono::steady_clock::now();
    if (us.size() < us.capacity()) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  report_tails(bench, us);
}

void mixed(benchmark::State& bench) {
  const Model model = scenes::resting_mixed(100);
  State state = make_state(model);
  scenes::run(model, state, 1000);
  timed(bench, model, state);
}

void boxes(benchmark::State& bench) {
  const Model model = scenes::resting_boxes(100);
  State state = make_state(model);
  scenes::run(model, state, 100);
  timed(bench, model, state);
}

const int registered = [] {
  benchmark::RegisterBenchmark(SBS_STR(SIDE) "/resting_mixed_100", mixed)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark(SBS_STR(SIDE) "/resting_boxes_100", boxes)->Unit(benchmark::kMicrosecond);
  return 0;
}();

}  // namespace
}  // namespace graspsim::sim
