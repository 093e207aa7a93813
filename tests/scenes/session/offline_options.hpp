#pragma once
// The options of an offline run in the scenes tests: the project's data and the built-in device
// backends.
#include <gtest/gtest.h>

#include "haptics/loop.hpp"
#include "haptics/registry.hpp"
#include "scenes/session/run.hpp"

namespace graspsim::scenes::test {

inline RunOptions offline() {
  static const haptics::Registry registry = haptics::default_registry();
  RunOptions o;
  o.compile.data_dir = GRASPSIM_DATA_DIR;
  o.registry = &registry;
  return o;
}

/// Drives the model's own devices through tick() on the haptic loop offline for the whole run,
/// the rows into `recording`; `around(tick, before)` is called before (true) and after (false)
/// each tick, inside the loop (to count allocations there).
template <class Around>
void drive_offline(const SessionModel& model, SessionState& state, Recording& recording, SnapshotBuffer& snapshots, Around around) {
  auto devices = make_devices(model, offline());
  std::vector<haptics::Device*> raw;
  for (auto& d : devices) {
    d->open();
    raw.push_back(d.get());
  }
  haptics::LoopConfig config;
  config.realtime_priority = config.lock_memory = config.handle_signals = false;
  haptics::HapticLoop loop(raw, config);
  loop.run_offline(model.ticks, [&](const haptics::TickInput& in, std::span<haptics::DeviceCommand> out) {
    around(in.tick, true);
    EXPECT_EQ(tick(model, state, in.samples, out, recording, snapshots), SessionStatus::ok) << "tick " << in.tick;
    around(in.tick, false);
  });
}

}  // namespace graspsim::scenes::test
