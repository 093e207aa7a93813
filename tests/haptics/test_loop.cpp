// The haptic loop: watchdog, faults, signals, determinism and no allocation in the tick.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <thread>
#include <tuple>

#include "haptics/loop.hpp"
#include "haptics/operator.hpp"
#include "haptics/recorder.hpp"
#include "haptics/scripted.hpp"
#include "haptics/session_log.hpp"
#include "loop_config.hpp"
#include "probe_device.hpp"
#include "tests/support/alloc_counter.hpp"

using namespace graspsim::haptics;
using graspsim::haptics::test::is_zero;
using graspsim::haptics::test::ProbeDevice;

namespace {

LoopConfig test_config() {
  LoopConfig c = graspsim::haptics::test::quiet_loop_config();
  c.safety.ramp_in_s = 0.02;
  return c;
}


}  // namespace

// The watchdog, by counting events, not by a wall clock (the 5 ms bound asserted in time
// skipped itself on a busy machine, so a loaded CI asserted nothing; bench/haptics measures the
// time). The tick stalls at tick 300 until the watchdog has zeroed both devices: whatever the
// load, the watchdog must trip (on the stall, or earlier on a scheduling gap over its bound),
// every completed tick wrote exactly one command, the stalled tick wrote none, and every
// command after the completed ticks is zero.
TEST(HapticLoop, WatchdogZeroesEveryDeviceAfterTheLastCompletedTick) {
  ProbeDevice a("probe:0"), b("probe:1");
  a.open();
  b.open();
  LoopConfig config = test_config();
  config.safety.watchdog_timeout_s = SafetyConfig{}.watchdog_timeout_s;  // the 5 ms default
  HapticLoop loop({&a, &b}, config);
  std::atomic<bool> stalled{false};
  loop.start([&](const TickInput& in, std::span<DeviceCommand> out) {
    out[0].force_n = {1.0, 0, 0};
    out[1].force_n = {0, -2.0, 0};
    if (in.tick != 300) return;
    stalled.store(true);
    const std::size_t before = b.write_count();
    // wait for the watchdog's zero on the second device (a guard of 10 s against a hang)
    for (int i = 0; i < 10000 && b.write_count() == before; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  const LoopReport r = loop.wait();
  ASSERT_EQ(r.reason, StopReason::watchdog) << r.message;
  EXPECT_NE(r.message.find("watchdog: no fresh command within the 5.000 ms bound"), std::string::npos) << r.message;
  EXPECT_LE(r.ticks, 300u);
  if (stalled.load()) {
    EXPECT_EQ(r.ticks, 300u);  // the stalled tick never completed
  }
  for (ProbeDevice* d : {&a, &b}) {
    ASSERT_GT(d->write_count(), r.ticks) << d->name() << ": the watchdog wrote nothing";
    // the ramp-in starts from zero; once it is under way every completed tick sent a force
    for (std::size_t i = 25; i < r.ticks; ++i) EXPECT_FALSE(is_zero(d->write_at(i).force_n)) << d->name() << " tick " << i;
    for (std::size_t i = r.ticks; i < d->write_count(); ++i) EXPECT_TRUE(is_zero(d->write_at(i).force_n)) << d->name() << " write " << i;
  }
}

TEST(HapticLoop, VanishingDeviceGetsZeroLastAClearErrorAndAnIntactLog) {
  ProbeDevice a("probe:0"), b("probe:1", 500);
  a.open();
  b.open();
  const std::string path = ::testing::TempDir() + "vanish.gslog";
  {
    SessionRecorder rec(path, make_session_header(std::vector<Device*>{&a, &b}));
    HapticLoop loop({&a, &b}, test_config());
    loop.set_recorder(&rec);
    const LoopReport r = loop.run_for(2.0, [](const TickInput&, std::span<DeviceCommand> out) {
      out[0].force_n = {0, 0, 1.5};
      out[1].force_n = {0, 0, -1.5};
    });
    EXPECT_EQ(r.reason, StopReason::device_fault);
    EXPECT_EQ(r.device, 1);
    EXPECT_EQ(r.device_status, DeviceStatus::disconnected);
    EXPECT_NE(r.message.find("device 'probe:1' reported disconnected"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("check its connection"), std::string::npos) << r.message;
    EXPECT_EQ(r.ticks, 500u);
  }
  EXPECT_TRUE(is_zero(a.last_write().force_n));
  EXPECT_TRUE(is_zero(b.last_write().force_n));
  const SessionLog log = read_session_log(path);
  EXPECT_EQ(log.trailing_bytes, 0u);
  ASSERT_EQ(log.ticks(), 501u);  // 500 ticks and the closing record
  for (std::size_t t = 0; t < 500; ++t) ASSERT_EQ(log.tick[t], t);
  EXPECT_TRUE(log.loop_flags[500] & loop_fault);
  EXPECT_TRUE(is_zero(log.command(500, 0).force_n));
  EXPECT_TRUE(is_zero(log.command(500, 1).force_n));
  EXPECT_DOUBLE_EQ(log.command(499, 0).force_n[2], 1.5);
}

TEST(HapticLoop, ATickThatThrowsStopsWithZeroForce) {
  ProbeDevice a("probe:0");
  a.open();
  HapticLoop loop({&a}, test_config());
  const LoopReport r = loop.run_offline(1000, [](const TickInput& in, std::span<DeviceCommand> out) {
    out[0].force_n = {0, 1, 0};
    if (in.tick == 50) throw std::runtime_error("contact solver diverged");
  });
  EXPECT_EQ(r.reason, StopReason::tick_error);
  EXPECT_NE(r.message.find("contact solver diverged"), std::string::npos);
  EXPECT_EQ(r.ticks, 50u);
  EXPECT_TRUE(is_zero(a.last_write().force_n));
  EXPECT_FALSE(is_zero(a.write_at(49).force_n));
}

TEST(HapticLoop, SigtermZeroesAndReportsWithoutKillingTheProcess) {
  ProbeDevice a("probe:0");
  a.open();
  HapticLoop loop({&a}, test_config());
  loop.start([](const TickInput& in, std::span<DeviceCommand> out) {
    out[0].force_n = {2, 0, 0};
    if (in.tick == 100) std::raise(SIGTERM);
  });
  const LoopReport r = loop.wait();
  EXPECT_EQ(r.reason, StopReason::sigterm);
  EXPECT_NE(r.message.find("interrupted by SIGTERM"), std::string::npos);
  EXPECT_TRUE(is_zero(a.last_write().force_n));
  EXPECT_LE(r.ticks, 102u);
}

TEST(HapticLoop, NonFiniteCommandsAreGuardedTickByTick) {
  ProbeDevice a("probe:0");
  a.open();
  HapticLoop loop({&a}, test_config());
  const LoopReport r = loop.run_offline(100, [](const TickInput& in, std::span<DeviceCommand> out) {
    out[0].force_n = {in.tick == 60 ? NAN : 1.0, 0, 0};
  });
  EXPECT_EQ(r.reason, StopReason::requested);
  EXPECT_TRUE(is_zero(a.write_at(60).force_n));
  EXPECT_DOUBLE_EQ(a.write_at(59).force_n[0], 1.0);
  EXPECT_DOUBLE_EQ(a.write_at(61).force_n[0], 1.0);  // within the 1 N per tick rate limit
}

TEST(HapticLoop, OfflineRunsAreBitForBitReproducible) {
  const auto run = [] {
    VirtualOperator op("operator:0", Trajectory::builtin("press"));
    op.open();
    HapticLoop loop({&op}, test_config());
    std::vector<glm::dvec3> positions;
    positions.reserve(3000);
    loop.run_offline(3000, [&](const TickInput& in, std::span<DeviceCommand> out) {
      const glm::dvec3& p = in.samples[0].position_m;
      positions.push_back(p);
      if (p[2] < 0.0) out[0].force_n = {0, 0, -1000.0 * p[2] - 5.0 * in.samples[0].velocity_m_per_s[2]};
    });
    return positions;
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), 3000u);
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::dvec3)));
  // the wall at z = 0 held the finger: it wanted -10 mm; the 1000 N/m wall against the
  // 200 N/m finger balances at -10 mm * 200 / (200 + 1000)
  double lowest = 0.0;
  for (const glm::dvec3& p : a) lowest = std::min(lowest, p[2]);
  EXPECT_NEAR(lowest, -0.01 * 200.0 / 1200.0, 3e-4);
}

