// Running a compiled session through the haptic loop, offline or in real time.
#include "scenes/session/run.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "haptics/clock.hpp"
#include "haptics/recorder.hpp"
#include "haptics/replay.hpp"
#include "haptics/scripted.hpp"
#include "haptics/trajectory.hpp"
#include "haptics/session_log.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/session/recording_stream.hpp"

namespace graspsim::scenes {
namespace {

// Set by the offline run's SIGINT/SIGTERM handler (async-signal-safe: a lock-free store only).
std::atomic<int> g_offline_signal{0};
void on_offline_signal(int signo) { g_offline_signal.store(signo, std::memory_order_relaxed); }

// SIGINT and SIGTERM caught for the length of an offline run that asked for it, the old handlers
// restored on every way out.
class OfflineSignals {
 public:
  explicit OfflineSignals(bool on) : on_(on) {
    if (!on_) return;
    g_offline_signal.store(0);
    struct sigaction sa {};
    sa.sa_handler = on_offline_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~OfflineSignals() {
    if (!on_) return;
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  int caught() const { return on_ ? g_offline_signal.load(std::memory_order_relaxed) : 0; }

 private:
  bool on_;
  struct sigaction old_int_ {}, old_term_ {};
};

// "[#########...........]  45%  4.50 / 10.00 s" on stderr, rewritten in place.
void draw_progress(std::uint64_t done, std::uint64_t total, double dt_s) {
  const double f = total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total);
  char bar[31];
  const int filled = static_cast<int>(f * 30.0);
  for (int i = 0; i < 30; ++i) bar[i] = i < filled ? '#' : '.';
  bar[30] = '\0';
  std::fprintf(stderr, "\r[%s] %3d%%  %.2f / %.2f s", bar, static_cast<int>(f * 100.0), static_cast<double>(done) * dt_s,
               static_cast<double>(total) * dt_s);
  std::fflush(stderr);
}

// Draws the bar every 100 ms while the loop runs, on its own thread (the tick never prints).
class Progress {
 public:
  Progress(bool on, const haptics::HapticLoop& loop, std::uint64_t total, double dt_s) {
    if (!on) return;
    thread_ = std::thread([this, &loop, total, dt_s] {
      while (!stop_.load()) {
        draw_progress(loop.ticks_done(), total, dt_s);
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      draw_progress(loop.ticks_done(), total, dt_s);
      std::fprintf(stderr, "\n");
    });
  }
  ~Progress() { finish(); }
  void finish() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// The watcher's thread of a paced run, stopped and joined on every way out.
struct WatchThread {
  std::atomic<bool> ready{false};
  std::atomic<bool> stop{false};
  std::thread thread;
  ~WatchThread() {
    stop.store(true);
    if (thread.joinable()) thread.join();
  }
};

// Closes every device on a way out with an error of its own: a device that cannot close has
// nothing left to close.
void close_quietly(std::vector<std::unique_ptr<haptics::Device>>& devices) {
  for (auto& o : devices) {
    try {
      o->close();
    } catch (const std::exception&) {
    }
  }
}

void open_all(std::vector<std::unique_ptr<haptics::Device>>& devices, bool realtime) {
  for (auto& d : devices) {
    try {
      d->open();
      if (realtime) d->home();
    } catch (const std::exception& e) {
      close_quietly(devices);
      throw SceneError(e.what());  // a device error names the device and the fix
    }
  }
}

}  // namespace

std::vector<std::unique_ptr<haptics::Device>> open_devices(const SessionModel& model, const RunOptions& options) {
  std::vector<std::unique_ptr<haptics::Device>> devices = make_devices(model, options);
  // a scene of objects alone still runs on the haptic loop's clock: an idle device keeps it going
  if (devices.empty()) devices.push_back(std::make_unique<haptics::ScriptedDevice>("scripted:idle", haptics::Trajectory::builtin("still")));
  open_all(devices, options.realtime);
  return devices;
}

haptics::LoopConfig loop_config(const SessionModel& model, const RunOptions& options) {
  haptics::LoopConfig config;
  config.period_s = model.dt_s;
  config.safety = options.safety;
  if (!options.realtime) {
    config.realtime_priority = false;
    config.lock_memory = false;
    config.handle_signals = options.paced;  // Ctrl-C ends a paced run with its outputs written
    config.print_warnings = false;
    if (options.paced) {
      // simulated devices hold no one's hand: a tick late on a busy machine is no fault
      config.safety.watchdog_timeout_s = 1.0;
      config.watchdog_poll_s = 0.01;
    }
  }
  return config;
}

RunResult run_scene(SceneDescription scene, const RunOptions& options) {
  RunResult r;
  const StreamFiles files{options.forces_csv_path, options.log_every, options.recording_dir};
  check_recording_space(scene, files);
  r.model = compile_session(std::move(scene), options.compile);
  const SessionModel& model = *r.model;
  r.state = std::make_unique<SessionState>(model);
  SnapshotBuffer snapshots;
  size_snapshots(model, snapshots);

  std::vector<std::unique_ptr<haptics::Device>> devices = open_devices(model, options);
  // after the devices: a scene refused for one of them writes no forces.csv
  std::unique_ptr<RecordingStream> stream;
  try {
    stream = std::make_unique<RecordingStream>(model, files, options.realtime);
  } catch (const std::runtime_error& e) {
    close_quietly(devices);
    throw SceneError(e.what());
  }
  Recording& recording = stream->recording();
  std::vector<haptics::Device*> raw;
  for (auto& d : devices) raw.push_back(d.get());
  const haptics::LoopConfig config = loop_config(model, options);
  const bool clocked = options.realtime || options.paced;
  haptics::HapticLoop loop(raw, config);
  std::unique_ptr<haptics::SessionRecorder> recorder;
  if (!options.record_path.empty()) {
    try {
      recorder = std::make_unique<haptics::SessionRecorder>(options.record_path, haptics::make_session_header(raw, model.dt_s));
    } catch (const std::exception& e) {
      throw SceneError(std::string("--record: ") + e.what());
    }
    loop.set_recorder(recorder.get());
  }

  TickTimeHistogram tick_us;
  SessionState& state = *r.state;
  bool stop_asked = false;
  RunWatcher* watcher = options.watcher;
  const OfflineSignals signals(options.stop_on_signal && !clocked);
  if (watcher != nullptr) watcher->begin(model, clocked);
  Snapshot seen = snapshots.back();  // offline: the watcher's copy, sized once (taking it allocates nothing)
  auto fn = [&](const haptics::TickInput& in, std::span<haptics::DeviceCommand> commands) {
    const std::int64_t t0 = haptics::monotonic_ns();
    const SessionStatus s = tick(model, state, in.samples, commands, recording, snapshots);
    const std::int64_t t1 = haptics::monotonic_ns();
    tick_us.add(static_cast<double>(t1 - t0) * 1e-3);
    if ((s != SessionStatus::ok || signals.caught() != 0) && !stop_asked) {
      stop_asked = true;
      loop.request_stop();  // an atomic store: the loop stops before the next tick, zero force first
    }
    // offline, between ticks and outside their timing: the watcher sees the ticks it asks for
    if (!clocked && watcher != nullptr && watcher->wants(in.tick) && snapshots.take(seen)) watcher->see(seen);
  };

  const auto wall0 = std::chrono::steady_clock::now();
  {
    Progress progress(options.progress, loop, model.ticks, model.dt_s);
    if (clocked) {
      WatchThread watching;
      if (watcher != nullptr) {
        watching.thread = std::thread([&] { watcher->watch(snapshots, watching.ready, watching.stop); });
        // the watcher's set-up (llvmpipe's threads, its first allocations) before the clock starts:
        // beside the loop's first periods it tripped the 5 ms watchdog at tick 0 about 1 run in 50
        while (!watching.ready.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      loop.start(fn, model.ticks);
      r.loop = loop.wait();
    } else {
      r.loop = loop.run_offline(model.ticks, fn);
    }
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (recorder) recorder->close();
  for (auto& d : devices) {
    if (auto* replay = dynamic_cast<haptics::ReplayDevice*>(d.get())) {
      r.replay_compared += replay->compared_commands();
      r.replay_mismatched += replay->mismatched_commands();
    }
    try {
      d->close();
    } catch (const std::exception&) {
      // closing sends zero force first; a vanished device has nothing left to close
    }
  }
  // a signal after the last tick interrupted nothing
  if (const int sig = signals.caught(); sig != 0 && r.loop.reason == haptics::StopReason::requested && r.loop.ticks < model.ticks) {
    r.loop.reason = sig == SIGINT ? haptics::StopReason::sigint : haptics::StopReason::sigterm;
    r.loop.message = std::string("interrupted by ") + (sig == SIGINT ? "SIGINT" : "SIGTERM") + " after " + std::to_string(r.loop.ticks) +
                     " ticks; every tick before it is recorded";
  }
  // the writer drains the ring; the recording is read back from its file
  try {
    r.recording = stream->finish();
  } catch (const std::runtime_error& e) {
    throw SceneError(e.what());
  }
  r.recording_error = stream->error();
  r.grasp_deferred_rows = stream->grasp_deferred();
  r.forces_csv_path = options.forces_csv_path;
  r.times = tick_us.summary();
  r.tick_histogram = tick_us;
  r.session_error = explain_status(model, state);
  r.final_hash = hash_session(state);
  return r;
}

}  // namespace graspsim::scenes
