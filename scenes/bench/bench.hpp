#pragma once
// `graspsim bench`: the combined tick timed offline (issue 17). A scene's session is driven by
// its own offline devices (read before each tick, written after it: neither is part of the
// tick), twice from the same start: once through tick() itself (its time and the allocations
// each call makes), once through its stages called one by one with the clock read between them
// (each stage's time). Both runs must end in the same state hash, which shows that the stages
// still make up the tick.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "haptics/device.hpp"
#include "haptics/registry.hpp"
#include "scenes/session/recording.hpp"
#include "scenes/session/session.hpp"

namespace graspsim::scenes {

/// The stages of the tick as the benchmark reports them: input is read_inputs and
/// drive_objects, the others one stage function each (session_stages.hpp).
enum class Stage { input, contact, avatar, sim, output, publish };
inline constexpr std::size_t kStageCount = 6;
inline constexpr std::array<std::string_view, kStageCount> kStageNames = {"input", "contact", "avatar", "sim", "output", "publish"};

/// The clock (haptics::monotonic_ns) read around each stage of one tick: stage s ran from
/// at_ns[s] to at_ns[s + 1].
struct StageClock {
  std::array<std::int64_t, kStageCount + 1> at_ns{};
};

/// tick() with the clock read between its stages: the same calls in the same order, so the
/// same state afterwards, bit for bit. Allocates nothing.
SessionStatus timed_tick(const SessionModel& model, SessionState& state, std::span<const haptics::DeviceSample> samples_in,
                         std::span<haptics::DeviceCommand> commands_out, Recording& recording, SnapshotBuffer& snapshots,
                         StageClock& clock);

/// A compiled session driven by its own devices (scripted, operator or replay), one tick at a
/// time, for benchmarks. The recording keeps the newest rows only, so a run may be any length.
class BenchSession {
 public:
  /// Makes and opens the model's devices; throws SceneError naming a device that cannot be made.
  BenchSession(const SessionModel& model, const haptics::Registry& registry);
  ~BenchSession();  ///< closes the devices
  BenchSession(const BenchSession&) = delete;
  BenchSession& operator=(const BenchSession&) = delete;

  /// Before each tick, outside it: reads every device; makes room in the recording.
  void prepare();
  /// The tick itself (tick()).
  SessionStatus tick();
  /// The tick stage by stage (timed_tick()).
  SessionStatus timed_tick(StageClock& clock);
  /// After each tick, outside it: the commands to the devices.
  void finish();

  const SessionModel& model() const { return model_; }
  SessionStatus status() const { return state_->status; }
  SessionState& state() { return *state_; }
  std::span<const haptics::DeviceSample> samples() const { return samples_; }
  const Recording& recording() const { return recording_; }

 private:
  const SessionModel& model_;
  std::unique_ptr<SessionState> state_;
  std::vector<std::unique_ptr<haptics::Device>> devices_;
  std::vector<haptics::DeviceSample> samples_;
  std::vector<haptics::DeviceCommand> commands_;
  Recording recording_;
  SnapshotBuffer snapshots_;
};

/// Order statistics of a set of per-tick times, in microseconds. Quantile q is the
/// nearest-rank value: the ceil(q n)-th smallest.
struct TimeStats {
  double median = 0.0, p99 = 0.0, p999 = 0.0, max = 0.0, mean = 0.0;
};
/// The statistics of times in nanoseconds; sorts `ns` in place.
TimeStats time_stats(std::vector<std::uint32_t>& ns);
/// A clock interval as time_stats takes it (saturated at 4.29 s).
std::uint32_t elapsed_ns(std::int64_t from_ns, std::int64_t to_ns);

struct BenchOptions {
  CompileOptions compile;
  const haptics::Registry* registry = nullptr;  ///< the program's backends
  std::uint64_t warmup_ticks = 1000;  ///< run, not measured
  std::uint64_t ticks = 10000;        ///< measured, after the warm-up
  /// operator new calls so far in this process (the program's counter); null: not counted
  std::size_t (*allocation_count)() = nullptr;
};

struct BenchResult {
  std::string scene;  ///< its name
  std::size_t fingers = 0, objects = 0;
  std::uint64_t warmup_ticks = 0, ticks = 0;
  TimeStats tick_us;                            ///< tick() per call
  std::array<TimeStats, kStageCount> stage_us;  ///< per stage, from the stage-by-stage run
  bool allocations_counted = false;
  std::uint64_t allocations = 0;  ///< made inside tick() over the measured ticks
  double allocations_per_tick = 0.0;
  double ticks_per_second = 0.0;  ///< 1 / mean tick time: the tick alone, one thread
  std::uint64_t state_hash = 0;   ///< at the end (both runs agree, or `error` says not)
  std::string error;              ///< why the measurement is not to be trusted; empty when fine
};

/// Measures a compiled session (see the top of this file). Throws SceneError for devices that
/// cannot be made.
BenchResult bench_model(const SessionModel& model, const BenchOptions& options);

/// Compiles the scene and measures it; throws SceneError for a scene that cannot be compiled.
BenchResult bench_scene(SceneDescription scene, const BenchOptions& options);

}  // namespace graspsim::scenes
