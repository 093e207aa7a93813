// `graspsim run --realtime` of a two-Falcon scene against two emulated Falcons (umockdev, URB
// level, in this process): the forces reach the emulated motors, the session log reads back, and
// a Falcon unplugged mid-run stops the session with zero force on both and a message naming it.
// With a glove's middle finger too (emulated on a pseudo-terminal by a thread sending a line every
// millisecond and reading the command lines back): backends mixed for 2 s, read back, the glove's
// last brake the one its logged force gives.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <string>
#include <thread>

#include <unistd.h>

#include "avatar/glove_posture.hpp"
#include "haptics/hw/opengloves_protocol.hpp"
#include "haptics/session_log.hpp"
#include "scenes/program/program_registry.hpp"
#include "scenes/session/run.hpp"
#include "scenes/format/scene_loader.hpp"
#include "tests/haptics/hw/emulated_glove.hpp"
#include "tests/haptics/hw/falcon_reference.hpp"
#include "tests/haptics/hw/umockdev_falcon.hpp"

namespace graspsim::scenes {
namespace {

namespace hwt = graspsim::haptics::hw::test;

// Two Falcons over a table: each device's z (0.105 to 0.165 m in its frame as the handle moves)
// is mapped 0.135 m down, so that half the time the device point is under the table top and the
// proxy, held on it, pushes back up: up to k * 3 cm = 6 N.
const char* const kScene = R"({
  "duration_s": 2.0,
  "objects": [{"name": "table", "shape": {"type": "plane"}}],
  "fingers": [
    {"finger": "thumb", "radius_m": 0.005, "stiffness_n_per_m": 200,
     "device": {"backend": "falcon", "index": 0, "map": {"offset_m": [-0.05, 0, -0.135]}}},
    {"finger": "index", "radius_m": 0.005, "stiffness_n_per_m": 200,
     "device": {"backend": "falcon", "index": 1, "map": {"offset_m": [0.05, 0, -0.135]}}}]})";

// The glove's middle fingertip, open hand, is mapped to (0, 0.05, 0.02), 2 cm over the table
// top: the proxy starts free. The emulated glove then curls the middle finger to the count that
// brings the tip 1 cm under the top, and the proxy (radius 5 mm), held on the table, pushes back
// with 200 N/m x 15 mm = 3 N along the normal, plus what friction holds sideways.
glm::dvec3 middle_tip(int count) {
  const avatar::Skeleton s = avatar::build_skeleton(avatar::Side::right);
  avatar::GloveCurls curls{};
  const double c = count / 4095.0;
  curls[2].flexion = {c, c, c};
  const avatar::JointVector q = avatar::glove_joint_angles(avatar::glove_limits(s), curls);
  return avatar::fingertip(s, avatar::Finger::middle, avatar::finger_joints(q, avatar::Finger::middle));
}

glm::dvec3 glove_offset() {
  const glm::dvec3 open = middle_tip(0);
  return {-open.x, 0.05 - open.y, 0.02 - open.z};
}

// The first count whose tip is 1 cm under the table top.
int pressing_count() {
  for (int c = 0; c <= 4095; ++c)
    if (middle_tip(c).z + glove_offset().z <= -0.01) return c;
  return 4095;
}

// kScene with the middle finger of a glove on `port`, its open-hand tip mapped by glove_offset().
std::string scene_with_glove(const std::string& port) {
  const glm::dvec3 o = glove_offset();
  char offset[160];
  std::snprintf(offset, sizeof offset, "[%.17g, %.17g, %.17g]", o.x, o.y, o.z);
  std::string text = kScene;
  text.insert(text.rfind("]}"), std::string(R"(,
    {"finger": "middle", "radius_m": 0.005, "stiffness_n_per_m": 200,
     "device": {"backend": "glove", "options": {"port": ")") +
                                     port + R"(", "line_timeout_s": 0.5}, "map": {"offset_m": )" + offset + "}}}");
  return text;
}

class RealtimeFalcons : public testing::Test {
 protected:
  void SetUp() override {
    if (!hwt::in_umockdev()) GTEST_SKIP() << "run under umockdev-wrapper (ctest does)";
  }
  hwt::UmockdevTestbed bed;
  hwt::FalconEmulator a{hwt::resident_falcon(hwt::lissajous_trajectory(2000).script)};
  hwt::FalconEmulator b{hwt::resident_falcon(hwt::lissajous_trajectory(1500).script)};
  hwt::UmockdevFalcon usb_a{bed, a, 4, 2};
  hwt::UmockdevFalcon usb_b{bed, b, 9, 3};
  const haptics::Registry registry = program_registry();
  // one file per test and process: ctest runs the tests of this program side by side
  std::string log = testing::TempDir() + "/graspsim_" + testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                    std::to_string(::getpid()) + ".gslog";

