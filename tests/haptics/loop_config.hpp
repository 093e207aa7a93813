#pragma once
// The loop settings of tests: no mlockall, no warnings, and a watchdog loose enough that a
// scheduling hiccup of these shared virtual machines does not stop a test about something
// else (the watchdog test sets the 5 ms default back).
#include "haptics/loop.hpp"

namespace graspsim::haptics::test {

inline LoopConfig quiet_loop_config() {
  LoopConfig c;
  c.lock_memory = false;
  c.print_warnings = false;
  c.safety.watchdog_timeout_s = 0.2;
  return c;
}

}  // namespace graspsim::haptics::test
