// Falcon firmware loading and mode switching (docs/references.md section 5; sequence as in
// libnifalcon, BSD-3, FalconCommLibUSB.cpp and FalconFirmwareNovintSDK.cpp).
#include "haptics/hw/falcon_firmware.hpp"

#include <array>
#include <chrono>
#include <cstring>

#include "haptics/device.hpp"
#include "haptics/file_io.hpp"
#include "haptics/hw/falcon_codec.hpp"

namespace graspsim::haptics::hw {
namespace {

[[noreturn]] void fail(std::string_view device, const std::string& what) {
  throw DeviceError(std::string(device) + ": " + what);
}

void control(UsbTransport& t, std::uint8_t req, std::uint16_t value, std::uint16_t index, std::string_view device) {
  const IoStatus s = t.ftdi_control(req, value, index);
  if (s == IoStatus::ok) return;
  fail(device, "FTDI control request " + std::to_string(req) + " (value " + std::to_string(value) +
                   ") failed: " + std::string(to_string(s)) +
                   (s == IoStatus::no_device ? "; the Falcon was unplugged, plug it back in" : "; replug the Falcon"));
}

void purge(UsbTransport& t, std::string_view device) {
  control(t, ftdi::kReset, ftdi::kPurgeRx, ftdi::kPortIndex, device);
  control(t, ftdi::kReset, ftdi::kPurgeTx, ftdi::kPortIndex, device);
}

// Reads payload bytes (status bytes stripped) into out until complete(out, got) or n of them,
// within timeout_ms; bytes of the same packet beyond that are dropped.
template <class Complete>
IoStatus read_payload_until(UsbTransport& t, std::uint8_t* out, std::size_t n, unsigned timeout_ms, Complete complete) {
  using clock = std::chrono::steady_clock;
  const auto deadline = clock::now() + std::chrono::milliseconds(timeout_ms);
  std::array<std::uint8_t, kFtdiPacketBytes> buf{};
  std::size_t got = 0;
  while (got < n && !complete(out, got)) {
    const IoResult r = t.bulk_read(buf.data(), buf.size(), 2);
    if (r.status == IoStatus::no_device || r.status == IoStatus::error) return r.status;
    for (std::size_t off = 0; off < r.bytes; off += kFtdiPacketBytes) {
      const std::size_t chunk = std::min(kFtdiPacketBytes, r.bytes - off);
      for (std::size_t i = kFtdiStatusBytes; i < chunk && got < n && !complete(out, got); ++i) out[got++] = buf[off + i];
    }
    if (got < n && !complete(out, got) && clock::now() > deadline) return IoStatus::timeout;
  }
  return IoStatus::ok;
}

// Reads exactly n payload bytes within timeout_ms.
IoStatus read_payload(UsbTransport& t, std::uint8_t* out, std::size_t n, unsigned timeout_ms) {
  return read_payload_until(t, out, n, timeout_ms, [](const std::uint8_t*, std::size_t) { return false; });
}

IoStatus write_all(UsbTransport& t, const std::uint8_t* data, std::size_t n) {
  const IoResult r = t.bulk_write(data, n, 100);
  if (r.status != IoStatus::ok) return r.status;
  return r.bytes == n ? IoStatus::ok : IoStatus::timeout;
}

}  // namespace

std::vector<std::uint8_t> read_falcon_firmware_file(const std::string& path, std::string_view device) {
  std::string text;
  try {
    text = read_regular_file(path, kFalconFirmwareMaxBytes, "firmware file");
  } catch (const std::invalid_argument& e) {
    fail(device, "cannot open the " + std::string(e.what()) +
                     ": the Falcon's firmware is Novint's and not shipped with graspsim; pass the path of "
                     "the file from Novint's SDK or libnifalcon's firmware folder");
  }
  if (text.empty()) fail(device, "the firmware file '" + path + "' is empty: pass Novint's firmware file");
  return std::vector<std::uint8_t>(text.begin(), text.end());
}

void falcon_set_normal_mode(UsbTransport& t, std::string_view device) {
  control(t, ftdi::kLatencyTimer, 1, ftdi::kPortIndex, device);
  control(t, ftdi::kBaudRate, ftdi::kBaudNormal, 0, device);
  purge(t, device);
}

bool falcon_firmware_resident(UsbTransport& t, unsigned timeout_ms) {
  const FalconWire zero = encode_falcon_packet(FalconPacket{});
  if (write_all(t, zero.data(), zero.size()) != IoStatus::ok) return false;
  FalconStreamParser parser;
  using clock = std::chrono::steady_clock;
  const auto deadline = clock::now() + std::chrono::milliseconds(timeout_ms);
  std::array<std::uint8_t, kFtdiPacketBytes> buf{};
  FalconPacket p;
  while (clock::now() <= deadline) {
    const IoResult r = t.bulk_read(buf.data(), buf.size(), 2);
    if (r.status == IoStatus::no_device || r.status == IoStatus::error) return false;
    parser.feed_usb(buf.data(), r.bytes);
    if (parser.next(p)) return true;
  }
  return false;
}

void falcon_load_firmware(UsbTransport& t, const std::vector<std::uint8_t>& firmware, std::string_view device) {
  // bootloader mode: 9600 8N1, no flow control, then pulse DTR to reset the DSP
  purge(t, device);
  control(t, ftdi::kLatencyTimer, 16, ftdi::kPortIndex, device);
  control(t, ftdi::kBaudRate, ftdi::kBaud9600, 0, device);
  control(t, ftdi::kData, ftdi::k8N1, ftdi::kPortIndex, device);
  control(t, ftdi::kFlowCtrl, 0, ftdi::kPortIndex, device);
  control(t, ftdi::kModemCtrl, ftdi::kRtsLow, ftdi::kPortIndex, device);
  control(t, ftdi::kModemCtrl, ftdi::kDtrLow, ftdi::kPortIndex, device);
  control(t, ftdi::kModemCtrl, ftdi::kDtrHigh, ftdi::kPortIndex, device);

  // handshake: up to 100 tries of 0A 43 0D -> 0A 44 2C 0D, which some units send after a zero
  // byte (00 0A 44 2C 0D; libnifalcon accepts both)
  bool answered = false;
  std::array<std::uint8_t, 5> reply{};
  for (int i = 0; i < kFalconBootTries && !answered; ++i) {
    const IoStatus ws = write_all(t, kFalconBootQuery, sizeof kFalconBootQuery);
    if (ws == IoStatus::no_device) fail(device, "unplugged during the firmware handshake; plug it back in");
    if (ws != IoStatus::ok) continue;
    // four bytes, or five when the first is the zero
    const IoStatus rs = read_payload_until(t, reply.data(), reply.size(), 20,
                                           [](const std::uint8_t* r, std::size_t got) { return got == 4 && r[0] != 0; });
    if (rs == IoStatus::no_device) fail(device, "unplugged during the firmware handshake; plug it back in");
    const std::uint8_t* got = reply[0] == 0x00 ? reply.data() + 1 : reply.data();
    answered = rs == IoStatus::ok && std::memcmp(got, kFalconBootReply, sizeof kFalconBootReply) == 0;
  }
  if (!answered)
    fail(device, "the bootloader did not answer the handshake after " + std::to_string(kFalconBootTries) +
                     " tries: power-cycle the Falcon (unplug USB and power) and retry");

  control(t, ftdi::kModemCtrl, ftdi::kDtrLow, ftdi::kPortIndex, device);
  control(t, ftdi::kBaudRate, ftdi::kBaudFirmware, 0, device);

  std::uint8_t echo = 0;
  if (write_all(t, &kFalconFirmwareStart, 1) != IoStatus::ok || read_payload(t, &echo, 1, 100) != IoStatus::ok ||
      echo != kFalconFirmwareStart)
    fail(device, "the bootloader did not echo the start byte: power-cycle the Falcon and retry");

  // the firmware, in chunks of at most 62 bytes, each echoed byte for byte
  std::array<std::uint8_t, kFalconFirmwareChunk> back{};
  for (std::size_t off = 0; off < firmware.size(); off += kFalconFirmwareChunk) {
    const std::size_t n = std::min(kFalconFirmwareChunk, firmware.size() - off);
    const IoStatus ws = write_all(t, firmware.data() + off, n);
    const IoStatus rs = ws == IoStatus::ok ? read_payload(t, back.data(), n, 200) : ws;
    if (rs == IoStatus::no_device) fail(device, "unplugged while loading the firmware; plug it back in");
    if (rs != IoStatus::ok)
      fail(device, "firmware load stalled at byte " + std::to_string(off) + " (" + std::string(to_string(rs)) +
                       "): power-cycle the Falcon and retry");
    if (std::memcmp(back.data(), firmware.data() + off, n) != 0)
      fail(device, "firmware echo differs at byte " + std::to_string(off) +
                       ": the USB link is unreliable; use another cable or port and retry");
  }
  falcon_set_normal_mode(t, device);
}

}  // namespace graspsim::haptics::hw