  RunOptions options() {
    RunOptions o;
    o.compile.data_dir = GRASPSIM_DATA_DIR;
    o.registry = &registry;
    o.realtime = true;
    o.record_path = log;
    // umockdev serves the emulated Falcons' URBs from a thread of normal priority, which a loaded
    // shared machine can hold off for tens of milliseconds: the watchdog is not under test here
    o.safety.watchdog_timeout_s = 0.5;
    return o;
  }
};

double norm(const graspsim::haptics::hw::FalconPacket& p) {
  return std::sqrt(double(p.values[0]) * p.values[0] + double(p.values[1]) * p.values[1] + double(p.values[2]) * p.values[2]);
}

TEST_F(RealtimeFalcons, ForcesReachTheMotorsAndTheSessionLogReadsBack) {
  std::atomic<bool> done{false};
  double largest_a = 0.0, largest_b = 0.0;
  std::thread watch([&] {  // the motor commands as the emulated Falcons take them
    while (!done.load()) {
      largest_a = std::max(largest_a, norm(a.last_accepted_command()));
      largest_b = std::max(largest_b, norm(b.last_accepted_command()));
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  const RunResult r = run_scene(parse_scene(kScene, "falcons.json", ""), options());
  done.store(true);
  watch.join();
  EXPECT_EQ(r.loop.reason, haptics::StopReason::requested) << r.loop.message;
  EXPECT_EQ(r.recording.rows(), 2000u);
  EXPECT_GT(a.commands_received(), 1900u);
  EXPECT_GT(b.commands_received(), 1900u);
  EXPECT_GT(largest_a, 1000.0) << "motor command counts";  // a force of newtons, not rounding
  EXPECT_GT(largest_b, 1000.0);
  // zero force at the end, on both
  EXPECT_EQ(norm(a.last_accepted_command()), 0.0);
  EXPECT_EQ(norm(b.last_accepted_command()), 0.0);
  const haptics::SessionLog back = haptics::read_session_log(log);
  ASSERT_EQ(back.devices(), 2u);
  EXPECT_EQ(back.header.device_names[0], "falcon:0");
  EXPECT_EQ(back.header.device_names[1], "falcon:1");
  EXPECT_GE(back.ticks(), 2000u);  // every tick, and the closing zero-force record
  double largest_logged = 0.0;
  for (std::size_t t = 0; t < back.ticks(); ++t) largest_logged = std::max(largest_logged, glm::length(back.command(t, 0).force_n));
  EXPECT_GT(largest_logged, 1.0);
  EXPECT_EQ(glm::length(back.command(back.ticks() - 1, 0).force_n), 0.0);
  std::printf("[ measured ] 2 s real time: %llu ticks, tick median %.1f us, p99 %.1f us; largest motor command %g, %g\n",
              static_cast<unsigned long long>(r.loop.ticks), r.times.median_us, r.times.p99_us, largest_a, largest_b);
  std::filesystem::remove(log);
}

TEST_F(RealtimeFalcons, UnpluggingOneMidRunGivesZeroForceOnBothAndSaysWhich) {
  // pulled mid-run: after 1000 ticks' commands (the emulator is slow on a loaded machine, so
  // count ticks, not seconds)
  std::thread unplug([&] {
    while (a.commands_received() < 1000) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    usb_a.unplug();
  });
  const RunResult r = run_scene(parse_scene(kScene, "falcons.json", ""), options());
  unplug.join();
  EXPECT_EQ(r.loop.reason, haptics::StopReason::device_fault);
  EXPECT_EQ(r.loop.device, 0);
  EXPECT_NE(r.loop.message.find("falcon:0"), std::string::npos) << r.loop.message;
  EXPECT_NE(r.loop.message.find("disconnected"), std::string::npos) << r.loop.message;
  EXPECT_NE(r.loop.message.find("zero force was sent to every device"), std::string::npos) << r.loop.message;
  EXPECT_LT(r.recording.rows(), 1900u);  // it stopped, well before the end
  EXPECT_GT(r.recording.rows(), 950u);
  EXPECT_EQ(norm(a.last_attempted_command()), 0.0);  // the host's last word to the vanished one
  EXPECT_EQ(norm(b.last_accepted_command()), 0.0);   // and to the other
  const haptics::SessionLog back = haptics::read_session_log(log);
  EXPECT_NE(back.loop_flags.back() & haptics::loop_fault, 0u);  // the closing record says why
  std::printf("[ measured ] unplugged after %llu ticks: %s\n", static_cast<unsigned long long>(r.loop.ticks), r.loop.message.c_str());
  std::filesystem::remove(log);
}

TEST(RealtimeFalconsGlove, AnUnknownGloveOptionIsOneLineNamingIt) {
  const haptics::Registry registry = program_registry();
  RunOptions o;
  o.compile.data_dir = GRASPSIM_DATA_DIR;
  o.registry = &registry;
  std::string text = scene_with_glove("/dev/ttyUSB9");
  text.replace(text.find("\"line_timeout_s\""), 16, "\"line_timeout\"");
  try {
    run_scene(parse_scene(text, "mixed.json", ""), o);
    FAIL() << "the scene ran";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("options/line_timeout"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean 'line_timeout_s'"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST_F(RealtimeFalcons, TwoFalconsAndAGloveRunTwoSecondsAndReadBack) {
  haptics::test::EmulatedGlove glove;
  const RunOptions o = options();
  std::atomic<bool> done{false};
  std::string commands;
  const std::string press = "A0B0C" + std::to_string(pressing_count()) + "D0E0\n";
  // the glove: a line a millisecond, the hand open until 0.3 s after the first command line (the
  // loop runs: the Falcons' homing and the compile come first), then pressing
  std::thread emulator([&] {
    auto start = std::chrono::steady_clock::now();
    bool running = false;
    while (!done.load()) {
      if (!glove.host_is_raw()) {  // not open yet: the pty would echo the lines back
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      if (!running && !commands.empty()) {
        running = true;
        start = std::chrono::steady_clock::now();
      }
      const bool pressing = running && std::chrono::steady_clock::now() - start > std::chrono::milliseconds(300);
      glove.send(pressing ? press : "A0B0C0D0E0\n");
      commands += glove.received(0);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    commands += glove.received();
  });
  const auto stop_emulator = [&] {
    done.store(true);
    emulator.join();
  };
  RunResult r;
  try {
    r = run_scene(parse_scene(scene_with_glove(glove.path()), "mixed.json", ""), o);
  } catch (...) {
    stop_emulator();
    throw;
  }
  stop_emulator();
  EXPECT_EQ(r.loop.reason, haptics::StopReason::requested) << r.loop.message;
  EXPECT_EQ(r.recording.rows(), 2000u);
  EXPECT_GT(a.commands_received(), 1900u);
  EXPECT_GT(b.commands_received(), 1900u);
  const haptics::SessionLog back = haptics::read_session_log(log);
  ASSERT_EQ(back.devices(), 3u);
  EXPECT_EQ(back.header.device_names[2], "glove:0");
  // the glove's commands: one line per tick that the pty took, the last the brakes off
  ASSERT_GE(commands.size(), 11u);
  EXPECT_EQ(commands.substr(commands.size() - 11), "A0B0C0D0E0\n");
  // the line before the closing ones carries the force of the last ticks
  double last_force = 0.0;
  for (std::size_t t = back.ticks(); t-- > 0;) {
    last_force = glm::length(back.command(t, 2).force_n);
    if (last_force > 0.0) break;
  }
  const int brake = haptics::hw::glove_brake_for_force(last_force, 4.0);
  EXPECT_GE(last_force, 2.9);  // at least the normal part, 3 N less the damping's share
  EXPECT_LT(last_force, 4.0);
  char expected[40];
  std::snprintf(expected, sizeof expected, "A0B0C%dD0E0\n", brake);
  EXPECT_NE(commands.rfind(expected), std::string::npos) << "no line " << expected;
  std::printf("[ measured ] falcons + glove, 2 s real time: %llu ticks, tick median %.1f us, p99 %.1f us; glove force %.4f N, "
              "brake %d, %zu command bytes read back\n",
              static_cast<unsigned long long>(r.loop.ticks), r.times.median_us, r.times.p99_us, last_force, brake,
              commands.size());
  std::filesystem::remove(log);
}

}  // namespace
}  // namespace graspsim::scenes
