// The haptic loop: the tick, the real-time thread, the watchdog and the fail-safe stop.
#include "haptics/loop.hpp"

#include <sched.h>
#include <time.h>
#include <signal.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "haptics/bytes.hpp"

namespace graspsim::haptics {
namespace {

// Set by the SIGINT/SIGTERM handler (async-signal-safe: a lock-free store only).
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

void on_signal(int signo) { g_signal.store(signo, std::memory_order_relaxed); }

struct sigaction g_old_int, g_old_term;

bool is_fault(DeviceStatus s) { return s != DeviceStatus::ok && s != DeviceStatus::not_homed; }

std::string milliseconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f ms", s * 1e3);
  return buf;
}

}  // namespace

std::string_view to_string(StopReason reason) {
  switch (reason) {
    case StopReason::none: return "none";
    case StopReason::requested: return "requested";
    case StopReason::watchdog: return "watchdog";
    case StopReason::device_fault: return "device_fault";
    case StopReason::tick_error: return "tick_error";
    case StopReason::sigint: return "sigint";
    case StopReason::sigterm: return "sigterm";
  }
  return "unknown";
}

HapticLoop::HapticLoop(std::vector<Device*> devices, LoopConfig config)
    : devices_(std::move(devices)), config_(config) {
  if (devices_.empty()) throw std::invalid_argument("haptic loop: no devices given");
  if (!(std::isfinite(config.period_s) && config.period_s > 0.0 && config.period_s < 1.0))
    throw std::invalid_argument("haptic loop: period_s must be in (0, 1) s; 0.001 is 1 kHz");
  if (!(std::isfinite(config.safety.watchdog_timeout_s) && config.safety.watchdog_timeout_s > 0.0))
    throw std::invalid_argument("haptic loop: the watchdog timeout must be positive (default 5 ms)");
  if (!(config.watchdog_poll_s > 0.0 && 4.0 * config.watchdog_poll_s <= config.safety.watchdog_timeout_s))
    throw std::invalid_argument("haptic loop: the watchdog must poll at least 4 times per timeout");
  period_ns_ = std::llround(config.period_s * 1e9);
  for (Device* d : devices_) {
    if (d == nullptr) throw std::invalid_argument("haptic loop: a device is null");
    limits_.push_back(d->limits());
    safety_.emplace_back(config.safety, limits_.back(), config.period_s);
  }
  const std::size_t n = devices_.size();
  gravity_.resize(n);
  has_gravity_.assign(n, false);
  samples_.resize(n);
  requested_.resize(n);
  sent_.resize(n);
  flags_.resize(n);
}

HapticLoop::~HapticLoop() {
  if (loop_thread_.joinable()) {
    request_stop();
    wait();
  }
}

void HapticLoop::set_recorder(SessionRecorder* recorder) {
  if (recorder != nullptr && recorder->device_count() != devices_.size())
    throw std::invalid_argument("haptic loop: the recorder's log names " +
                                std::to_string(recorder->device_count()) + " devices, the loop has " +
                                std::to_string(devices_.size()));
  recorder_ = recorder;
}

void HapticLoop::set_gravity_compensation(std::size_t device, const GravityModel& model) {
  if (device >= devices_.size()) throw std::out_of_range("haptic loop: no device " + std::to_string(device));
  gravity_[device] = model;
  has_gravity_[device] = true;
}

bool HapticLoop::acquire_io() {
  int expected = io_idle;
  return io_state_.compare_exchange_strong(expected, io_loop, std::memory_order_acq_rel);
}

void HapticLoop::release_io() { io_state_.store(io_idle, std::memory_order_release); }

void HapticLoop::stop_with(StopReason reason, int device, DeviceStatus status) {
  int expected = 0;
  if (reason_.compare_exchange_strong(expected, static_cast<int>(reason))) {
    fault_device_ = device;
    fault_status_ = status;
  }
}

