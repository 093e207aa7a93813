// `graspsim run --realtime` of a scene mixing backends: two Falcons (emulated under umockdev, as
// in realtime_falcons_test.cpp) and the middle finger of a glove (emulated on a pseudo-terminal
// by a thread sending a line every millisecond and reading the command lines back). 2 s; the
// session log reads back with all three devices, and the glove's last commanded brake is the one
// its logged force gives.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include <unistd.h>

#include "avatar/glove_posture.hpp"
#include "haptics/hw/opengloves_protocol.hpp"
#include "haptics/session_log.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/program/program_registry.hpp"
#include "scenes/session/run.hpp"
#include "tests/haptics/hw/emulated_glove.hpp"
#include "tests/haptics/hw/falcon_reference.hpp"
#include "tests/haptics/hw/umockdev_falcon.hpp"

namespace graspsim::scenes {
namespace {

namespace hwt = graspsim::haptics::hw::test;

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

std::string scene_text(const std::string& port) {
  const glm::dvec3 o = glove_offset();
  char offset[160];
  std::snprintf(offset, sizeof offset, "[%.17g, %.17g, %.17g]", o.x, o.y, o.z);
  return std::string(R"({
  "duration_s": 2.0,
  "objects": [{"name": "table", "shape": {"type": "plane"}}],
  "fingers": [
    {"finger": "thumb", "radius_m": 0.005, "stiffness_n_per_m": 200,
     "device": {"backend": "falcon", "index": 0, "map": {"offset_m": [-0.05, 0, -0.135]}}},
    {"finger": "index", "radius_m": 0.005, "stiffness_n_per_m": 200,
     "device": {"backend": "falcon", "index": 1, "map": {"offset_m": [0.05, 0, -0.135]}}},
    {"finger": "middle", "radius_m": 0.005, "stiffness_n_per_m": 200,
     "device": {"backend": "glove", "options": {"port": ")") +
         port + R"(", "line_timeout_s": 0.5}, "map": {"offset_m": )" + offset + "}}}]}";
}

TEST(RealtimeFalconsGlove, AnUnknownGloveOptionIsOneLineNamingIt) {
  const haptics::Registry registry = program_registry();
  RunOptions o;
  o.compile.data_dir = GRASPSIM_DATA_DIR;
  o.registry = &registry;
  std::string text = scene_text("/dev/ttyUSB9");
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

TEST(RealtimeFalconsGlove, TwoFalconsAndAGloveRunTwoSecondsAndReadBack) {
  if (!hwt::in_umockdev()) GTEST_SKIP() << "run under umockdev-wrapper (ctest does)";
  hwt::UmockdevTestbed bed;
  hwt::FalconEmulator a{hwt::resident_falcon(hwt::lissajous_trajectory(2000).script)};
  hwt::FalconEmulator b{hwt::resident_falcon(hwt::lissajous_trajectory(1500).script)};
  hwt::UmockdevFalcon usb_a{bed, a, 4, 2};
  hwt::UmockdevFalcon usb_b{bed, b, 9, 3};
  haptics::test::EmulatedGlove glove;
  const haptics::Registry registry = program_registry();
  const std::string log = testing::TempDir() + "/graspsim_falcons_glove_" + std::to_string(::getpid()) + ".gslog";
  RunOptions o;
  o.compile.data_dir = GRASPSIM_DATA_DIR;
  o.registry = &registry;
  o.realtime = true;
  o.record_path = log;
  o.safety.watchdog_timeout_s = 0.5;  // as realtime_falcons_test: umockdev's thread is not under test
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
  const RunResult r = run_scene(parse_scene(scene_text(glove.path()), "mixed.json", ""), o);
  done.store(true);
  emulator.join();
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
