// The cost of one grasp-quality evaluation (contact/grasp_quality.hpp) against the number of
// contacts and the cone's edges: soft fingers spread over a 3 cm sphere (a Fibonacci lattice).
//   build/bench/contact/bench_grasp_quality --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
// L1 alone (the union's hull) and with the L-infinity form (the Minkowski sum's hull) where its
// points stay within kMaxMinkowskiPoints; and the whole hand's mix, two soft fingers and the
// rest hard (the segments: point contacts with friction), L1 alone as the session evaluates it
// once the Minkowski sum is past its limit.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "contact/grasp_quality.hpp"

namespace {

using namespace graspsim::contact;

std::vector<GraspContact> spread(int n, int soft = -1) {
  std::vector<GraspContact> out;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), a = golden * i;
    const glm::dvec3 normal(r * std::cos(a), r * std::sin(a), z);
    const bool torsion = soft < 0 || i < soft;
    out.push_back({.point_m = 0.03 * normal, .normal = normal, .mu = 0.6, .torsion_m = torsion ? 0.004 : 0.0});
  }
  return out;
}

void run(benchmark::State& state, bool linf, int soft = -1) {
  const std::vector<GraspContact> contacts = spread(static_cast<int>(state.range(0)), soft);
  const GraspObject object{.characteristic_length_m = 0.03};
  const GraspQualitySettings settings{.cone_edges = static_cast<int>(state.range(1)), .max_minkowski_points = linf ? kMaxMinkowskiPoints : 0};
  double sum = 0.0;
  for (auto _ : state) {
    const GraspQuality q = grasp_quality(contacts, object, settings);
    sum += q.epsilon_l1;
    benchmark::DoNotOptimize(sum);
  }
  state.counters["minkowski_points"] = static_cast<double>(minkowski_point_count(contacts, settings.cone_edges));
}

void BM_GraspQualityL1(benchmark::State& state) { run(state, false); }
void BM_GraspQualityBoth(benchmark::State& state) { run(state, true); }
void BM_GraspQualityHand(benchmark::State& state) { run(state, false, 2); }

BENCHMARK(BM_GraspQualityL1)->ArgsProduct({{2, 3, 5, 10}, {4, 8, 16}})->Unit(benchmark::kMicrosecond);
// the Minkowski sum within its limit: (m + 3)^k <= kMaxMinkowskiPoints
BENCHMARK(BM_GraspQualityBoth)->Args({2, 4})->Args({2, 8})->Args({2, 16})->Args({3, 4})->Unit(benchmark::kMicrosecond);

// the whole hand: the two haptic fingers soft, every segment hard
BENCHMARK(BM_GraspQualityHand)->ArgsProduct({{2, 3, 5, 10, 20, 40}, {4, 8, 16}})->Unit(benchmark::kMicrosecond);

}  // namespace
