// Names of the device statuses, for messages and the session log's CSV export.
#include "haptics/device.hpp"

namespace graspsim::haptics {

std::string_view to_string(DeviceStatus s) {
  switch (s) {
    case DeviceStatus::ok: return "ok";
    case DeviceStatus::not_open: return "not_open";
    case DeviceStatus::not_homed: return "not_homed";
    case DeviceStatus::disconnected: return "disconnected";
    case DeviceStatus::io_error: return "io_error";
    case DeviceStatus::protocol_error: return "protocol_error";
  }
  return "unknown";
}

}  // namespace graspsim::haptics
