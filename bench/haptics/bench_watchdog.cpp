// The watchdog in time (the test counts its events; this measures): the tick stalls at tick
// 300 and the bench reports how long after the stall began, and after the last command, zero
// force reached the device, against the 5 ms bound (SafetyConfig::watchdog_timeout_s). On a
// shared machine a scheduling gap can trip the watchdog first: that run reports tripped_early.
#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "haptics/clock.hpp"
#include "haptics/loop.hpp"
#include "haptics/scripted.hpp"

using namespace graspsim::haptics;

namespace {

// Notes when it was last given a force and when zero first followed it.
class TimedDevice final : public Device {
 public:
  const std::string& name() const override { return name_; }
  DeviceLimits limits() const override { return virtual_device_limits(); }
  void open() override {}
  void close() override {}
  DeviceStatus read(DeviceSample& out) override {
    out.status = DeviceStatus::ok;
    out.sequence = reads_++;
    return out.status;
  }
  DeviceStatus write(const DeviceCommand& c) override {
    const bool zero = c.force_n[0] == 0.0 && c.force_n[1] == 0.0 && c.force_n[2] == 0.0;
    if (!zero) last_force_ns.store(monotonic_ns());
    else if (last_force_ns.load() != 0 && first_zero_ns.load() == 0) first_zero_ns.store(monotonic_ns());
    return DeviceStatus::ok;
  }
  std::atomic<std::int64_t> last_force_ns{0}, first_zero_ns{0};

 private:
  std::string name_ = "timed:0";
  std::uint64_t reads_ = 0;
};

void BM_WatchdogZeroAfterStall(benchmark::State& state) {
  for (auto _ : state) {
    TimedDevice d;
    LoopConfig config;
    config.lock_memory = false;
    config.print_warnings = false;
    config.safety.ramp_in_s = 0.02;
    HapticLoop loop({&d}, config);
    std::atomic<std::int64_t> stall_ns{0};
    loop.start([&](const TickInput& in, std::span<DeviceCommand> out) {
      out[0].force_n = {1.0, 0, 0};
      if (in.tick == 300) {
        stall_ns.store(monotonic_ns());
        std::this_thread::sleep_for(std::chrono::milliseconds(60));
      }
    });
    const LoopReport r = loop.wait();
    state.counters["tripped_early"] = r.ticks < 300 ? 1.0 : 0.0;
    if (r.ticks >= 300) {
      state.counters["zero_after_stall_ms"] = static_cast<double>(d.first_zero_ns.load() - stall_ns.load()) * 1e-6;
      state.counters["zero_after_last_command_ms"] =
          static_cast<double>(d.first_zero_ns.load() - d.last_force_ns.load()) * 1e-6;
    }
    state.counters["bound_ms"] = config.safety.watchdog_timeout_s * 1e3;
  }
}
BENCHMARK(BM_WatchdogZeroAfterStall)->Iterations(5)->Unit(benchmark::kMillisecond);

}  // namespace
