#pragma once
// HidTransport over hidapi (hidraw backend) for the SpaceMouse (docs/references.md section 6).
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "haptics/hw/transport.hpp"

namespace graspsim::haptics::hw {

struct HidDeviceInfo {
  std::string path;  ///< /dev/hidrawN
  std::uint16_t vendor_id = 0, product_id = 0;
  std::string model;  ///< from the model table, or "3Dconnexion device 256f:xxxx"
  bool generic = false;  ///< a 3Dconnexion id not in the table, read with the generic layout
};

/// Every connected SpaceMouse of the model table or of 3Dconnexion's vendor id, one entry per device (its multi-axis
/// interface), sorted by path so that spacemouse:N is stable while the nodes stay. Throws
/// DeviceError when hidapi cannot start.
std::vector<HidDeviceInfo> list_spacemice();

/// The one-line error of a hidraw node that would not open: what failed (errno of open(2) on the
/// node, or, when the node opens, hidapi's own words) and the fix for that error. spacenavd is
/// never the cause: it grabs the input event node, not hidraw.
std::string describe_hid_open_failure(std::string_view device_name, const std::string& path, int open_errno,
                                      std::string_view hidapi_said);

/// Opens a hidraw path of a device with these USB ids; throws DeviceError naming what failed
/// and the fix (describe_hid_open_failure).
std::unique_ptr<HidTransport> open_hid_path(const std::string& path, std::string_view device_name,
                                            std::uint16_t vendor_id, std::uint16_t product_id);

}  // namespace graspsim::haptics::hw
