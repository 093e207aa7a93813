// Falcon packet codec and stream parser (docs/references.md section 5, after libnifalcon's
// FalconFirmwareNovintSDK packet layout).
#include "haptics/hw/falcon_codec.hpp"

#include <cstring>

namespace graspsim::haptics::hw {
namespace {
constexpr std::uint8_t kNibbleBase = 0x41;
}  // namespace

FalconWire encode_falcon_packet(const FalconPacket& p) {
  FalconWire w{};
  w[0] = '<';
  for (int axis = 0; axis < 3; ++axis) {
    const auto v = static_cast<std::uint16_t>(p.values[axis]);
    for (int n = 0; n < 4; ++n)
      w[1 + axis * 4 + n] = static_cast<std::uint8_t>(((v >> (4 * n)) & 0xf) + kNibbleBase);
  }
  w[13] = static_cast<std::uint8_t>((p.flags & 0x7f) + kNibbleBase);
  w[14] = 'A';
  w[15] = '>';
  return w;
}

bool decode_falcon_packet(const std::uint8_t* b, FalconPacket& out) {
  if (b[0] != '<' || b[14] != 'A' || b[15] != '>') return false;
  FalconPacket p;
  for (int axis = 0; axis < 3; ++axis) {
    std::uint16_t v = 0;
    for (int n = 0; n < 4; ++n) {
      const std::uint8_t c = b[1 + axis * 4 + n];
      if (c < kNibbleBase || c > kNibbleBase + 0xf) return false;
      v = static_cast<std::uint16_t>(v | ((c - kNibbleBase) << (4 * n)));
    }
    p.values[axis] = static_cast<std::int16_t>(v);
  }
  if (b[13] < kNibbleBase || b[13] > kNibbleBase + 0x7f) return false;
  p.flags = static_cast<std::uint8_t>(b[13] - kNibbleBase);
  out = p;
  return true;
}

void FalconStreamParser::feed_usb(const std::uint8_t* data, std::size_t size) {
  // every 64-byte USB packet of the transfer starts with the FTDI modem status
  for (std::size_t off = 0; off < size; off += kFtdiPacketBytes) {
    const std::size_t chunk = std::min(kFtdiPacketBytes, size - off);
    if (chunk > kFtdiStatusBytes) feed_payload(data + off + kFtdiStatusBytes, chunk - kFtdiStatusBytes);
  }
}

void FalconStreamParser::feed_payload(const std::uint8_t* data, std::size_t size) {
  if (size >= kCapacity) {  // keep only the newest bytes
    dropped_ += size_ + (size - kCapacity);
    data += size - kCapacity;
    size = kCapacity;
    head_ = size_ = 0;
  }
  if (head_ + size_ + size > kCapacity) {
    if (size_ + size > kCapacity) {  // overrun: drop the oldest bytes
      const std::size_t drop = size_ + size - kCapacity;
      head_ += drop;
      size_ -= drop;
      dropped_ += drop;
    }
    std::memmove(buf_.data(), buf_.data() + head_, size_);
    head_ = 0;
  }
  std::memcpy(buf_.data() + head_ + size_, data, size);
  size_ += size;
}

bool FalconStreamParser::next(FalconPacket& out) {
  while (size_ >= kFalconPacketBytes) {
    const std::uint8_t* p = buf_.data() + head_;
    if (p[0] == '<' && decode_falcon_packet(p, out)) {
      head_ += kFalconPacketBytes;
      size_ -= kFalconPacketBytes;
      ++packets_;
      if (size_ == 0) head_ = 0;
      return true;
    }
    ++head_;  // not a packet start: resynchronise one byte on
    --size_;
    ++dropped_;
  }
  // a partial packet stays; garbage before the next '<' can go now
  while (size_ > 0 && buf_[head_] != '<') {
    ++head_;
    --size_;
    ++dropped_;
  }
  if (size_ == 0) head_ = 0;
  return false;
}

void FalconStreamParser::clear() { head_ = size_ = 0; }

}  // namespace graspsim::haptics::hw
