#pragma once
// The Novint Falcon's runtime packet codec and the IN-stream parser (docs/references.md section 5;
// protocol as documented by libnifalcon, BSD-3). Pure, allocation-free.
//
// A packet is 16 bytes each way: '<', three int16 values as 4 nibbles each (least significant
// first, each nibble + 0x41), one flags byte (+0x41), 'A', '>'.
#include <array>
#include <cstddef>
#include <cstdint>

namespace graspsim::haptics::hw {

inline constexpr std::size_t kFalconPacketBytes = 16;
inline constexpr std::size_t kFtdiPacketBytes = 64;  ///< one full-speed USB bulk packet
inline constexpr std::size_t kFtdiStatusBytes = 2;   ///< modem status at the start of each

/// Host -> device flags.
inline constexpr std::uint8_t kFalconFlagHoming = 0x1;
inline constexpr std::uint8_t kFalconFlagLedGreen = 0x2;
inline constexpr std::uint8_t kFalconFlagLedBlue = 0x4;
inline constexpr std::uint8_t kFalconFlagLedRed = 0x8;
/// Device -> host flags: bits 0-3 grip buttons, bits 4-6 homed flags of axes 1-3.
inline constexpr std::uint8_t kFalconButtonsMask = 0x0f;
inline constexpr std::uint8_t kFalconHomedMask = 0x70;

/// One decoded packet: motor commands (host to device) or encoder counts (device to host).
struct FalconPacket {
  std::array<std::int16_t, 3> values{0, 0, 0};
  std::uint8_t flags = 0;  ///< 0..0x7f
  bool operator==(const FalconPacket&) const = default;
};

using FalconWire = std::array<std::uint8_t, kFalconPacketBytes>;

FalconWire encode_falcon_packet(const FalconPacket& packet);
/// False when the bytes are not a well-formed packet (framing, nibble range or flags range).
bool decode_falcon_packet(const std::uint8_t* bytes16, FalconPacket& out);

/// Reassembles packets from raw FTDI IN transfers: strips the 2 modem-status bytes at the start
/// of every 64-byte USB packet, buffers partial packets across transfers, yields several packets
/// from one transfer, and resynchronises on garbage (counted in dropped_bytes()).
class FalconStreamParser {
 public:
  /// Feeds one raw IN transfer (as libusb returned it, status bytes included).
  void feed_usb(const std::uint8_t* data, std::size_t size);
  /// Feeds payload bytes that carry no status bytes.
  void feed_payload(const std::uint8_t* data, std::size_t size);
  /// Pops the oldest complete packet; false when none is buffered.
  bool next(FalconPacket& out);
  void clear();

  std::size_t buffered() const { return size_; }
  std::uint64_t dropped_bytes() const { return dropped_; }
  std::uint64_t packets() const { return packets_; }

 private:
  static constexpr std::size_t kCapacity = 1024;
  std::array<std::uint8_t, kCapacity> buf_{};
  std::size_t head_ = 0;  ///< first unread byte
  std::size_t size_ = 0;  ///< bytes from head_
  std::uint64_t dropped_ = 0;
  std::uint64_t packets_ = 0;
};

}  // namespace graspsim::haptics::hw
