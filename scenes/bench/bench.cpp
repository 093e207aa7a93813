// The combined tick timed offline: a session driven by its own devices, tick() timed per call,
// its stages timed one by one (bench.hpp).
#include "scenes/bench/bench.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "haptics/clock.hpp"
#include "haptics/loop.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/session/run.hpp"
#include "scenes/session/session_stages.hpp"

namespace graspsim::scenes {
namespace {

// Rows kept by a benchmark's recording: publish writes a full row every tick, as in a run,
// and the oldest are dropped (outside the tick) when it is full.
constexpr std::size_t kRecordedRows = 4096;

// the backends that run offline; the hardware ones wait on a real device
bool offline_backend(const std::string& name) { return name == "scripted" || name == "operator" || name == "replay"; }

void refuse_hardware(const SessionModel& model) {
  for (const FingerDescription& f : model.scene.fingers) {
    if (offline_backend(f.device.backend)) continue;
    throw SceneError(f.device.where + "/backend: graspsim bench runs offline and \"" + f.device.backend +
                     "\" is a real device; give the finger a scripted or operator device");
  }
  if (model.wrist_device) {
    const DeviceDescription& d = *model.scene.hand->wrist_from->device;
    if (!offline_backend(d.backend))
      throw SceneError(d.where + "/backend: graspsim bench runs offline and \"" + d.backend +
                       "\" is a real device; give the wrist a scripted device");
  }
}

}  // namespace

SessionStatus timed_tick(const SessionModel& model, SessionState& state, std::span<const haptics::DeviceSample> samples_in,
                         std::span<haptics::DeviceCommand> commands_out, Recording& recording, SnapshotBuffer& snapshots,
                         StageClock& clock) {
  static_assert(stages::kStageBoundaries == kStageCount + 1, "a clock reading at every stage boundary");
  return stages::run_stages(model, state, samples_in, commands_out, recording, snapshots,
                            [&clock](std::size_t k) { clock.at_ns[k] = haptics::monotonic_ns(); });
}

BenchSession::BenchSession(const SessionModel& model, const haptics::Registry& registry)
    : model_(model),
      state_(std::make_unique<SessionState>(model)),
      samples_(model.devices()),
      commands_(model.devices()),
      recording_(model.column_names, kRecordedRows) {
  refuse_hardware(model);
  RunOptions options;
  options.registry = &registry;
  devices_ = make_devices(model, options);
  for (auto& d : devices_) {
    try {
      d->open();
    } catch (const std::exception& e) {
      throw SceneError(e.what());  // a device error names the device and the fix
    }
  }
  size_snapshots(model, snapshots_);
}

BenchSession::~BenchSession() {
  for (auto& d : devices_) {
    try {
      d->close();
    } catch (const std::exception&) {
      // an offline device has nothing left to release
    }
  }
}

void BenchSession::prepare() {
  for (std::size_t i = 0; i < devices_.size(); ++i) devices_[i]->read(samples_[i]);
  if (recording_.rows() == recording_.capacity()) recording_.clear();
  for (haptics::DeviceCommand& c : commands_) c = {};
}

SessionStatus BenchSession::tick() { return scenes::tick(model_, *state_, samples_, commands_, recording_, snapshots_); }

SessionStatus BenchSession::timed_tick(StageClock& clock) {
  return scenes::timed_tick(model_, *state_, samples_, commands_, recording_, snapshots_, clock);
}

void BenchSession::finish() {
  for (std::size_t i = 0; i < devices_.size(); ++i) devices_[i]->write(commands_[i]);
}

std::uint32_t elapsed_ns(std::int64_t from_ns, std::int64_t to_ns) {
  const std::int64_t d = std::clamp<std::int64_t>(to_ns - from_ns, 0, std::numeric_limits<std::uint32_t>::max());
  return static_cast<std::uint32_t>(d);
}

TimeStats time_stats(std::vector<std::uint32_t>& ns) {
  TimeStats s;
  if (ns.empty()) return s;
  std::sort(ns.begin(), ns.end());
  const auto us = [](std::uint64_t t) { return static_cast<double>(t) * 1e-3; };
  const auto rank = [&](double q) {
    const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(ns.size())));
    return us(ns[std::clamp<std::size_t>(k, 1, ns.size()) - 1]);
  };
  s.median = rank(0.5);
  s.p99 = rank(0.99);
  s.p999 = rank(0.999);
  s.max = us(ns.back());
  std::uint64_t sum = 0;
  for (const std::uint32_t t : ns) sum += t;
  s.mean = us(sum) / static_cast<double>(ns.size());
  return s;
}

BenchResult bench_scene(SceneDescription scene, const BenchOptions& options) {
  return bench_model(*compile_session(std::move(scene), options.compile), options);
}