bool HapticLoop::step(std::uint64_t tick) {
  const int sig = realtime_mode_ ? g_signal.load(std::memory_order_relaxed) : 0;
  if (sig != 0) {
    stop_with(sig == SIGINT ? StopReason::sigint : StopReason::sigterm, -1, DeviceStatus::ok);
    return false;
  }
  if (stop_requested_.load(std::memory_order_relaxed)) {
    stop_with(StopReason::requested, -1, DeviceStatus::ok);
    return false;
  }
  const std::size_t n = devices_.size();
  // 1. input: every device's newest sample
  if (!acquire_io()) return false;  // the watchdog has taken the devices
  for (std::size_t d = 0; d < n; ++d) {
    const DeviceStatus st = devices_[d]->read(samples_[d]);
    samples_[d].status = st;
    if (is_fault(st)) {
      release_io();
      stop_with(StopReason::device_fault, static_cast<int>(d), st);
      return false;
    }
  }
  release_io();
  // 2. the user's tick
  for (DeviceCommand& c : requested_) c = DeviceCommand{};
  try {
    tick_(TickInput{tick, static_cast<double>(tick) * config_.period_s, samples_}, requested_);
  } catch (const std::exception& e) {
    tick_error_ = e.what();
    stop_with(StopReason::tick_error, -1, DeviceStatus::ok);
    return false;
  } catch (...) {
    tick_error_ = "an exception that is not a std::exception";
    stop_with(StopReason::tick_error, -1, DeviceStatus::ok);
    return false;
  }
  // 3. gravity compensation, then safety
  for (std::size_t d = 0; d < n; ++d) {
    if (has_gravity_[d]) {
      const glm::dvec3 g = gravity_[d].force(samples_[d].position_m);
      for (int a = 0; a < 3; ++a) requested_[d].force_n[a] += g[a];
    }
    flags_[d] = 0;
    if (samples_[d].status == DeviceStatus::not_homed) {
      // forces are not allowed before homing: treat it as an input-only device for now
      flags_[d] |= safety_no_output;
      sent_[d] = safety_[d].zero();
    } else {
      sent_[d] = safety_[d].filter(requested_[d], flags_[d]);
    }
  }
  // 4. output
  if (!acquire_io()) return false;
  for (std::size_t d = 0; d < n; ++d) {
    const DeviceStatus st = devices_[d]->write(sent_[d]);
    if (is_fault(st)) {
      release_io();
      samples_[d].status = st;
      stop_with(StopReason::device_fault, static_cast<int>(d), st);
      return false;
    }
  }
  last_command_ns_.store(monotonic_ns(), std::memory_order_release);
  release_io();
  // 5. record
  if (recorder_ != nullptr) {
    const std::uint64_t dropped = recorder_->dropped_records();
    if (dropped != dropped_seen_) {
      pending_loop_flags_ |= loop_log_overrun;
      dropped_seen_ = dropped;
    }
    recorder_->record(tick, static_cast<double>(tick) * config_.period_s, pending_loop_flags_,
                      samples_, sent_, flags_);
  }
  pending_loop_flags_ = 0;
  ticks_done_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

void HapticLoop::finish(std::uint64_t tick) {
  const auto reason = static_cast<StopReason>(reason_.load());
  std::uint16_t flag = safety_stopped;
  std::uint32_t loop_flag = loop_stopped;
  if (reason == StopReason::watchdog) {
    flag = safety_watchdog;
    loop_flag = loop_watchdog;
  } else if (reason == StopReason::device_fault || reason == StopReason::tick_error) {
    flag = safety_fault;
    loop_flag = loop_fault;
  }
  // zero force first, unless the watchdog has taken the devices and done it
  int expected = io_idle;
  const bool ours = io_state_.compare_exchange_strong(expected, io_tripped);
  for (std::size_t d = 0; d < devices_.size(); ++d) {
    sent_[d] = safety_[d].zero();
    flags_[d] = flag;
    if (ours) devices_[d]->write(sent_[d]);
  }
  if (recorder_ != nullptr)
    recorder_->record(tick, static_cast<double>(tick) * config_.period_s,
                      pending_loop_flags_ | loop_flag, samples_, sent_, flags_);
}

void HapticLoop::reset_run() {
  for (ForceSafety& s : safety_) s.reset();
  next_offline_tick_ = 0;
  reset_flags();
}

void HapticLoop::reset_flags() {
  io_state_.store(io_idle);
  reason_.store(0);
  stop_requested_.store(false);
  loop_done_.store(false);
  ticks_done_.store(0);
  watchdog_zero_ns_.store(0);
  pending_loop_flags_ = 0;
  dropped_seen_ = recorder_ != nullptr ? recorder_->dropped_records() : 0;
  fault_device_ = -1;
  fault_status_ = DeviceStatus::ok;
  tick_error_.clear();
  stats_ = LoopStats{};
}

void HapticLoop::loop_main(std::uint64_t max_ticks) {
  set_thread_realtime(realtime_, config_.realtime_priority, config_.priority);
  if (config_.print_warnings && !realtime_.warning.empty())
    std::fprintf(stderr, "graspsim: warning: haptic loop: %s\n", realtime_.warning.c_str());
  PeriodicClock clock(period_ns_);
  clock.start();
  last_command_ns_.store(monotonic_ns());
  std::uint64_t tick = 0;
  for (;;) {
    if (max_ticks != 0 && tick >= max_ticks) {
      stop_with(StopReason::requested, -1, DeviceStatus::ok);
      break;
    }
    if (clock.wait()) pending_loop_flags_ |= loop_missed_deadline;
    if (!step(tick)) break;
    clock.tick_done();
    ++tick;
  }
  finish(tick);
  stats_ = clock.stats();
  loop_done_.store(true, std::memory_order_release);
}

void HapticLoop::trip(StopReason reason) {
  // take the devices from the loop: wait out a transfer in progress, never interrupt one
  for (;;) {
    int expected = io_idle;
    if (io_state_.compare_exchange_weak(expected, io_tripped, std::memory_order_acq_rel)) break;
    if (expected == io_tripped) return;  // the loop has finished and zeroed them itself
    // sleep, not sched_yield: at a higher SCHED_FIFO priority than the loop, a yield would
    // never let the loop finish its transfer on a shared core
    const timespec pause{0, 20'000};
    nanosleep(&pause, nullptr);
  }
  for (Device* d : devices_) d->write(DeviceCommand{});
  watchdog_zero_ns_.store(monotonic_ns(), std::memory_order_release);
  stop_with(reason, -1, DeviceStatus::ok);
}

void HapticLoop::watchdog_main() {
  RealtimeSetup own;  // same permission as the loop's; the loop reports it
  set_thread_realtime(own, config_.realtime_priority, config_.priority + 1);
  const std::int64_t poll_ns = std::llround(config_.watchdog_poll_s * 1e9);
  // the timeout bounds when zero force is on the devices, so trip two polls early: one poll
  // of detection delay and one of margin for this thread's own wake-up latency
  const std::int64_t trip_after_ns = std::llround(config_.safety.watchdog_timeout_s * 1e9) - 2 * poll_ns;
  std::int64_t next = monotonic_ns();
  while (!loop_done_.load(std::memory_order_acquire)) {
    next += poll_ns;
    timespec ts{static_cast<time_t>(next / 1'000'000'000), static_cast<long>(next % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    if (loop_done_.load(std::memory_order_acquire)) break;
    const int sig = config_.handle_signals ? g_signal.load(std::memory_order_relaxed) : 0;
    if (sig != 0) {
      trip(sig == SIGINT ? StopReason::sigint : StopReason::sigterm);
      break;
    }
    const std::int64_t now = monotonic_ns();
    if (now - last_command_ns_.load(std::memory_order_acquire) > trip_after_ns) {
      trip(StopReason::watchdog);
      break;
    }
    if (now > next + poll_ns) next = now;  // we were descheduled: do not poll in a burst
  }
}

void HapticLoop::start(TickFunction tick, std::uint64_t max_ticks) {
  if (loop_thread_.joinable()) throw std::logic_error("haptic loop: already running");
  if (!tick) throw std::invalid_argument("haptic loop: no tick function");
  tick_ = std::move(tick);
  reset_run();
  realtime_ = RealtimeSetup{};
  realtime_mode_ = true;
  if (config_.lock_memory) lock_process_memory(realtime_);
  if (config_.handle_signals) {
    g_signal.store(0);
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &g_old_int);
    sigaction(SIGTERM, &sa, &g_old_term);
    signals_installed_ = true;
  }
  last_command_ns_.store(monotonic_ns());
  loop_thread_ = std::thread([this, max_ticks] { loop_main(max_ticks); });
  watchdog_thread_ = std::thread([this] { watchdog_main(); });
}

void HapticLoop::request_stop() { stop_requested_.store(true, std::memory_order_relaxed); }

LoopReport HapticLoop::wait() {
  if (realtime_mode_) {
    if (loop_thread_.joinable()) loop_thread_.join();
    if (watchdog_thread_.joinable()) watchdog_thread_.join();
    if (signals_installed_) {
      sigaction(SIGINT, &g_old_int, nullptr);
      sigaction(SIGTERM, &g_old_term, nullptr);
      signals_installed_ = false;
    }
  }
  LoopReport r;
  r.reason = static_cast<StopReason>(reason_.load());
  r.device = fault_device_;
  r.device_status = fault_status_;
  r.ticks = ticks_done();
  r.stats = stats_;
  r.realtime = realtime_;
  r.dropped_records = recorder_ != nullptr ? recorder_->dropped_records() : 0;
  const std::string zero = "zero force was sent to every device";
  switch (r.reason) {
    case StopReason::none:
    case StopReason::requested:
      r.message = "stopped after " + std::to_string(r.ticks) + " ticks; " + zero;
      break;
    case StopReason::watchdog: {
      const std::int64_t zero_ns = watchdog_zero_ns_.load();
      r.watchdog_zero_after_s = static_cast<double>(zero_ns - last_command_ns_.load()) * 1e-9;
      r.message = "watchdog: no fresh command within the " +
                  milliseconds(config_.safety.watchdog_timeout_s) + " bound (the tick stalled); " +
                  zero + " " + milliseconds(r.watchdog_zero_after_s) + " after the last command";
      break;
    }
    case StopReason::device_fault: {
      const Device& d = *devices_[static_cast<std::size_t>(r.device)];
      const std::string why = d.fault_message();
      r.message = "device '" + d.name() + "' reported " + std::string(haptics::to_string(r.device_status)) +
                  " after " + std::to_string(r.ticks) + " ticks; " + zero + "; " +
                  (why.empty() ? "check its connection (cable, power, USB) and open it again" : why);
      break;
    }
    case StopReason::tick_error:
      r.message = "the tick function threw (" + tick_error_ + "); " + zero;
      break;
    case StopReason::sigint:
    case StopReason::sigterm:
      r.message = std::string("interrupted by ") +
                  (r.reason == StopReason::sigint ? "SIGINT" : "SIGTERM") + "; " + zero;
      break;
  }
  if (recorder_ != nullptr) {
    if (r.dropped_records > 0)
      r.message += "; the session log dropped " + std::to_string(r.dropped_records) +
                   " records (the disk was too slow)";
    const std::string err = recorder_->write_error();
    if (!err.empty()) r.message += "; the session log could not be written (" + err + ")";
  }
  realtime_mode_ = false;
  return r;
}

LoopReport HapticLoop::run_for(double seconds, TickFunction tick) {
  // at least one tick: a count that rounds to 0 would mean "until stopped"
  const double ticks = std::isfinite(seconds) ? std::round(seconds / config_.period_s) : 0.0;
  if (!(ticks >= 1.0 && ticks < 1e15))
    throw std::invalid_argument("haptic loop: the duration " + std::to_string(seconds) +
                                " s is not at least one tick period (" + std::to_string(config_.period_s) + " s)");
  start(std::move(tick), static_cast<std::uint64_t>(ticks));
  return wait();
}

LoopReport HapticLoop::run_offline(std::uint64_t ticks, TickFunction tick) {
  if (loop_thread_.joinable()) throw std::logic_error("haptic loop: a real-time run is going on");
  reset_run();
  return offline(0, ticks, std::move(tick));
}

LoopReport HapticLoop::resume_offline(std::uint64_t ticks, TickFunction tick) {
  if (loop_thread_.joinable()) throw std::logic_error("haptic loop: a real-time run is going on");
  reset_flags();
  return offline(next_offline_tick_, ticks, std::move(tick));
}

LoopReport HapticLoop::offline(std::uint64_t first_tick, std::uint64_t ticks, TickFunction tick) {
  if (!tick) throw std::invalid_argument("haptic loop: no tick function");
  tick_ = std::move(tick);
  realtime_mode_ = false;
  std::uint64_t t = first_tick;
  for (; t < first_tick + ticks; ++t)
    if (!step(t)) break;
  if (t == first_tick + ticks) stop_with(StopReason::requested, -1, DeviceStatus::ok);
  finish(t);
  next_offline_tick_ = t;
  return wait();
}

namespace {
constexpr std::uint32_t kLoopState = 0x31504f4c;  // "LOP1"
}

void HapticLoop::save_state(std::vector<std::uint8_t>& out) const {
  if (loop_thread_.joinable()) throw std::logic_error("haptic loop: save_state while a real-time run is going on");
  StateWriter w(out, kLoopState);
  w.put(static_cast<std::uint32_t>(safety_.size()));
  w.put(next_offline_tick_);
  for (const ForceSafety& s : safety_) w.put(s.state());
}

bool HapticLoop::restore_state(std::span<const std::uint8_t> bytes) {
  if (loop_thread_.joinable()) return false;
  StateReader r(bytes, kLoopState);
  std::uint32_t devices = 0;
  std::uint64_t next = 0;
  r.get(devices);
  r.get(next);
  if (devices != safety_.size()) return false;
  std::vector<ForceSafetyState> states(devices);
  for (ForceSafetyState& s : states) r.get(s);
  if (!r.ok()) return false;
  for (std::size_t d = 0; d < safety_.size(); ++d) safety_[d].restore(states[d]);
  next_offline_tick_ = next;
  return true;
}

}  // namespace graspsim::haptics
