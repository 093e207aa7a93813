#include "haptics/hw/transport.hpp"

namespace graspsim::haptics::hw {

std::string_view to_string(IoStatus s) {
  switch (s) {
    case IoStatus::ok: return "ok";
    case IoStatus::timeout: return "timeout";
    case IoStatus::no_device: return "no device";
    case IoStatus::error: return "error";
  }
  return "unknown";
}

}  // namespace graspsim::haptics::hw
