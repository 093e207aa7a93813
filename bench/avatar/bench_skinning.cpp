// Skinning the fitted hand (avatar::skin_hand: positions and normals): the WebXR mesh (1360
// vertices) and the same influences repeated to 100k vertices, at a posture that changes every
// call. Targets (issue 16): under 20 us and under 1 ms. The *Tail runs time calls one by one.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "avatar/hand_mesh.hpp"
#include "bench/avatar/tail_counters.hpp"
#include "haptics/file_io.hpp"

namespace {

using namespace graspsim::avatar;

const HandModel& model() {
  static const HandModel m = [] {
    const std::string path = GRASPSIM_DATA_DIR "/hand/santello_synergies.csv";
    return build_hand_model(Side::right, 2,
                            parse_synergy_csv(graspsim::haptics::read_regular_file(path, kMaxSynergyCsvBytes, "synergies"), path));
  }();
  return m;
}

// The WebXR right hand, or its vertices repeated (cycling) up to `vertices`.
HandMesh mesh(std::size_t vertices) {
  const std::string path = GRASPSIM_DATA_DIR "/hand/webxr-generic-hand/right.glb";
  HandMesh m = load_hand_mesh(graspsim::haptics::read_regular_file(path, kMaxHandMeshBytes, "hand mesh"), path, model());
  const std::size_t n = m.rest_positions_m.size();
  for (std::size_t i = n; i < vertices; ++i) {
    m.rest_positions_m.push_back(m.rest_positions_m[i % n]);
    m.rest_normals.push_back(m.rest_normals[i % n]);
    m.vertex_slots.push_back(m.vertex_slots[i % n]);
    m.vertex_weights.push_back(m.vertex_weights[i % n]);
  }
  return m;
}

// A 1 Hz wave of every flexion around the mean posture, one sample per call.
JointVector posture(long call) {
  JointVector q = model().mean_rad;
  const double s = 0.3 * std::sin(2.0 * M_PI * static_cast<double>(call % 1000) / 1000.0);
  for (int j = 0; j < kJointCount; ++j)
    if (j % kJointsPerFinger != 0) q[j] += s;
  return q;
}

void BM_SkinHand(benchmark::State& bench) {
  const HandMesh m = mesh(static_cast<std::size_t>(bench.range(0)));
  SkinnedHand out = make_skinned_hand(m);
  long call = 0;
  for (auto _ : bench) {
    skin_hand(m, posture(call++), Pose{glm::dvec3(0.0, 0.0, 0.1)}, out);
    benchmark::DoNotOptimize(out.positions_m.data());
    benchmark::ClobberMemory();
  }
  bench.counters["vertices"] = static_cast<double>(m.rest_positions_m.size());
}
BENCHMARK(BM_SkinHand)->ArgName("vertices")->Arg(1360)->Arg(100000)->Unit(benchmark::kMicrosecond);

// Per-call latency distribution: `calls` calls timed one by one, as counters (ns).
void BM_SkinHandTail(benchmark::State& bench) {
  const HandMesh m = mesh(static_cast<std::size_t>(bench.range(0)));
  SkinnedHand out = make_skinned_hand(m);
  std::vector<double> ns(static_cast<std::size_t>(bench.range(1)));
  for (auto _ : bench) {
    for (std::size_t k = 0; k < ns.size(); ++k) {
      const JointVector q = posture(static_cast<long>(k));
      const auto t0 = std::chrono::steady_clock::now();
      skin_hand(m, q, Pose{}, out);
      benchmark::DoNotOptimize(out.positions_m.data());
      ns[k] = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    }
  }
  graspsim::bench::set_tail_counters(bench, ns);
}
BENCHMARK(BM_SkinHandTail)->ArgNames({"vertices", "calls"})->Args({1360, 20000})->Args({100000, 2000})->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
