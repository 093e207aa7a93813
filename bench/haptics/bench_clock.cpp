// The 1 kHz clock (issue 5): 10 s at 1 kHz, measured rate, wake-up jitter (p50, p99, p99.9,
// worst) and missed deadlines; and the cost of the loop's own work per tick, offline.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "haptics/loop.hpp"
#include "haptics/operator.hpp"
#include "haptics/recorder.hpp"
#include "haptics/scripted.hpp"

using namespace graspsim::haptics;

namespace {

void wall(const TickInput& in, std::span<DeviceCommand> out) {
  for (std::size_t d = 0; d < in.samples.size(); ++d) {
    const double z = in.samples[d].position_m[2];
    if (z < 0.0) out[d].force_n = {0, 0, -2500.0 * z - 4.0 * in.samples[d].velocity_m_per_s[2]};
  }
}

// 10 s of the real-time loop with two devices and the session recorder, as a session runs.
void BM_Clock1kHz10s(benchmark::State& state) {
  for (auto _ : state) {
    VirtualOperator a("operator:0", Trajectory::builtin("press"));
    VirtualOperator b("operator:1", Trajectory::builtin("square"));
    a.open();
    b.open();
    SessionRecorder rec("/tmp/graspsim_bench_clock.gslog", make_session_header(std::vector<Device*>{&a, &b}));
    LoopConfig config;
    config.safety.watchdog_timeout_s = 1.0;  // measure the clock, do not stop on a hiccup
    HapticLoop loop({&a, &b}, config);
    loop.set_recorder(&rec);
    const LoopReport r = loop.run_for(10.0, wall);
    const LoopStats& s = r.stats;
    state.counters["rate_hz"] = s.rate_hz();
    state.counters["jitter_p50_us"] = s.latency_quantile_s(0.5) * 1e6;
    state.counters["jitter_p99_us"] = s.latency_quantile_s(0.99) * 1e6;
    state.counters["jitter_p999_us"] = s.latency_quantile_s(0.999) * 1e6;
    state.counters["jitter_worst_us"] = s.worst_latency_s * 1e6;
    state.counters["tick_worst_us"] = s.worst_tick_s * 1e6;
    state.counters["missed"] = static_cast<double>(s.missed_deadlines);
    state.counters["ticks"] = static_cast<double>(r.ticks);
    state.counters["realtime"] = r.realtime.realtime_priority ? 1 : 0;
    state.counters["mlocked"] = r.realtime.memory_locked ? 1 : 0;
    if (r.reason != StopReason::requested) state.SkipWithError(r.message.c_str());
  }
}
BENCHMARK(BM_Clock1kHz10s)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// The loop's own work per tick (read, safety, write, record) with two devices, no sleeping.
void BM_OfflineTick(benchmark::State& state) {
  VirtualOperator a("operator:0", Trajectory::builtin("press"));
  VirtualOperator b("operator:1", Trajectory::builtin("square"));
  a.open();
  b.open();
  SessionRecorder rec("/tmp/graspsim_bench_tick.gslog", make_session_header(std::vector<Device*>{&a, &b}),
                      RecorderConfig{1 << 16, 0.01});
  LoopConfig config;
  HapticLoop loop({&a, &b}, config);
  loop.set_recorder(&rec);
  const std::uint64_t ticks = 10000;
  for (auto _ : state) loop.run_offline(ticks, wall);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * ticks));
}
BENCHMARK(BM_OfflineTick)->Unit(benchmark::kMillisecond);

}  // namespace
