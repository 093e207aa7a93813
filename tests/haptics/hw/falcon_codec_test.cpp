// Falcon packet codec and stream parser: tables and recorded byte streams.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "haptics/hw/falcon_codec.hpp"

namespace graspsim::haptics::hw {
namespace {

std::string as_string(const FalconWire& w) { return std::string(w.begin(), w.end()); }

TEST(FalconCodec, EncodesTheDocumentedLayout) {
  struct Row {
    FalconPacket packet;
    const char* wire;
  };
  // nibbles least significant first, each + 0x41 ('A'); flags + 0x41; then 'A' '>'
  const Row table[] = {
      {{{0, 0, 0}, 0}, "<AAAAAAAAAAAAAA>"},
      {{{0x1234, -1, 0x00ff}, 0x5}, "<EDCBPPPPPPAAFA>"},
      {{{-32768, 32767, 1}, 0x7f}, "<AAAIPPPHBAAA\xc0" "A>"},
      {{{0x0010, 0x0100, 0x1000}, kFalconFlagLedGreen | kFalconFlagHoming}, "<ABAAAABAAAABDA>"},
  };
  for (const Row& r : table) {
    EXPECT_EQ(as_string(encode_falcon_packet(r.packet)), std::string(r.wire));
    FalconPacket back;
    ASSERT_TRUE(decode_falcon_packet(reinterpret_cast<const std::uint8_t*>(r.wire), back)) << r.wire;
    EXPECT_EQ(back, r.packet);
  }
}

TEST(FalconCodec, RoundTripsEveryInt16) {
  for (int v = -32768; v <= 32767; ++v) {
    FalconPacket p{{static_cast<std::int16_t>(v), static_cast<std::int16_t>(-v - 1), static_cast<std::int16_t>(v ^ 0x5a5a)},
                   static_cast<std::uint8_t>(v & 0x7f)};
    const FalconWire w = encode_falcon_packet(p);
    FalconPacket back;
    ASSERT_TRUE(decode_falcon_packet(w.data(), back));
    ASSERT_EQ(back, p) << v;
  }
}

TEST(FalconCodec, RejectsMalformedPackets) {
  const FalconWire good = encode_falcon_packet({{1, 2, 3}, 4});
  FalconPacket out;
  for (int pos : {0, 1, 7, 12, 13, 14, 15}) {
    FalconWire bad = good;
    bad[pos] = 0x20;  // below 'A', not '<', 'A' or '>'
    EXPECT_FALSE(decode_falcon_packet(bad.data(), out)) << pos;
  }
  FalconWire high = good;
  high[5] = 0x41 + 0x10;  // nibble above 0xf
  EXPECT_FALSE(decode_falcon_packet(high.data(), out));
}

std::vector<std::uint8_t> hex(const std::string& s) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < s.size(); i += 2) out.push_back(static_cast<std::uint8_t>(std::stoi(s.substr(i, 2), nullptr, 16)));
  return out;
}

TEST(FalconStreamParser, ReassemblesARecordedStream) {
  // A recorded IN stream (hex, as 64-byte reads return it): modem status 31 60 at the start
  // of every transfer, an empty transfer, a packet split across two transfers, and a second
  // packet arriving together with the first one's tail.
  FalconStreamParser parser;
  FalconPacket p;
  for (const char* chunk : {"3160", "31603c4e4b41414241414143414141"}) {
    const auto b = hex(chunk);
    parser.feed_usb(b.data(), b.size());
    EXPECT_FALSE(parser.next(p));
  }
  // the rest of the first packet: flags 0x30+... then 'A' '>', then a whole second packet
  const auto tail = hex("3160" "71413e" "3c4141414141414141414141414141" "3e");
  parser.feed_usb(tail.data(), tail.size());
  ASSERT_TRUE(parser.next(p));
  EXPECT_EQ(p.values[0], 0x00ad);  // 'N' 'K' 'A' 'A': nibbles d, a, 0, 0, least significant first
  EXPECT_EQ(p.values[1], 0x0001);
  EXPECT_EQ(p.values[2], 0x0002);
  EXPECT_EQ(p.flags, 0x30);  // 'q' - 'A': homed bits of axes 1 and 2
  ASSERT_TRUE(parser.next(p));
  EXPECT_EQ(p, (FalconPacket{{0, 0, 0}, 0}));
  EXPECT_FALSE(parser.next(p));
  EXPECT_EQ(parser.dropped_bytes(), 0u);
}

TEST(FalconStreamParser, StripsStatusBytesAtEvery64ByteBoundary) {
  // 10 packets = 160 payload bytes in one 192-byte transfer: 3 USB packets of 62 payload bytes
  std::vector<std::uint8_t> payload;
  for (int k = 0; k < 10; ++k) {
    const FalconWire w = encode_falcon_packet({{static_cast<std::int16_t>(k * 1000 - 4000), static_cast<std::int16_t>(k), -7},
                                               static_cast<std::uint8_t>(k)});
    payload.insert(payload.end(), w.begin(), w.end());
  }
  std::vector<std::uint8_t> transfer;
  for (std::size_t off = 0; off < payload.size(); off += 62) {
    transfer.push_back(0x31);
    transfer.push_back(0x60);
    transfer.insert(transfer.end(), payload.begin() + static_cast<long>(off),
                    payload.begin() + static_cast<long>(std::min(payload.size(), off + 62)));
  }
  ASSERT_EQ(transfer.size(), 166u);
  FalconStreamParser parser;
  parser.feed_usb(transfer.data(), transfer.size());
  FalconPacket p;
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(parser.next(p)) << k;
    EXPECT_EQ(p.values[0], k * 1000 - 4000);
    EXPECT_EQ(p.values[1], k);
    EXPECT_EQ(p.values[2], -7);
    EXPECT_EQ(p.flags, k);
  }
  EXPECT_FALSE(parser.next(p));
  EXPECT_EQ(parser.dropped_bytes(), 0u);
}

TEST(FalconStreamParser, ResynchronisesAfterGarbage) {
  FalconStreamParser parser;
  const FalconWire w = encode_falcon_packet({{11, 22, 33}, 1});
  std::vector<std::uint8_t> bytes = {'x', '<', 'A', 'B', 0x00};  // a false start
  bytes.insert(bytes.end(), w.begin(), w.end());
  parser.feed_payload(bytes.data(), bytes.size());
  FalconPacket p;
  ASSERT_TRUE(parser.next(p));
  EXPECT_EQ(p, (FalconPacket{{11, 22, 33}, 1}));
  EXPECT_EQ(parser.dropped_bytes(), 5u);
}

TEST(FalconStreamParser, ByteAtATimeYieldsEachPacketOnce) {
  FalconStreamParser parser;
  int count = 0;
  FalconPacket p;
  for (int k = 0; k < 100; ++k) {
    const FalconWire w = encode_falcon_packet({{static_cast<std::int16_t>(k), 0, 0}, 0});
    for (std::uint8_t b : w) {
      parser.feed_payload(&b, 1);
      while (parser.next(p)) {
        EXPECT_EQ(p.values[0], count);
        ++count;
      }
    }
  }
  EXPECT_EQ(count, 100);
}

}  // namespace
}  // namespace graspsim::haptics::hw