namespace {

// One pass through the haptic loop as graspsim run drives it offline (run.hpp's open_devices and
// loop_config): the scene's devices, their force safety and gravity compensation, a fresh state.
// `tick(state, in, commands, recording, snapshots)` runs the session's tick; the run stops at
// the first refusal, as run's does. Returns the state's hash at the end.
template <class Tick>
std::uint64_t drive_loop(const SessionModel& model, const BenchOptions& options, std::uint64_t ticks, Tick&& tick) {
  RunOptions run;
  run.compile = options.compile;
  run.registry = options.registry;
  std::vector<std::unique_ptr<haptics::Device>> devices = open_devices(model, run);
  std::vector<haptics::Device*> raw;
  for (auto& d : devices) raw.push_back(d.get());
  SessionState state(model);
  Recording recording(model.column_names, kRecordedRows);
  SnapshotBuffer snapshots;
  size_snapshots(model, snapshots);
  haptics::HapticLoop loop(raw, loop_config(model, run));
  bool stopping = false;
  loop.run_offline(ticks, [&](const haptics::TickInput& in, std::span<haptics::DeviceCommand> commands) {
    if (recording.rows() == recording.capacity()) recording.clear();  // outside the timed tick
    if (tick(state, in, commands, recording, snapshots) != SessionStatus::ok && !stopping) {
      stopping = true;
      loop.request_stop();
    }
  });
  for (auto& d : devices) {
    try {
      d->close();
    } catch (const std::exception&) {
      // an offline device has nothing left to release
    }
  }
  return hash_session(state);
}

}  // namespace

BenchResult bench_model(const SessionModel& model, const BenchOptions& options) {
  if (options.registry == nullptr) throw std::logic_error("bench_model: no registry");
  refuse_hardware(model);
  BenchResult r;
  r.scene = model.scene.name;
  r.fingers = model.fingers.size();
  r.objects = model.object_count;
  r.warmup_ticks = options.warmup_ticks;
  r.ticks = options.ticks;
  const std::uint64_t total = options.warmup_ticks + options.ticks;
  const auto measured = static_cast<std::size_t>(options.ticks);

  // 1. tick() per call, timed as graspsim run times it, and the allocations each call makes
  std::vector<std::uint32_t> tick_ns;
  tick_ns.reserve(measured);
  const std::uint64_t hash_of_tick = drive_loop(model, options, total, [&](SessionState& state, const haptics::TickInput& in,
                                                                            std::span<haptics::DeviceCommand> commands,
                                                                            Recording& recording, SnapshotBuffer& snapshots) {
    const std::size_t a0 = options.allocation_count != nullptr ? options.allocation_count() : 0;
    const std::int64_t t0 = haptics::monotonic_ns();
    const SessionStatus s = tick(model, state, in.samples, commands, recording, snapshots);
    const std::int64_t t1 = haptics::monotonic_ns();
    const std::size_t a1 = options.allocation_count != nullptr ? options.allocation_count() : 0;
    if (in.tick >= options.warmup_ticks) {
      tick_ns.push_back(elapsed_ns(t0, t1));
      r.allocations += a1 - a0;
    }
    if (s != SessionStatus::ok && r.error.empty()) r.error = "tick " + std::to_string(in.tick) + ": " + explain_status(model, state);
    return s;
  });
  r.allocations_counted = options.allocation_count != nullptr;
  r.ticks = tick_ns.size();
  r.allocations_per_tick = r.ticks > 0 ? static_cast<double>(r.allocations) / static_cast<double>(r.ticks) : 0.0;
  r.tick_us = time_stats(tick_ns);
  r.ticks_per_second = r.tick_us.mean > 0.0 ? 1e6 / r.tick_us.mean : 0.0;

  // 2. the same ticks with the clock read between the stages (the same stage sequence)
  std::array<std::vector<std::uint32_t>, kStageCount> stage_ns;
  for (auto& v : stage_ns) v.reserve(measured);
  StageClock clock;
  r.state_hash = drive_loop(model, options, total, [&](SessionState& state, const haptics::TickInput& in,
                                                       std::span<haptics::DeviceCommand> commands, Recording& recording,
                                                       SnapshotBuffer& snapshots) {
    const SessionStatus s = timed_tick(model, state, in.samples, commands, recording, snapshots, clock);
    if (in.tick >= options.warmup_ticks) {
      for (std::size_t i = 0; i < kStageCount; ++i) stage_ns[i].push_back(elapsed_ns(clock.at_ns[i], clock.at_ns[i + 1]));
    }
    return s;
  });
  for (std::size_t i = 0; i < kStageCount; ++i) r.stage_us[i] = time_stats(stage_ns[i]);
  if (r.error.empty() && r.state_hash != hash_of_tick) {
    char why[200];
    std::snprintf(why, sizeof why, "the stage-by-stage run ended in state %016llx and tick() in %016llx: timed_tick no longer "
                  "calls what tick() calls", static_cast<unsigned long long>(r.state_hash), static_cast<unsigned long long>(hash_of_tick));
    r.error = why;
  }
  return r;
}

}  // namespace graspsim::scenes
