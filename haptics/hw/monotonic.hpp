#pragma once
// The monotonic clock the hardware backends stamp samples with.
#include <time.h>

namespace graspsim::haptics::hw {

inline double monotonic_now_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace graspsim::haptics::hw
