// A glove user's wrist from a second device ("wrist_from": {"device"}), against the emulators:
// the glove on a pseudo-terminal (a thread sending a line every millisecond and reading the
// command lines back) and a Falcon as the wrist point under umockdev. The glove's tips follow the
// palm the wrist device moves, tick by tick; record then replay gives the same bits; the Falcon
// unplugged mid-run stops the session with zero force on every device and names the wrist device.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "avatar/glove_posture.hpp"
#include <nlohmann/json.hpp>

#include "haptics/file_io.hpp"
#include "haptics/session_log.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/program/program_registry.hpp"
#include "scenes/session/run.hpp"
#include "tests/haptics/hw/emulated_glove.hpp"
#include "tests/haptics/hw/falcon_reference.hpp"
#include "tests/haptics/hw/umockdev_falcon.hpp"
#include "tests/support/scratch_dir.hpp"

namespace graspsim::scenes {
namespace {

namespace hwt = graspsim::haptics::hw::test;

// The emulated glove streaming one line every millisecond once the host holds its port raw
// (before that the pty would echo the lines back); what the host wrote is kept.
class GloveStream {
 public:
  explicit GloveStream(std::string line) : line_(std::move(line)) {
    thread_ = std::thread([this] {
      while (!done_.load()) {
        if (glove_.host_is_raw()) {
          glove_.send(line_);
          commands_ += glove_.received(0);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      commands_ += glove_.received();
    });
  }
  ~GloveStream() { stop(); }
  const std::string& path() const { return glove_.path(); }
  // Stops the thread; the command lines the host wrote.
  const std::string& stop() {
    done_.store(true);
    if (thread_.joinable()) thread_.join();
    return commands_;
  }

 private:
  haptics::test::EmulatedGlove glove_;
  std::string line_;
  std::atomic<bool> done_{false};
  std::string commands_;
  std::thread thread_;
};

// A fingertip of the right hand's open posture (every curl 0), palm frame.
glm::dvec3 open_tip(avatar::Finger f) {
  const avatar::Skeleton s = avatar::build_skeleton(avatar::Side::right);
  const avatar::JointVector q = avatar::glove_joint_angles(avatar::glove_limits(s), avatar::GloveCurls{});
  return avatar::fingertip(s, f, avatar::finger_joints(q, f));
}

std::string glove_finger(const char* finger, const std::string& port) {
  return std::string(R"({"finger": ")") + finger + R"(", "radius_m": 0.005, "stiffness_n_per_m": 200,
    "device": {"backend": "glove", "options": {"port": ")" + port + R"(", "line_timeout_s": 0.5}}})";
}

// The scripted wrist: from (0, 0, 0) to (0.03, 0.02, -0.01) m in 0.3 s, then back by 0.5 s,
// mapped 2 times larger with its y up (Rx 90 deg) to 12 cm over the table.
glm::dvec3 wrist_path(double t) {
  const glm::dvec3 far(0.03, 0.02, -0.01);
  return t <= 0.3 ? far * (t / 0.3) : t <= 0.5 ? far * (1.0 - (t - 0.3) / 0.2) : glm::dvec3(0.0);
}
const char* const kScriptedWrist = R"({"backend": "scripted", "trajectory": {"keyframes": [
    {"t_s": 0, "position_m": [0, 0, 0]}, {"t_s": 0.3, "position_m": [0.03, 0.02, -0.01]}, {"t_s": 0.5, "position_m": [0, 0, 0]}]},
    "map": {"scale": 2, "orientation": {"axis": [1, 0, 0], "angle_deg": 90}, "offset_m": [0, -0.1, 0.12]}})";

std::string scene(const std::string& wrist, const std::string& fingers, double duration_s) {
  return R"({"duration_s": )" + std::to_string(duration_s) + R"(, "objects": [{"name": "table", "shape": {"type": "plane"}}],
    "hand": {"side": "right", "synergies": 6, "wrist_from": {"device": )" + wrist + R"(}}, "fingers": [)" + fingers + "]}";
}

RunOptions options(const haptics::Registry& registry) {
  RunOptions o;
  o.compile.data_dir = GRASPSIM_DATA_DIR;
  o.registry = &registry;
  return o;
}

