#pragma once
// Falcon start-up over the FTDI bridge: the firmware-load handshake and the switch to normal
// (1.5 Mbaud, 1 ms latency) streaming mode (docs/references.md section 5, after libnifalcon's
// FalconCommLibUSB::setFirmwareMode / setNormalMode and FalconFirmware loading). These run in
// open(), never in the tick: they block and throw DeviceError.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "haptics/hw/transport.hpp"

namespace graspsim::haptics::hw {

// FTDI SIO vendor requests (bmRequestType 0x40) and the values the Falcon needs.
namespace ftdi {
inline constexpr std::uint8_t kReset = 0, kModemCtrl = 1, kFlowCtrl = 2, kBaudRate = 3, kData = 4,
                              kLatencyTimer = 9;
inline constexpr std::uint16_t kPurgeRx = 1, kPurgeTx = 2;
inline constexpr std::uint16_t kRtsLow = 0x0200, kDtrLow = 0x0100, kDtrHigh = 0x0101;
inline constexpr std::uint16_t kBaud9600 = 0x4138, kBaudFirmware = 0x15, kBaudNormal = 2;
inline constexpr std::uint16_t k8N1 = 0x0008;
inline constexpr std::uint16_t kPortIndex = 1;  ///< wIndex of port A, as libftdi sends it
}  // namespace ftdi

/// Bytes of the bootloader handshake: the host sends kFalconBootQuery and the DSP answers
/// kFalconBootReply; then 0x41 is echoed, then the firmware, chunk by chunk.
inline constexpr std::uint8_t kFalconBootQuery[3] = {0x0a, 0x43, 0x0d};
inline constexpr std::uint8_t kFalconBootReply[4] = {0x0a, 0x44, 0x2c, 0x0d};
inline constexpr std::uint8_t kFalconFirmwareStart = 0x41;
inline constexpr std::size_t kFalconFirmwareChunk = 62;
inline constexpr int kFalconBootTries = 100;

/// Largest firmware file read: 1 MiB (Novint's is about 9 KiB).
inline constexpr std::size_t kFalconFirmwareMaxBytes = std::size_t{1} << 20;

/// Reads a firmware file (a regular file within kFalconFirmwareMaxBytes); throws DeviceError naming the file and the fix when it cannot.
std::vector<std::uint8_t> read_falcon_firmware_file(const std::string& path, std::string_view device);

/// Sets 1 ms latency, baud divisor 2 and purges both buffers.
void falcon_set_normal_mode(UsbTransport& t, std::string_view device);

/// True when the Falcon answers a zero command with a valid packet within timeout_ms, i.e. the
/// firmware is resident (then loading is skipped). Leaves no reply pending.
bool falcon_firmware_resident(UsbTransport& t, unsigned timeout_ms);

/// The whole bootloader sequence; throws DeviceError on any failure (no handshake after 100
/// tries, an echo that differs, a vanished device).
void falcon_load_firmware(UsbTransport& t, const std::vector<std::uint8_t>& firmware, std::string_view device);

}  // namespace graspsim::haptics::hw
