#pragma once
// UsbTransport over libusb-1.0 for the Falcon's FTDI bridge (docs/references.md section 5): bulk
// OUT 0x02, bulk IN 0x81, interface 0, kernel driver auto-detached. Transfers are allocated
// once when the device is opened and resubmitted per call, so the tick allocates no transfer.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "haptics/hw/transport.hpp"

namespace graspsim::haptics::hw {

inline constexpr std::uint16_t kFalconVendorId = 0x0403;
inline constexpr std::uint16_t kFalconProductId = 0xcb48;

/// Where a Falcon sits on the USB tree. The list is sorted by bus, then port path, so the
/// index (falcon:N) is stable as long as the devices stay in the same ports.
struct UsbLocation {
  int bus = 0;
  std::vector<int> ports;
  int address = 0;
  std::string describe() const;  ///< "bus 1 port 2.3 (address 7)"
};

/// Every connected Falcon (0403:cb48), sorted. Throws DeviceError when libusb cannot start.
std::vector<UsbLocation> list_falcon_usb();

/// Why libusb refused to open or claim a device, as a user can act on it.
enum class UsbFailure : std::uint8_t {
  busy,       ///< LIBUSB_ERROR_BUSY: another program (or a kernel driver) holds the interface
  access,     ///< LIBUSB_ERROR_ACCESS: no permission on /dev/bus/usb/BBB/DDD
  not_found,  ///< LIBUSB_ERROR_NO_DEVICE or NOT_FOUND: unplugged, reset, or no such interface
  other       // anything else: libusb's own words are all there is
};
UsbFailure usb_failure_of(int libusb_error);

/// The one-line error of a failed libusb_open ("open") or libusb_claim_interface ("claim"):
/// "<who>: cannot claim the Falcon at <where> (LIBUSB_ERROR_BUSY: Resource busy): <what to do>",
/// libusb's name and words for the error, then the fix for that error.
std::string describe_falcon_usb_failure(std::string_view who, std::string_view step, std::string_view where,
                                        int libusb_error);

/// Opens the index-th Falcon of list_falcon_usb(); throws DeviceError naming what libusb said
/// and the fix for it (describe_falcon_usb_failure), or that there is no such device.
std::unique_ptr<UsbTransport> open_falcon_usb(std::size_t index, std::string_view device_name);

}  // namespace graspsim::haptics::hw