// Offline, the glove's index and middle on the pty, the palm on a scripted wrist device: each
// tick the glove fingers' world points are the palm's origin (the wrist's mapped point) plus the
// palm's turn (the start's: the identity) of their open tips, to 1e-12; the log holds the glove's
// two fingers and the wrist, and replaying it (the glove not opened) gives the same bits.
TEST(GloveWrist, TheGlovesTipsFollowTheWristDevicesPalm) {
  const haptics::Registry registry = program_registry();
  graspsim::test::ScratchDir dir("glove_wrist");
  const std::string log = (dir.path() / "glove_wrist.gslog").string();
  GloveStream glove("A0B0C0D0E0\n");
  const std::string text = scene(kScriptedWrist, glove_finger("index", glove.path()) + ", " + glove_finger("middle", glove.path()), 0.6);
  RunOptions record = options(registry);
  record.record_path = log;
  const RunResult a = run_scene(parse_scene(text, "glove_wrist.json", ""), record);
  const std::string commands = glove.stop();
  ASSERT_EQ(a.loop.reason, haptics::StopReason::requested) << a.loop.message;
  ASSERT_EQ(a.recording.rows(), 600u);
  const glm::dquat rx = glm::angleAxis(0.5 * 3.141592653589793, glm::dvec3(1, 0, 0));
  double worst = 0.0, travelled = 0.0;
  for (const auto& [name, finger] : {std::pair{"index", avatar::Finger::index}, std::pair{"middle", avatar::Finger::middle}}) {
    const glm::dvec3 tip = open_tip(finger);
    const int x = a.recording.column(std::string(name) + ".device_x_m");
    ASSERT_GE(x, 0);
    for (std::size_t k = 0; k < a.recording.rows(); ++k) {
      const glm::dvec3 palm = glm::dvec3(0, -0.1, 0.12) + 2.0 * (rx * wrist_path(1e-3 * static_cast<double>(k)));
      const glm::dvec3 got(a.recording.at(k, x), a.recording.at(k, x + 1), a.recording.at(k, x + 2));
      worst = std::max(worst, glm::length(got - (palm + tip)));
      travelled = std::max(travelled, glm::length(got - (glm::dvec3(0, -0.1, 0.12) + tip)));
    }
  }
  std::printf("[ measured ] glove tips off the wrist device's palm over 600 ticks: %.3g m (they travelled %.4f m); %zu command bytes\n",
              worst, travelled, commands.size());
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(travelled, 0.07);  // 2 x 3.7 cm
  EXPECT_EQ(commands.substr(commands.size() - 11), "A0B0C0D0E0\n");
  const haptics::SessionLog back = haptics::read_session_log(log);
  ASSERT_EQ(back.devices(), 3u);
  EXPECT_EQ(back.header.device_names[0], "glove:0");
  EXPECT_EQ(back.header.device_names[1], "glove:1");
  EXPECT_EQ(back.header.device_names[2], "scripted:0");
  RunOptions replay = options(registry);
  replay.replay_path = log;
  const RunResult b = run_scene(parse_scene(text, "glove_wrist.json", ""), replay);
  EXPECT_EQ(b.final_hash, a.final_hash);
  EXPECT_GT(b.replay_compared, 0u);
  EXPECT_EQ(b.replay_mismatched, 0u);
}

class GloveFalconWrist : public testing::Test {
 protected:
  void SetUp() override {
    if (!hwt::in_umockdev()) GTEST_SKIP() << "run under umockdev-wrapper (ctest does)";
  }
  hwt::UmockdevTestbed bed;
  hwt::FalconEmulator falcon{hwt::resident_falcon(hwt::lissajous_trajectory(2000).script)};
  hwt::UmockdevFalcon usb{bed, falcon, 4, 2};
  const haptics::Registry registry = program_registry();
};

double norm(const haptics::hw::FalconPacket& p) {
  return std::sqrt(double(p.values[0]) * p.values[0] + double(p.values[1]) * p.values[1] + double(p.values[2]) * p.values[2]);
}

