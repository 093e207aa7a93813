#pragma once
// An emulated Novint Falcon at the USB level (docs/references.md section 5): the FTDI control
// requests, the bootloader handshake and byte-for-byte firmware echo, homing, and lock-step
// 16-byte replies behind 2 modem-status bytes. Used in-process behind UsbTransport (layer 2
// tests) and behind umockdev's usbfs ioctls (layer 3). Thread-safe: umockdev calls it from its
// own thread.
#include <array>
#include <cstdint>
#include <limits>
#include <mutex>
#include <vector>

#include "haptics/hw/falcon_codec.hpp"
#include "haptics/hw/transport.hpp"

namespace graspsim::haptics::hw::test {

struct FalconScriptEntry {
  std::array<std::int16_t, 3> encoders{0, 0, 0};
  std::uint8_t buttons = 0;  // bits 0-3
};

struct FalconEmulatorConfig {
  std::vector<std::uint8_t> firmware;  // what the bootloader expects to receive
  bool firmware_resident = false;      // true: streams packets from the start
  int ignored_handshakes = 3;          // handshake queries dropped before the bootloader answers
  bool boot_reply_leading_zero = false;  // answer 00 0A 44 2C 0D, as some units do (libnifalcon allows it)
  int homing_packets = 25;             // homing-mode commands before all three axes report homed
  std::vector<FalconScriptEntry> script;  // reply k (after homing) carries script[k % size]
  std::uint64_t vanish_after_commands = std::numeric_limits<std::uint64_t>::max();
};

// A Falcon whose firmware is already loaded, replaying script, vanishing after that many commands.
inline FalconEmulatorConfig resident_falcon(std::vector<FalconScriptEntry> script = {},
                                            std::uint64_t vanish_after_commands = std::numeric_limits<std::uint64_t>::max()) {
  FalconEmulatorConfig cfg;
  cfg.firmware_resident = true;
  cfg.script = std::move(script);
  cfg.vanish_after_commands = vanish_after_commands;
  return cfg;
}

class FalconEmulator {
 public:
  explicit FalconEmulator(FalconEmulatorConfig config);

  IoStatus control(std::uint8_t request, std::uint16_t value, std::uint16_t index);
  IoResult bulk_out(const std::uint8_t* data, std::size_t size);
  // One IN transfer: 2 status bytes and up to 62 payload bytes per 64-byte packet.
  IoResult bulk_in(std::uint8_t* data, std::size_t capacity);
  void vanish();

  bool running() const;
  bool homed() const;
  bool gone() const;
  std::size_t firmware_bytes_received() const;
  std::uint64_t commands_received() const;  // runtime packets accepted
  FalconPacket last_attempted_command() const;  // the newest packet the host tried to send, even to a vanished device
  FalconPacket last_accepted_command() const;
  // Script index of the newest reply the host has fully read; -1 before the first one.
  std::int64_t last_delivered_script_index() const;

 private:
  enum class Mode { boot_wait, boot_handshake, boot_echo, running, dead };
  void on_command(const FalconPacket& p);
  void enqueue(const std::uint8_t* bytes, std::size_t n, std::int64_t script_index);

  mutable std::mutex mutex_;
  FalconEmulatorConfig config_;
  Mode mode_;
  bool gone_ = false;
  bool dtr_high_ = false;
  std::uint16_t baud_ = 0;
  int handshakes_ = 0;
  std::vector<std::uint8_t> boot_in_;  // handshake bytes seen so far
  bool start_byte_seen_ = false;
  std::size_t firmware_received_ = 0;
  bool firmware_matches_ = true;
  int homing_seen_ = 0;
  bool homed_ = false;
  std::uint64_t commands_ = 0;
  std::uint64_t replies_ = 0;
  FalconStreamParser host_stream_;
  FalconPacket last_attempted_{}, last_accepted_{};
  // outgoing bytes (device to host) and the replies they end
  std::vector<std::uint8_t> out_;
  struct ReplyMark { std::uint64_t end; std::int64_t script_index; };
  std::vector<ReplyMark> marks_;
  std::uint64_t out_total_ = 0, delivered_total_ = 0;
  std::int64_t last_delivered_ = -1;
};

// The emulator behind the UsbTransport interface, in-process.
class FalconEmulatorTransport final : public UsbTransport {
 public:
  explicit FalconEmulatorTransport(FalconEmulator& emulator) : emulator_(emulator) {}
  IoResult bulk_write(const std::uint8_t* data, std::size_t size, unsigned) override {
    return emulator_.bulk_out(data, size);
  }
  IoResult bulk_read(std::uint8_t* data, std::size_t capacity, unsigned) override {
    return emulator_.bulk_in(data, capacity);
  }
  IoStatus ftdi_control(std::uint8_t request, std::uint16_t value, std::uint16_t index) override {
    return emulator_.control(request, value, index);
  }

 private:
  FalconEmulator& emulator_;
};

// Deterministic dummy firmware: the real file is Novint's and is never in the repository.
std::vector<std::uint8_t> dummy_falcon_firmware(std::size_t size, std::uint32_t seed = 1);

}  // namespace graspsim::haptics::hw::test
