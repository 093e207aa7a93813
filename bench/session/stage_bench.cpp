// Google Benchmark programs of the combined tick: each stage of the tick on the built-in pinch
// (the ball held), and the whole tick on the pinch, on 100 objects and on a ball felt as 1M
// triangles. Each iteration runs one whole tick, stage by stage (timed_tick) or as tick(), and
// reports the time of the part named (manual time); the counters are the median, p99 and p99.9
// of those times in microseconds, since the tick budget cares about tails.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "haptics/clock.hpp"
#include "scenes/bench/bench.hpp"
#include "scenes/bench/bench_scenes.hpp"
#include "scenes/program/program_registry.hpp"

namespace graspsim::scenes {
namespace {

constexpr int kIterations = 20000;

const haptics::Registry& registry() {
  static const haptics::Registry r = program_registry();
  return r;
}

std::unique_ptr<SessionModel> compile(SceneDescription scene) { return compile_session(std::move(scene), {GRASPSIM_DATA_DIR}); }

const SessionModel& pinch() {
  static const std::unique_ptr<SessionModel> m = compile(pinch_scene());
  return *m;
}

void report(benchmark::State& bench, std::vector<std::uint32_t>& ns, const BenchSession& session) {
  if (session.status() != SessionStatus::ok) bench.SkipWithError("the session refused its inputs");
  const TimeStats s = time_stats(ns);
  bench.counters["median_us"] = s.median;
  bench.counters["p99_us"] = s.p99;
  bench.counters["p999_us"] = s.p999;
  bench.counters["max_us"] = s.max;
}

BenchSession& warmed(std::unique_ptr<BenchSession>& session, const SessionModel& model) {
  session = std::make_unique<BenchSession>(model, registry());
  for (std::uint64_t k = 0; k < kPinchWarmupTicks; ++k) {  // until the fingers hold
    session->prepare();
    session->tick();
    session->finish();
  }
  return *session;
}

// One stage's time; the whole tick runs every iteration, so the state moves as in a run.
void BM_Stage(benchmark::State& bench, Stage stage) {
  std::unique_ptr<BenchSession> owner;
  BenchSession& session = warmed(owner, pinch());
  const auto i = static_cast<std::size_t>(stage);
  std::vector<std::uint32_t> ns;
  ns.reserve(kIterations);
  StageClock clock;
  for (auto _ : bench) {
    session.prepare();
    session.timed_tick(clock);
    session.finish();
    ns.push_back(elapsed_ns(clock.at_ns[i], clock.at_ns[i + 1]));
    bench.SetIterationTime(static_cast<double>(ns.back()) * 1e-9);
  }
  report(bench, ns, session);
}
BENCHMARK_CAPTURE(BM_Stage, input, Stage::input)->Iterations(kIterations)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage, contact, Stage::contact)->Iterations(kIterations)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage, avatar, Stage::avatar)->Iterations(kIterations)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage, sim, Stage::sim)->Iterations(kIterations)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage, output, Stage::output)->Iterations(kIterations)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage, publish, Stage::publish)->Iterations(kIterations)->UseManualTime()->Unit(benchmark::kMicrosecond);

// tick() itself on a scene.
void tick_of(benchmark::State& bench, const SessionModel& model) {
  std::unique_ptr<BenchSession> owner;
  BenchSession& session = warmed(owner, model);
  std::vector<std::uint32_t> ns;
  ns.reserve(kIterations);
  for (auto _ : bench) {
    session.prepare();
    const std::int64_t t0 = haptics::monotonic_ns();
    session.tick();
    ns.push_back(elapsed_ns(t0, haptics::monotonic_ns()));
    session.finish();
    bench.SetIterationTime(static_cast<double>(ns.back()) * 1e-9);
  }
  report(bench, ns, session);
}

void BM_TickPinch(benchmark::State& bench) { tick_of(bench, pinch()); }
BENCHMARK(BM_TickPinch)->Iterations(kIterations)->UseManualTime()->Unit(benchmark::kMicrosecond);

void BM_TickObjects(benchmark::State& bench) {
  const auto model = compile(objects_scene(static_cast<int>(bench.range(0))));
  tick_of(bench, *model);
}
BENCHMARK(BM_TickObjects)->Arg(10)->Arg(100)->Iterations(kIterations)->UseManualTime()->Unit(benchmark::kMicrosecond);

// The pinch of a ball felt as kMeshRings[i] rings; fingers of range(1) mm.
void BM_TickMeshPinch(benchmark::State& bench) {
  const auto model = compile(mesh_pinch_scene(static_cast<double>(bench.range(1)) * 1e-3));
  feel_sphere_as_mesh(*model, "ball", kMeshRings[bench.range(0)]);
  tick_of(bench, *model);
}
BENCHMARK(BM_TickMeshPinch)->ArgsProduct({{0, 3}, {0, 5}})->Iterations(kIterations)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace graspsim::scenes
