#pragma once
// Each step timed alone, and the median, p99, p99.9 and max of the per-step times in
// microseconds as Google Benchmark counters, since the tick budget cares about tails (shared
// by step_bench.cpp and side_by_side.cpp).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "sim/sim.hpp"

namespace graspsim::sim::timing {

/// Sorts the per-step times and sets the counters.
inline void report_tails(benchmark::State& bench, std::vector<double>& us, const State& state) {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  auto at = [&](double q) { return us[std::min(us.size() - 1, static_cast<std::size_t>(q * static_cast<double>(us.size())))]; };
  bench.counters["median_us"] = at(0.5);
  bench.counters["p99_us"] = at(0.99);
  bench.counters["p999_us"] = at(0.999);
  bench.counters["max_us"] = us.back();
  bench.counters["manifolds"] = static_cast<double>(state.manifold_count);
}

/// One step per benchmark iteration, each timed on its own.
inline void run_steps(benchmark::State& bench, const Model& model, State& state) {
  std::vector<double> us;
  us.reserve(1 << 20);
  for (auto _ : bench) {
    const auto t0 = std::chrono::steady_clock::now();
    step(model, state);
    const auto t1 = std::chrono::steady_clock::now();
    if (us.size() < us.capacity()) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  report_tails(bench, us, state);
}

}  // namespace graspsim::sim::timing