// Forwards to an offline device and keeps every sample and command that crossed it.
class Tap final : public Device {
 public:
  explicit Tap(Device& inner) : inner_(inner) {}
  const std::string& name() const override { return inner_.name(); }
  DeviceLimits limits() const override { return inner_.limits(); }
  void open() override { inner_.open(); }
  void close() override { inner_.close(); }
  DeviceStatus read(DeviceSample& out) override {
    const DeviceStatus s = inner_.read(out);
    samples.push_back(out);
    return s;
  }
  DeviceStatus write(const DeviceCommand& c) override {
    commands.push_back(c);
    return inner_.write(c);
  }
  bool save_state(std::vector<std::uint8_t>& out) const override { return inner_.save_state(out); }
  bool restore_state(std::span<const std::uint8_t> b) override { return inner_.restore_state(b); }
  std::vector<DeviceSample> samples;
  std::vector<DeviceCommand> commands;

 private:
  Device& inner_;
};

TEST(HapticLoop, AnOfflineRunRestoredAtATickRepeatsBitForBit) {
  VirtualOperator op("operator:0", Trajectory::builtin("press"));
  Tap tap(op);
  tap.open();
  LoopConfig config = test_config();
  config.safety.ramp_in_s = 1.0;  // the ramp and the rate limit are both under way at tick 500
  HapticLoop loop({&tap}, config);
  std::vector<std::uint64_t> ticks;
  const auto wall = [&](const TickInput& in, std::span<DeviceCommand> out) {
    ticks.push_back(in.tick);
    const glm::dvec3& p = in.samples[0].position_m;
    if (p.z < 0.005) out[0].force_n = {0, 0, 3000.0 * (0.005 - p.z)};
  };
  ASSERT_EQ(loop.run_offline(500, wall).reason, StopReason::requested);
  std::vector<std::uint8_t> loop_state, device_state;
  loop.save_state(loop_state);
  ASSERT_TRUE(tap.save_state(device_state));
  const auto run_1000 = [&] {
    tap.samples.clear();
    tap.commands.clear();
    ticks.clear();
    EXPECT_EQ(loop.resume_offline(1000, wall).ticks, 1000u);
    return std::make_tuple(tap.samples, tap.commands, ticks);
  };
  const auto [samples_a, commands_a, ticks_a] = run_1000();
  ASSERT_TRUE(loop.restore_state(loop_state));
  ASSERT_TRUE(tap.restore_state(device_state));
  const auto [samples_b, commands_b, ticks_b] = run_1000();
  ASSERT_EQ(samples_a.size(), 1000u);
  ASSERT_EQ(commands_a.size(), 1001u);  // and the zero force of the stop
  ASSERT_EQ(samples_b.size(), samples_a.size());
  ASSERT_EQ(commands_b.size(), commands_a.size());
  EXPECT_EQ(ticks_a.front(), 500u);  // the tick numbers go on
  EXPECT_EQ(ticks_a, ticks_b);
  EXPECT_EQ(0, std::memcmp(samples_a.data(), samples_b.data(), samples_a.size() * sizeof(DeviceSample)));
  EXPECT_EQ(0, std::memcmp(commands_a.data(), commands_b.data(), commands_a.size() * sizeof(DeviceCommand)));
  // the run pushed against the wall (forces were sent) and moved the finger
  double largest_n = 0.0;
  for (const DeviceCommand& c : commands_a) largest_n = std::max(largest_n, c.force_n.z);
  EXPECT_GT(largest_n, 1.0);
  EXPECT_NE(samples_a.front().position_m.z, samples_a.back().position_m.z);
  // without the restore a further run starts elsewhere: the state is what made them equal
  const auto [samples_c, commands_c, ticks_c] = run_1000();
  EXPECT_NE(0, std::memcmp(samples_a.data(), samples_c.data(), samples_a.size() * sizeof(DeviceSample)));
  EXPECT_EQ(ticks_c.front(), 1500u);
}

