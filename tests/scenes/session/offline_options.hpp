#pragma once
// The options of an offline run in the scenes tests: the project's data and the built-in device
// backends.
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

}  // namespace graspsim::scenes::test
