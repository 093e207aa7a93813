#include "scenes/program/program_registry.hpp"

#ifdef GRASPSIM_HAVE_HW
#include "haptics/hw/register.hpp"
#include "scenes/program/glove_backend.hpp"
#endif

namespace graspsim::scenes {

haptics::Registry program_registry() {
  haptics::Registry registry = haptics::default_registry();
#ifdef GRASPSIM_HAVE_HW
  haptics::hw::register_backends(registry);
  haptics::hw::register_glove(registry);
#endif
  return registry;
}

}  // namespace graspsim::scenes
