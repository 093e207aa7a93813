// The OpenGloves line codec on recorded byte strings: exact decoded values, exact encoded bytes,
// every malformed form refused with its status, the brake map's closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "haptics/hw/opengloves_protocol.hpp"

namespace graspsim::haptics::hw {
namespace {

GloveLine parse(std::string_view line, GloveReading& r, int max_value = 4095) { return parse_glove_line(line, max_value, r); }

TEST(OpenGlovesLine, FiveCurlsAreCountsOverTheMaxValue) {
  GloveReading r;
  // a LucidGloves line as its firmware prints it (12-bit ADC, Arduino println's "\r")
  ASSERT_EQ(parse("A0B1024C2048D3072E4095\r", r), GloveLine::ok);
  EXPECT_EQ(r.curl[0], 0.0);
  EXPECT_EQ(r.curl[1], 1024.0 / 4095.0);
  EXPECT_EQ(r.curl[2], 2048.0 / 4095.0);
  EXPECT_EQ(r.curl[3], 3072.0 / 4095.0);
  EXPECT_EQ(r.curl[4], 1.0);
  EXPECT_EQ(r.curls_sent, 0x1f);
  EXPECT_EQ(r.buttons, 0u);
  EXPECT_EQ(r.splay_sent, 0);
  for (int j = 0; j < kGloveJoints; ++j) EXPECT_EQ(r.joint_curl[1][static_cast<std::size_t>(j)], 1024.0 / 4095.0);
  ASSERT_EQ(parse("B512", r, 1023), GloveLine::ok);  // a 10-bit board
  EXPECT_EQ(r.curl[1], 512.0 / 1023.0);
  EXPECT_EQ(r.curls_sent, 0x02);
}

TEST(OpenGlovesLine, JointsSplayJoystickTriggerAndButtons) {
  GloveReading r;
  ASSERT_EQ(parse("A100(AAB)200B4000(BAA)0(BAD)4095(BB)3000(EB)0F0G4095P2048HIJKLMNO", r), GloveLine::ok);
  EXPECT_EQ(r.curl[0], 100.0 / 4095.0);
  EXPECT_EQ(r.joint_curl[0][0], 100.0 / 4095.0);  // not sent: the whole curl
  EXPECT_EQ(r.joint_curl[0][1], 200.0 / 4095.0);
  EXPECT_EQ(r.joints_sent[0], 0b0010);
  EXPECT_EQ(r.joint_curl[1][0], 0.0);
  EXPECT_EQ(r.joint_curl[1][1], 4000.0 / 4095.0);
  EXPECT_EQ(r.joint_curl[1][3], 1.0);
  EXPECT_EQ(r.joints_sent[1], 0b1001);
  EXPECT_EQ(r.splay[1], 2.0 * 3000.0 / 4095.0 - 1.0);
  EXPECT_EQ(r.splay[4], -1.0);
  EXPECT_EQ(r.splay_sent, 0b10010);
  EXPECT_EQ(r.joystick_x, -1.0);
  EXPECT_EQ(r.joystick_y, 1.0);
  EXPECT_EQ(r.trigger, 2048.0 / 4095.0);
  EXPECT_EQ(r.buttons, 0xffu);
  ASSERT_EQ(parse("A0IK", r), GloveLine::ok);
  EXPECT_EQ(r.buttons, glove_trigger | glove_b);
  for (std::size_t b = 0; b < kGloveButtonLetters.size(); ++b) {
    std::string line = "A0";
    line.push_back(kGloveButtonLetters[b]);
    ASSERT_EQ(parse(line, r), GloveLine::ok) << line;
    EXPECT_EQ(r.buttons, 1u << b) << line;
  }
}

TEST(OpenGlovesLine, EveryMalformedFormHasItsStatusAndLeavesTheReading) {
  GloveReading r;
  ASSERT_EQ(parse("A7B7C7D7E7", r), GloveLine::ok);
  const GloveReading before = r;
  struct Case {
    const char* line;
    GloveLine status;
  };
  const Case cases[] = {
      {"A100Q5", GloveLine::unknown_key},      // no key Q
      {"A100(AC)5", GloveLine::unknown_key},   // no bracket key AC
      {"(FAA)5", GloveLine::unknown_key},      // joints of fingers A..E only
      {"(BAE)5", GloveLine::unknown_key},      // joints A..D only
      {"A4096", GloveLine::out_of_range},      // over the max value
      {"A99999999999", GloveLine::out_of_range},  // overflows any integer
      {"A", GloveLine::bad_value},             // a curl without its value
      {"A5B", GloveLine::bad_value},
      {"H1", GloveLine::bad_value},            // a button is sent bare
      {"A100B200A300", GloveLine::bad_value},  // a key twice: two lines run together
      {"(BB)5(BB)6", GloveLine::bad_value},
      {"A100 B200", GloveLine::garbage},       // a space
      {"a100", GloveLine::garbage},            // lower case
      {"A-5", GloveLine::bad_value},           // the key has no digits
      {"A5-", GloveLine::garbage},
      {"(BB5", GloveLine::garbage},            // an unclosed bracket
      {"\x01\xff\x80", GloveLine::garbage},    // noise (a baud mismatch)
      {"", GloveLine::empty},
      {"\r", GloveLine::empty},
      {"Z", GloveLine::info},
      {"(ZV)3(ZH)1", GloveLine::info},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(parse(c.line, r), c.status) << c.line;
    EXPECT_EQ(r.curl, before.curl) << c.line;
  }
  std::string line(kGloveMaxLineBytes, '7');
  line[0] = 'A';
  EXPECT_EQ(parse(line, r), GloveLine::out_of_range);  // at the limit: parsed
  line.push_back('7');
  EXPECT_EQ(parse(line, r), GloveLine::too_long);
}

TEST(OpenGlovesCommand, ExactBytes) {
  std::array<char, kGloveCommandMaxBytes> out{};
  std::size_t n = encode_glove_command({0, 0, 0, 0, 0}, out);
  EXPECT_EQ(std::string(out.data(), n), "A0B0C0D0E0\n");
  n = encode_glove_command({1000, 250, 7, 999, 1}, out);
  EXPECT_EQ(std::string(out.data(), n), "A1000B250C7D999E1\n");
  n = encode_glove_command({-3, 1001, 1000, 1000, 1000}, out);  // clamped
  EXPECT_EQ(std::string(out.data(), n), "A0B1000C1000D1000E1000\n");
  n = encode_glove_command({1000, 1000, 1000, 1000, 1000}, out);
  EXPECT_EQ(n, kGloveCommandMaxBytes);
  std::array<char, kGloveCommandMaxBytes - 1> small{};
  EXPECT_EQ(encode_glove_command({0, 0, 0, 0, 0}, small), 0u);
}

TEST(OpenGlovesCommand, BrakeIsLinearInTheForceAndSaturates) {
  EXPECT_EQ(glove_brake_for_force(0.0, 4.0), 0);
  EXPECT_EQ(glove_brake_for_force(-1.0, 4.0), 0);
  EXPECT_EQ(glove_brake_for_force(std::nan(""), 4.0), 0);
  EXPECT_EQ(glove_brake_for_force(1.0, 4.0), 250);
  EXPECT_EQ(glove_brake_for_force(0.0021, 4.0), 1);   // 0.525 rounds up
  EXPECT_EQ(glove_brake_for_force(0.0019, 4.0), 0);   // 0.475 rounds down
  EXPECT_EQ(glove_brake_for_force(4.0, 4.0), 1000);
  EXPECT_EQ(glove_brake_for_force(40.0, 4.0), 1000);
}

}  // namespace
}  // namespace graspsim::haptics::hw
