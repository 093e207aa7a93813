// The loop clock: absolute deadlines, real-time set-up and jitter statistics.
#include "haptics/clock.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

namespace graspsim::haptics {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

double LoopStats::latency_quantile_s(double q) const {
  std::uint64_t total = 0;
  for (std::uint64_t c : latency_histogram) total += c;
  if (total == 0) return 0.0;
  const auto want = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(total)));
  std::uint64_t seen = 0;
  for (int i = 0; i < histogram_bins; ++i) {
    seen += latency_histogram[i];
    if (seen >= std::max<std::uint64_t>(want, 1))
      return i + 1 < histogram_bins ? (i + 1) * histogram_bin_s : worst_latency_s;
  }
  return worst_latency_s;
}

void lock_process_memory(RealtimeSetup& setup) {
  if (kSanitized) {
    setup.warning += "memory not locked: sanitizer build. ";
    return;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    setup.memory_locked = true;
    return;
  }
  setup.warning += std::string("memory not locked (mlockall: ") + std::strerror(errno) +
                   "): page faults may delay ticks; raise `ulimit -l` or grant CAP_IPC_LOCK. ";
}

void set_thread_realtime(RealtimeSetup& setup, bool want, int priority) {
  if (!want) return;
  sched_param param{};
  param.sched_priority = std::clamp(priority, sched_get_priority_min(SCHED_FIFO),
                                    sched_get_priority_max(SCHED_FIFO));
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (err == 0) {
    setup.realtime_priority = true;
    return;
  }
  setup.warning += std::string("no real-time priority (SCHED_FIFO: ") + std::strerror(err) +
                   "): expect missed deadlines under load; grant CAP_SYS_NICE or an rtprio "
                   "limit in /etc/security/limits.conf. ";
}

void PeriodicClock::start() {
  first_ns_ = monotonic_ns();
  deadline_ns_ = first_ns_;
  first_ = true;
  stats_ = LoopStats{};
}

bool PeriodicClock::wait() {
  bool skipped = false;
  if (!first_) {
    deadline_ns_ += period_ns_;
    const std::int64_t now = monotonic_ns();
    if (now > deadline_ns_ + period_ns_) {
      // the tick overran one or more whole periods: skip to the next deadline ahead
      const std::int64_t behind = (now - deadline_ns_) / period_ns_;
      stats_.missed_deadlines += static_cast<std::uint64_t>(behind);
      deadline_ns_ += behind * period_ns_;
      skipped = true;
    }
  }
  first_ = false;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns_ / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(deadline_ns_ % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  woke_ns_ = monotonic_ns();
  const double latency_s = static_cast<double>(woke_ns_ - deadline_ns_) * 1e-9;
  const int bin = std::min(LoopStats::histogram_bins - 1,
                           static_cast<int>(latency_s / LoopStats::histogram_bin_s));
  ++stats_.latency_histogram[std::max(bin, 0)];
  stats_.worst_latency_s = std::max(stats_.worst_latency_s, latency_s);
  ++stats_.ticks;
  stats_.elapsed_s = static_cast<double>(woke_ns_ - first_ns_) * 1e-9;
  return skipped;
}

void PeriodicClock::tick_done() {
  stats_.worst_tick_s =
      std::max(stats_.worst_tick_s, static_cast<double>(monotonic_ns() - woke_ns_) * 1e-9);
}

}  // namespace graspsim::haptics