// In real time, a Falcon as the wrist point of a glove's index: the emulated handle moves 3 cm
// up and down about z = 0.135 m of its frame, mapped so that the open index tip starts 1 cm over
// the table top and goes 2 cm under it: whenever it is 1 cm under, the proxy (radius 5 mm) held
// on the top pushes 200 N/m x 1.5 cm = 3 N or more, a brake of 750 or more, while the Falcon gets
// zero force every tick. Unplugged after 1000 commands, the loop stops with zero force on every
// device (the glove's brakes off) and its message names the wrist device, the scene's second.
TEST_F(GloveFalconWrist, UnpluggingTheWristMidRunGivesZeroForceEverywhereAndNamesIt) {
  GloveStream glove("A0B0C0D0E0\n");
  char wrist[200];
  std::snprintf(wrist, sizeof wrist, R"({"backend": "falcon", "index": 0, "map": {"offset_m": [0, -0.1, %.17g]}})",
                0.01 - 0.135 - open_tip(avatar::Finger::index).z);
  double largest_wrist_command = 0.0;
  std::thread unplug([&] {
    while (falcon.commands_received() < 1000) {
      largest_wrist_command = std::max(largest_wrist_command, norm(falcon.last_accepted_command()));
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    usb.unplug();
  });
  RunOptions o = options(registry);
  o.realtime = true;
  o.safety.watchdog_timeout_s = 0.5;  // umockdev's thread may be held off on a loaded machine
  RunResult r;
  try {
    r = run_scene(parse_scene(scene(wrist, glove_finger("index", glove.path()), 3.0), "glove_falcon.json", ""), o);
  } catch (...) {
    unplug.join();
    throw;
  }
  unplug.join();
  const std::string commands = glove.stop();
  EXPECT_EQ(r.loop.reason, haptics::StopReason::device_fault) << r.loop.message;
  EXPECT_EQ(r.loop.device, 1);  // after the one finger's
  EXPECT_NE(r.loop.message.find("falcon:0"), std::string::npos) << r.loop.message;
  EXPECT_NE(r.loop.message.find("zero force was sent to every device"), std::string::npos) << r.loop.message;
  EXPECT_GT(r.recording.rows(), 950u);
  EXPECT_LT(r.recording.rows(), 2900u);  // it stopped, well before the end
  EXPECT_EQ(largest_wrist_command, 0.0) << "the wrist device is sent no force";
  EXPECT_EQ(norm(falcon.last_attempted_command()), 0.0);
  // the index pressed (a brake of 750 or more before the fault), then every brake went off
  std::size_t pressing = 0;
  for (std::size_t at = commands.find("A0B"); at != std::string::npos; at = commands.find("A0B", at + 1))
    pressing += std::atoi(commands.c_str() + at + 3) >= 750 ? 1 : 0;
  EXPECT_GT(pressing, 100u);
  ASSERT_GE(commands.size(), 11u);
  EXPECT_EQ(commands.substr(commands.size() - 11), "A0B0C0D0E0\n");
  std::printf("[ measured ] wrist Falcon unplugged after %llu ticks (%zu glove lines braking 750 or more before): %s\n",
              static_cast<unsigned long long>(r.loop.ticks), pressing, r.loop.message.c_str());
}

// scenes/examples/glove_wrist_falcon.json as it is but for the glove's port (the pty, with a
// longer line timeout) and 1 s:
// run in real time against the emulators and recorded, its log holds the five glove fingers and
// the Falcon, and the replay of that log (no device opened) gives the same bits.
TEST_F(GloveFalconWrist, TheExampleRunsUnderTheEmulators) {
  const std::string example = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/examples/glove_wrist_falcon.json";
  GloveStream glove("A0B1024C2048D0E0\n");
  nlohmann::json doc = nlohmann::json::parse(haptics::read_regular_file(example, std::size_t{1} << 20, "the example"));
  for (auto& f : doc["fingers"]) {
    f["device"]["options"]["port"] = glove.path();
    // the emulator's thread on a loaded machine may miss 0.1 s: the glove's watchdog is not under test
    f["device"]["options"]["line_timeout_s"] = 0.5;
  }
  doc["duration_s"] = 1.0;
  graspsim::test::ScratchDir dir("glove_wrist_example");
  RunOptions o = options(registry);
  o.realtime = true;
  o.safety.watchdog_timeout_s = 0.5;
  o.record_path = (dir.path() / "example.gslog").string();
  const std::string folder = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/examples";
  const RunResult a = run_scene(parse_scene(doc.dump(), example, folder), o);
  glove.stop();
  ASSERT_EQ(a.loop.reason, haptics::StopReason::requested) << a.loop.message;
  EXPECT_EQ(a.recording.rows(), 1000u);
  EXPECT_GT(falcon.commands_received(), 950u);
  const haptics::SessionLog back = haptics::read_session_log(o.record_path);
  ASSERT_EQ(back.devices(), 6u);
  EXPECT_EQ(back.header.device_names[4], "glove:4");
  EXPECT_EQ(back.header.device_names[5], "falcon:0");
  RunOptions replay = options(registry);
  replay.replay_path = o.record_path;
  const RunResult b = run_scene(parse_scene(doc.dump(), example, folder), replay);
  EXPECT_EQ(b.final_hash, a.final_hash);
  EXPECT_GT(b.replay_compared, 0u);
  EXPECT_EQ(b.replay_mismatched, 0u);
  std::printf("[ measured ] the example, 1 s real time: %llu ticks, tick median %.1f us, p99 %.1f us; replayed to hash %016llx\n",
              static_cast<unsigned long long>(a.loop.ticks), a.times.median_us, a.times.p99_us,
              static_cast<unsigned long long>(b.final_hash));
}

}  // namespace
}  // namespace graspsim::scenes