TEST(HapticLoop, RestoringAStateOfAnotherKindChangesNothing) {
  VirtualOperator op("operator:0", Trajectory::builtin("press"));
  ScriptedDevice scripted("scripted:0", Trajectory::builtin("square"));
  op.open();
  scripted.open();
  std::vector<std::uint8_t> op_state, scripted_state;
  ASSERT_TRUE(op.save_state(op_state));
  ASSERT_TRUE(scripted.save_state(scripted_state));
  EXPECT_FALSE(op.restore_state(scripted_state));
  EXPECT_FALSE(scripted.restore_state(op_state));
  std::vector<std::uint8_t> torn(op_state.begin(), op_state.end() - 1);
  EXPECT_FALSE(op.restore_state(torn));
  ProbeDevice probe("probe:0");  // a device without a saved state, as hardware is
  std::vector<std::uint8_t> none{1, 2, 3};
  EXPECT_FALSE(probe.save_state(none));
  EXPECT_TRUE(none.empty());
  EXPECT_FALSE(probe.restore_state(op_state));
  HapticLoop one({&op}, test_config()), two({&op, &scripted}, test_config());
  std::vector<std::uint8_t> loop_state;
  two.save_state(loop_state);
  EXPECT_FALSE(one.restore_state(loop_state));
  EXPECT_TRUE(two.restore_state(loop_state));
}

