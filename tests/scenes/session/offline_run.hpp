#pragma once
// The options of an offline run in the session tests: the default device registry and the data
// folder the build names (GRASPSIM_DATA_DIR).
#include "haptics/registry.hpp"
#include "scenes/session/run.hpp"

namespace graspsim::scenes::test_support {

inline RunOptions offline() {
  static const haptics::Registry registry = haptics::default_registry();
  RunOptions o;
  o.compile.data_dir = GRASPSIM_DATA_DIR;
  o.registry = &registry;
  return o;
}

}  // namespace graspsim::scenes::test_support
