#pragma once
// Running a session: its devices made and opened, the haptic loop (offline: run_offline as fast
// as the machine goes; real time: the 1 kHz clock and the watchdog), the session log recorded or
// replayed, and what came out (the recording, tick times, why it stopped).
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "haptics/device.hpp"
#include "haptics/loop.hpp"
#include "haptics/registry.hpp"
#include "scenes/session/recording.hpp"
#include "scenes/session/session.hpp"
#include "scenes/session/tick_times.hpp"

namespace graspsim::scenes {

/// Watches a run from the snapshots its tick publishes: the renderer and the glTF recorder of
/// scenes/render/. run_scene hands it snapshots and nothing else; the session never calls it.
class RunWatcher {
 public:
  virtual ~RunWatcher() = default;
  /// Before the first tick, on the calling thread. `threaded`: the run is paced by the clock
  /// and watch() runs on a thread of its own; otherwise wants() and see() are called between
  /// ticks on the loop's thread (offline, deterministic).
  virtual void begin(const SessionModel& model, bool threaded) = 0;
  /// Offline, after each tick in order: whether it wants the snapshot that tick published.
  virtual bool wants(std::uint64_t tick) = 0;
  /// Offline: that snapshot, between two ticks.
  virtual void see(const Snapshot& snapshot) = 0;
  /// Paced runs: sets up (e.g. a GL context), sets `ready`, then takes snapshots as they come
  /// until `stop` is set (then once more). The first tick waits for `ready`, so that the set-up
  /// does not compete with the clock's first periods; after it, the watcher must never make the
  /// tick wait (the buffer is lock-free). It must not throw: it keeps its own errors for its
  /// owner to report after the run (and sets `ready` on an error too).
  virtual void watch(SnapshotBuffer& snapshots, std::atomic<bool>& ready, const std::atomic<bool>& stop) = 0;
};

struct RunOptions {
  CompileOptions compile;
  const haptics::Registry* registry = nullptr;  ///< backends by name (the program registers the hardware)
  bool realtime = false;
  /// Offline devices on the 1 kHz clock (real-time pace, for a live view); the same ticks.
  bool paced = false;
  RunWatcher* watcher = nullptr;  ///< frames, glTF, live view (scenes/render/); none: nullptr
  std::string record_path;  ///< write the session log here (empty: none)
  std::string replay_path;  ///< feed the devices from this session log instead (empty: none)
  bool progress = false;    ///< a progress bar on stderr
  haptics::SafetyConfig safety;  ///< force clamp, rate limit, ramp-in and watchdog of every device
  /// The recording streams to disk as the run goes (recording_stream.hpp): forces.csv here,
  /// every `log_every`th row (empty: the run writes none; write_outputs writes it after), and
  /// the row file the recording is read back from in `recording_dir` (empty: $TMPDIR or /tmp).
  std::string forces_csv_path;
  int log_every = 1;
  std::string recording_dir;
  /// An offline run that is not paced: SIGINT or SIGTERM stop it after the tick under way, as
  /// they stop a real-time run, so that every row recorded before it is written (graspsim run).
  bool stop_on_signal = false;
};


struct RunResult {
  std::unique_ptr<SessionModel> model;
  std::unique_ptr<SessionState> state;  ///< at the end of the run
  Recording recording;
  haptics::LoopReport loop;
  std::string session_error;  ///< why the session stopped feeling, if it did
  TickTimes times;
  TickTimeHistogram tick_histogram;  ///< each tick's cost, input to publish (times is its summary)
  double wall_s = 0.0;
  std::uint64_t final_hash = 0;
  /// replay only: commands compared with the log's and how many differed (bit for bit)
  std::uint64_t replay_compared = 0, replay_mismatched = 0;
  /// forces.csv as the run wrote it (RunOptions::forces_csv_path; empty: not written)
  std::string forces_csv_path;
  /// A write of the recording that failed (a full disk), naming the file: "" when none.
  std::string recording_error;
  /// Rows whose grasp-quality evaluation a real-time writer deferred while behind (the value
  /// before repeats; recording_stream.hpp).
  std::uint64_t grasp_deferred_rows = 0;
};

/// The haptic devices of a session, one per haptic finger in finger order, made (closed) from
/// the scene, or replayed from a session log. Throws SceneError naming the finger's device.
std::vector<std::unique_ptr<haptics::Device>> make_devices(const SessionModel& model, const RunOptions& options);

/// The devices of a run, opened (and homed in real time), with an idle scripted device when the
/// scene has none (the loop's clock needs one). Throws SceneError naming a device that cannot be
/// made or opened, after closing the others.
std::vector<std::unique_ptr<haptics::Device>> open_devices(const SessionModel& model, const RunOptions& options);

/// The haptic loop's configuration for a run: the scene's period, the options' safety; offline,
/// no real-time priority, no memory lock, no warnings (a paced run keeps Ctrl-C and a watchdog
/// that a busy machine does not trip).
haptics::LoopConfig loop_config(const SessionModel& model, const RunOptions& options);

/// Compiles and runs the scene for its duration, the recording streamed to disk (bounded memory
/// for a run of any length; the disk it takes is checked first, check_recording_space). Throws SceneError for a scene that cannot be
/// built or devices that cannot be made or opened; what happened during the run is in the result.
RunResult run_scene(SceneDescription scene, const RunOptions& options);

}  // namespace graspsim::scenes
