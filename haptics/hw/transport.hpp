#pragma once
// Byte transports under the hardware backends (docs/references.md section 7, layer 1): the device
// logic talks to these interfaces only, so the same code runs on libusb/hidapi, on umockdev and
// on an in-process emulator.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace graspsim::haptics::hw {

/// Outcome of one transfer.
enum class IoStatus : std::uint8_t {
  ok = 0,
  timeout,    ///< nothing (or not everything) moved within the timeout
  no_device,  ///< the device vanished (LIBUSB_ERROR_NO_DEVICE, ENODEV)
  error       // any other failure
};
std::string_view to_string(IoStatus s);

struct IoResult {
  IoStatus status = IoStatus::ok;
  std::size_t bytes = 0;  ///< bytes actually transferred
};

/// A USB device behind an FTDI FT232R: bulk OUT, bulk IN (each 64-byte USB packet of an IN
/// transfer starts with 2 modem-status bytes) and FTDI vendor control requests.
class UsbTransport {
 public:
  virtual ~UsbTransport() = default;
  virtual IoResult bulk_write(const std::uint8_t* data, std::size_t size, unsigned timeout_ms) = 0;
  virtual IoResult bulk_read(std::uint8_t* data, std::size_t capacity, unsigned timeout_ms) = 0;
  /// bmRequestType 0x40 (vendor, host to device), no data stage.
  virtual IoStatus ftdi_control(std::uint8_t request, std::uint16_t value, std::uint16_t index) = 0;
};

/// A HID device: input reports as the hidraw node delivers them (report id first).
class HidTransport {
 public:
  virtual ~HidTransport() = default;
  /// Reads one input report; timeout (bytes = 0) when none arrived within timeout_ms
  /// (0 = do not wait, -1 = wait without a limit).
  virtual IoResult read_report(std::uint8_t* data, std::size_t capacity, int timeout_ms) = 0;
  /// The USB ids of the device, 0 when unknown (then the caller assumes the generic layout).
  virtual std::uint16_t vendor_id() const { return 0; }
  virtual std::uint16_t product_id() const { return 0; }
};

}  // namespace graspsim::haptics::hw