TEST(HapticLoop, TheTickAllocatesNothingAfterWarmUp) {
  VirtualOperator a("operator:0", Trajectory::builtin("press"));
  VirtualOperator b("operator:1", Trajectory::builtin("square"));
  a.open();
  b.open();
  const std::string path = ::testing::TempDir() + "alloc.gslog";
  SessionRecorder rec(path, make_session_header(std::vector<Device*>{&a, &b}));
  HapticLoop loop({&a, &b}, test_config());
  loop.set_gravity_compensation(0, GravityModel{});
  loop.set_recorder(&rec);
  std::size_t at_100 = 0, at_900 = 0;
  const LoopReport r = loop.run_for(0.9, [&](const TickInput& in, std::span<DeviceCommand> out) {
    if (in.tick == 100) at_100 = graspsim::test::allocation_count();
    if (in.tick == 899) at_900 = graspsim::test::allocation_count();
    out[0].force_n = {0, 0, 0.5};
  });
  EXPECT_EQ(r.reason, StopReason::requested) << r.message;
  EXPECT_EQ(r.ticks, 900u);
  EXPECT_EQ(at_900 - at_100, 0u);
}

TEST(HapticLoop, RealTimeStatisticsCountEveryTick) {
  ProbeDevice a("probe:0");
  a.open();
  HapticLoop loop({&a}, test_config());
  const LoopReport r = loop.run_for(0.3, [](const TickInput&, std::span<DeviceCommand>) {});
  EXPECT_EQ(r.ticks, 300u);
  std::uint64_t total = 0;
  for (auto c : r.stats.latency_histogram) total += c;
  EXPECT_EQ(total, r.stats.ticks);
  EXPECT_GE(r.stats.worst_latency_s, r.stats.latency_quantile_s(0.5) - 1e-6);
  EXPECT_GT(r.stats.rate_hz(), 0.0);
  std::printf("[ measured ] 300 ticks: %.1f Hz, p99 latency %.0f us, worst %.0f us, missed %llu; %s\n",
              r.stats.rate_hz(), r.stats.latency_quantile_s(0.99) * 1e6, r.stats.worst_latency_s * 1e6,
              static_cast<unsigned long long>(r.stats.missed_deadlines),
              r.realtime.warning.empty() ? "real-time ok" : r.realtime.warning.c_str());
}

TEST(LoopStats, QuantilesComeFromTheHistogram) {
  LoopStats s;
  s.latency_histogram[9] = 90;    // 90 ticks woke 9-10 us late
  s.latency_histogram[99] = 9;    // 9 ticks 99-100 us late
  s.latency_histogram[LoopStats::histogram_bins - 1] = 1;  // one past the histogram's end
  s.worst_latency_s = 0.025;
  EXPECT_DOUBLE_EQ(s.latency_quantile_s(0.5), 10e-6);
  EXPECT_DOUBLE_EQ(s.latency_quantile_s(0.9), 10e-6);
  EXPECT_DOUBLE_EQ(s.latency_quantile_s(0.99), 100e-6);
  EXPECT_DOUBLE_EQ(s.latency_quantile_s(0.999), 0.025);  // the open-ended bin: the worst case
  s.ticks = 1001;
  s.elapsed_s = 1.0;
  EXPECT_DOUBLE_EQ(s.rate_hz(), 1000.0);
}
