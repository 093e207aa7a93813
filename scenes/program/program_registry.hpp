#pragma once
// The device backends of the graspsim program: the built-in ones (scripted, operator, replay) and,
// when the build has them, the hardware ones (Falcon, SpaceMouse). The program registers the
// hardware, not the haptics core (docs/architecture.md: devices never reach into the rest).
#include "haptics/registry.hpp"

namespace graspsim::scenes {

/// Every backend this build of the program can open.
haptics::Registry program_registry();

}  // namespace graspsim::scenes
