// The glove backend end to end on a pseudo-terminal: the test is the glove (it writes recorded
// lines to the master side and reads the command lines back), the backend opens the slave as
// it would /dev/ttyUSB0 (raw termios, non-blocking). No hardware.
#include <gtest/gtest.h>


#include <cmath>
#include <string>

#include "scenes/program/glove_backend.hpp"
#include "tests/haptics/hw/emulated_glove.hpp"
#include "haptics/loop.hpp"
#include "tests/haptics/loop_config.hpp"
#include "tests/haptics/probe_device.hpp"
#include "tests/support/alloc_counter.hpp"

namespace graspsim::haptics::hw {
namespace {

using test::EmulatedGlove;

struct Glove {
  explicit Glove(const std::string& port, DeviceOptions extra = {}) {
    for (int f = 0; f < kGloveFingers; ++f) {
      DeviceOptions o = extra;
      o["port"] = port;
      fingers.push_back(make_glove_finger(f, o));
    }
  }
  GloveFingerDevice& finger(int f) { return static_cast<GloveFingerDevice&>(*fingers[static_cast<std::size_t>(f)]); }
  const GloveLink& link() { return finger(0).link(); }
  void open() {
    for (auto& d : fingers) d->open();
  }
  DeviceStatus tick(const std::array<double, kGloveFingers>& force_n) {
    DeviceStatus worst = DeviceStatus::ok;
    for (int f = 0; f < kGloveFingers; ++f) {
      DeviceSample s;
      const DeviceStatus st = fingers[static_cast<std::size_t>(f)]->read(s);
      if (st != DeviceStatus::ok) worst = st;
      fingers[static_cast<std::size_t>(f)]->write(DeviceCommand{{0.0, 0.0, force_n[static_cast<std::size_t>(f)]}});
    }
    return worst;
  }
  std::vector<std::unique_ptr<Device>> fingers;
};

TEST(GlovePty, PostureFollowsTheCurlsWithinHalfACount) {
  EmulatedGlove glove;
  Glove g(glove.path());
  g.open();
  glove.send("A0B1024C2047D3071E4095(AB)2048(BB)4095\n");  // nearest counts of 0, 1/4 .. 1
  ASSERT_EQ(g.tick({0, 0, 0, 0, 0}), DeviceStatus::ok);
  ASSERT_EQ(g.link().counters().lines, 1u);
  const avatar::JointLimits lim = avatar::glove_limits(avatar::build_skeleton(avatar::Side::right));
  const double sent[5] = {0.0, 0.25, 0.5, 0.75, 1.0};  // the curls the counts stand for
  const avatar::JointVector& q = g.link().posture();
  // stated bound: half an ADC count of the joint's range (1/8190 of it, under 0.02 deg here)
  for (int f = 0; f < 5; ++f) {
    for (int k = 1; k < 4; ++k) {
      const int j = f * 4 + k;
      const double range = lim.upper_rad[j] - lim.lower_rad[j];
      EXPECT_NEAR(q[j], lim.lower_rad[j] + sent[f] * range, 0.5 / 4095.0 * range + 1e-12) << avatar::joint_name(j);
      EXPECT_LT(0.5 / 4095.0 * range, 0.02 * M_PI / 180.0);
    }
  }
  EXPECT_NEAR(q[0], 0.5 * (lim.lower_rad[0] + lim.upper_rad[0]), 0.5 / 4095.0 * (lim.upper_rad[0] - lim.lower_rad[0]) + 1e-12);
  EXPECT_DOUBLE_EQ(q[4], lim.upper_rad[4]);                               // index splay 4095: fully spread
  EXPECT_DOUBLE_EQ(q[8], 0.5 * (lim.lower_rad[8] + lim.upper_rad[8]));    // middle: none sent, straight
  // each finger device is at its fingertip in that posture (palm frame)
  const avatar::Skeleton skel = avatar::build_skeleton(avatar::Side::right);
  for (const avatar::Finger f : avatar::kAllFingers) {
    DeviceSample s;
    g.fingers[static_cast<std::size_t>(avatar::finger_index(f))]->read(s);
    const glm::dvec3 tip = avatar::fingertip(skel, f, avatar::finger_joints(q, f));
    EXPECT_EQ(s.position_m, tip) << avatar::finger_name(f);
  }
  // the open hand's index tip is farther from the palm than the closed pinky's
  glove.send("A0B0C0D0E0\n");
  DeviceSample open_index;
  g.tick({0, 0, 0, 0, 0});
  g.fingers[1]->read(open_index);
  EXPECT_GT(open_index.position_m.y, g.link().fingertip(4).y);
}

TEST(GlovePty, CommandLineMatchesTheFingerForcesOncePerTick) {
  EmulatedGlove glove;
  Glove g(glove.path());
  g.open();
  glove.send("A0B0C0D0E0\n");
  ASSERT_EQ(g.tick({0.0, 1.0, 2.0, 4.0, 8.0}), DeviceStatus::ok);  // 4 N is the full brake
  EXPECT_EQ(glove.received(), "A0B250C500D1000E1000\n");
  // four fingers written: nothing yet; the fifth sends the line
  for (int f = 0; f < 4; ++f) g.fingers[static_cast<std::size_t>(f)]->write(DeviceCommand{{0.5, 0.0, 0.0}});
  EXPECT_EQ(glove.received(), "");
  g.fingers[4]->write(DeviceCommand{{0.0, -0.3, -0.4}});  // |F| = 0.5 N
  EXPECT_EQ(glove.received(), "A125B125C125D125E125\n");
  EXPECT_EQ(g.link().counters().commands, 2u);
  // closing sends the brakes off
  for (auto& d : g.fingers) d->close();
  EXPECT_EQ(glove.received(), "A0B0C0D0E0\n");
}

TEST(GlovePty, MalformedAndPartialLinesAreDroppedAndCounted) {
  EmulatedGlove glove;
  Glove g(glove.path());
  g.open();
  const std::string too_long = "A1" + std::string(600, '0') + "\n";
  glove.send("A100B100C100D100E100\n");   // good
  glove.send("A100Q7\n");                 // unknown key
  glove.send("A5000\n");                  // over the max value
  glove.send("\x13\x37\xfe\n");           // garbage
  glove.send(too_long);                   // over-long
  glove.send("A200B200");                 // no newline: runs into the next line ...
  glove.send("A300B300C300D300E300\n");   // ... which is then a key twice: both dropped
  glove.send("A400B400C400D400E400\n");   // good: the newest wins
  glove.send("A500B5");                   // partial: waits
  ASSERT_EQ(g.tick({0, 0, 0, 0, 0}), DeviceStatus::ok);
  const GloveCounters& c = g.link().counters();
  EXPECT_EQ(c.lines, 2u);
  EXPECT_EQ(c.malformed, 5u);
  EXPECT_EQ(c.by_status[static_cast<std::size_t>(GloveLine::unknown_key)], 1u);
  EXPECT_EQ(c.by_status[static_cast<std::size_t>(GloveLine::out_of_range)], 1u);
  EXPECT_EQ(c.by_status[static_cast<std::size_t>(GloveLine::garbage)], 1u);
  EXPECT_EQ(c.by_status[static_cast<std::size_t>(GloveLine::too_long)], 1u);
  EXPECT_EQ(c.by_status[static_cast<std::size_t>(GloveLine::bad_value)], 1u);
  EXPECT_EQ(g.link().reading().curl[0], 400.0 / 4095.0);
  glove.send("00C500D500E500\n");  // the partial line completed
  ASSERT_EQ(g.tick({0, 0, 0, 0, 0}), DeviceStatus::ok);
  EXPECT_EQ(g.link().reading().curl[1], 500.0 / 4095.0);
  EXPECT_EQ(g.link().counters().lines, 3u);
}

TEST(GlovePty, TheTickAllocatesNothing) {
  EmulatedGlove glove;
  Glove g(glove.path());
  g.open();
  glove.send("A1B1C1D1E1\n");
  g.tick({0, 0, 0, 0, 0});
  glove.received();
  graspsim::test::AllocationScope scope;
  for (int i = 0; i < 200; ++i) {
    if (i % 4 == 0) glove.send("A10B20C30D40E50(BB)99HI\n");
    ASSERT_EQ(g.tick({0.1 * i, 1, 2, 3, 4}), DeviceStatus::ok);
    if (i % 16 == 0) glove.drain();  // keep the pty's buffer from filling
  }
  const std::size_t allocations = scope.count();
  EXPECT_EQ(allocations, 0u);
}

// The session's fault path: the glove's port vanishes while a loop drives it with another
// device; every device gets zero force and the message names the port.
TEST(GlovePty, VanishingPortZeroesEveryDeviceAndNamesThePort) {
  EmulatedGlove glove;
  Glove g(glove.path());
  test::ProbeDevice other("probe:0");
  g.open();
  other.open();
  std::vector<Device*> devices{&other};
  for (auto& d : g.fingers) devices.push_back(d.get());
  LoopConfig config = test::quiet_loop_config();
  config.safety.ramp_in_s = 0.0;
  config.safety.max_force_rate_n_per_s = 0.0;
  HapticLoop loop(devices, config);
  glove.send("A0B0C0D0E0\n");
  const LoopReport r = loop.run_offline(1000, [&](const TickInput& in, std::span<DeviceCommand> out) {
    for (auto& c : out) c.force_n = {0.0, 0.0, 1.0};
    if (in.tick == 50) glove.hang_up();
  });
  EXPECT_EQ(r.reason, StopReason::device_fault);
  EXPECT_EQ(r.device_status, DeviceStatus::disconnected);
  EXPECT_EQ(r.ticks, 50u);  // the tick that hung up writes to the port, finds it gone
  EXPECT_NE(r.message.find(glove.path()), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("vanished"), std::string::npos) << r.message;
  EXPECT_EQ(other.last_write().force_n, glm::dvec3(0.0));
  for (int f = 0; f < kGloveFingers; ++f) EXPECT_EQ(g.finger(f).link().status(), DeviceStatus::disconnected);
}

// A glove that stops sending trips the glove's watchdog: every device zero, the loop stops.
TEST(GlovePty, AStalledGloveTripsItsWatchdog) {
  EmulatedGlove glove;
  Glove g(glove.path(), {{"line_timeout_s", "0.02"}});
  test::ProbeDevice other("probe:0");
  g.open();
  other.open();
  std::vector<Device*> devices{&other};
  for (auto& d : g.fingers) devices.push_back(d.get());
  HapticLoop loop(devices, test::quiet_loop_config());
  glove.send("A0B0C0D0E0\n");
  std::string seen;
  // lines for the first 10 ticks, then none; a real-time run of up to 2 s
  const LoopReport r = loop.run_for(2.0, [&](const TickInput& in, std::span<DeviceCommand> out) {
    for (auto& c : out) c.force_n = {0.0, 0.0, 2.0};
    if (in.tick < 10) glove.send("A0B0C0D0E0\n");
  });
  EXPECT_EQ(r.reason, StopReason::device_fault);
  EXPECT_EQ(r.device_status, DeviceStatus::io_error);
  EXPECT_NE(r.message.find("no line from the glove on " + glove.path()), std::string::npos) << r.message;
  EXPECT_LT(r.ticks, 2000u);
  EXPECT_EQ(other.last_write().force_n, glm::dvec3(0.0));
  const std::string commands = glove.received();
  ASSERT_GE(commands.size(), 11u);
  EXPECT_EQ(commands.substr(commands.size() - 11), "A0B0C0D0E0\n");  // the brakes released last
}

TEST(GloveBackend, ListsTheFiveFingersOfANamedPortAndRefusesAMissingOne) {
  EmulatedGlove glove;
  const std::vector<DeviceInfo> found = describe_gloves({{"port", glove.path()}});
  ASSERT_EQ(found.size(), 5u);
  EXPECT_EQ(found[0].name, "glove:0");
  EXPECT_EQ(found[4].name, "glove:4");
  EXPECT_EQ(found[2].description, "OpenGloves glove on " + glove.path() + " at 115200 baud, middle");
  try {
    describe_gloves({{"port", "/dev/no_such_glove"}});
    FAIL();
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("no port /dev/no_such_glove"), std::string::npos) << e.what();
  }
  try {
    make_glove_finger(0, {{"usb_id", "no_such_maker_3f9a"}});
    FAIL();
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("'no_such_maker_3f9a'"), std::string::npos) << e.what();
  }
}

TEST(GloveBackend, OptionsAreCheckedAndNamed) {
  EXPECT_THROW(make_glove_finger(0, {}), DeviceError);  // no port
  try {
    make_glove_finger(0, {{"port", "/dev/null"}, {"baud", "12345"}});
    FAIL();
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("baud=12345"), std::string::npos) << e.what();
  }
  try {
    make_glove_finger(0, {{"port", "/dev/null"}, {"finger", "toe"}});
    FAIL();
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("finger='toe'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_glove_finger(5, {{"port", "/dev/null"}}), DeviceError);  // a sixth finger
  auto a = make_glove_finger(0, {{"port", "/dev/gloveX"}, {"finger", "index"}});
  EXPECT_THROW(make_glove_finger(1, {{"port", "/dev/gloveX"}, {"finger", "index"}}), DeviceError);  // twice
  EXPECT_THROW(make_glove_finger(1, {{"port", "/dev/gloveX"}, {"baud", "9600"}}), DeviceError);      // other baud
  auto tty = make_glove_finger(0, {{"port", "/dev/null"}});
  try {
    tty->open();
    FAIL();
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/null is not a serial port"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspsim::haptics::hw
