// Tracked-hand recordings (OpenXR joints) and the tracked_hand backend: the readers' refusals,
// interpolation of the device's joint, no allocation in read()/write().
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "haptics/file_io.hpp"
#include "haptics/registry.hpp"
#include "haptics/tracked_hand.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/scratch_dir.hpp"

namespace graspsim::haptics {
namespace {

// Two frames: every joint j at (j, 2 j, 3 j) mm at t = 0 and 10 mm further along x at t = 0.5 s.
TrackedHandRecording two_frames() {
  TrackedHandRecording r;
  r.side = "right";
  for (int f = 0; f < 2; ++f) {
    TrackedHandFrame frame;
    frame.time_s = 0.5 * f;
    for (int j = 0; j < kTrackedHandJoints; ++j) {
      frame.joints[static_cast<std::size_t>(j)].position_m = {1e-3 * j + 0.01 * f, 2e-3 * j, 3e-3 * j};
      frame.joints[static_cast<std::size_t>(j)].orientation = glm::dquat(0.8, 0.0, 0.6, 0.0);
      frame.joints[static_cast<std::size_t>(j)].radius_m = 0.008;
    }
    r.frames.push_back(frame);
  }
  return r;
}

std::string error_of(const std::string& text, bool json = false) {
  try {
    if (json) parse_tracked_hand_json(text, "rec.json");
    else parse_tracked_hand_csv(text, "rec.csv");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

// The second data line of two_frames()'s CSV with cell `column` replaced by `value`.
std::string with_cell(std::size_t column, const std::string& value) {
  std::string csv = tracked_hand_csv(two_frames());
  std::size_t line = csv.rfind('\n', csv.size() - 2) + 1, at = line;
  for (std::size_t c = 0; c < column; ++c) at = csv.find(',', at) + 1;
  const std::size_t end = std::min(csv.find(',', at), csv.find('\n', at));
  return csv.replace(at, end - at, value);
}

TEST(TrackedHandFile, JointNamesAreOpenXrsOrder) {
  EXPECT_EQ(tracked_hand_joint_name(0), "palm");
  EXPECT_EQ(tracked_hand_joint_name(1), "wrist");
  EXPECT_EQ(tracked_hand_joint("thumb_tip"), 5);
  EXPECT_EQ(tracked_hand_joint("index_tip"), 10);
  EXPECT_EQ(tracked_hand_joint("middle_intermediate"), 13);
  EXPECT_EQ(tracked_hand_joint("little_tip"), 25);
  EXPECT_EQ(tracked_hand_joint("pinky_tip"), -1);
  const std::string header = tracked_hand_csv_header();
  EXPECT_EQ(header.substr(0, 33), "t,palm_px,palm_py,palm_pz,palm_qx");
  EXPECT_EQ(header.substr(header.size() - 31), "little_tip_qw,little_tip_radius");
}

TEST(TrackedHandFile, CsvAndJsonRoundTripBitForBit) {
  const TrackedHandRecording r = two_frames();
  const TrackedHandRecording back = parse_tracked_hand_csv(tracked_hand_csv(r, 17), "rec.csv");
  ASSERT_EQ(back.frames.size(), 2u);
  EXPECT_EQ(*back.side, "right");
  EXPECT_EQ(back.frames[1].time_s, 0.5);
  EXPECT_EQ(back.frames[1].joints[25].position_m.x, r.frames[1].joints[25].position_m.x);
  EXPECT_EQ(back.frames[1].joints[25].orientation.y, 0.6);
  EXPECT_EQ(back.frames[1].joints[25].radius_m, 0.008);
  const std::string json_text =
      "{\"side\": \"left\", \"frames\": [{\"t\": 0.25, \"joints\": [" +
      [] {
        std::string j;
        for (int k = 0; k < kTrackedHandJoints; ++k) j += std::string(k ? "," : "") + "[0.1, 0.2, 0.3, 0, 0, 0, 1, 0.01]";
        return j;
      }() +
      "]}]}";
  const TrackedHandRecording js = parse_tracked_hand_json(json_text, "rec.json");
  EXPECT_EQ(*js.side, "left");
  EXPECT_EQ(js.frames[0].time_s, 0.25);
  EXPECT_EQ(js.frames[0].joints[7].position_m.z, 0.3);
  EXPECT_EQ(js.frames[0].joints[7].orientation.w, 1.0);
}

TEST(TrackedHandFile, CsvRefusalsNameTheLineFieldAndFix) {
  EXPECT_EQ(error_of(""), "rec.csv: empty; needs the header line t,palm_px,...");
  EXPECT_NE(error_of("t,x,y,z\n0,0,0,0\n").find("rec.csv:1: the first line must be the header t,palm_px"), std::string::npos);
  // the header is line 3 (two comment lines), the frames lines 4 and 5
  EXPECT_EQ(error_of(with_cell(9, "nan")), "rec.csv:5: wrist_px='nan' is not a finite number (seconds, metres, quaternion components)");
  EXPECT_EQ(error_of(with_cell(9, "1e999")), "rec.csv:5: wrist_px='1e999' is not a finite number (seconds, metres, quaternion components)");
  EXPECT_EQ(error_of(with_cell(16, "-0.001")), "rec.csv:5: wrist_radius is -0.001; a joint radius is 0 m or more");
  // (0, 0.6, 0, 0.5) has norm sqrt(0.61)
  EXPECT_NE(error_of(with_cell(7, "0.5")).find("rec.csv:5: palm's quaternion has norm 0.78102"), std::string::npos);
  EXPECT_NE(error_of(with_cell(7, "0.5")).find("; give a unit quaternion in the order qx, qy, qz, qw"), std::string::npos);
  EXPECT_EQ(error_of(with_cell(0, "0")), "rec.csv: frame 1 at 0 s does not come after the one before; times must increase");
  EXPECT_EQ(error_of(with_cell(0, "-1")), "rec.csv: frame 1 is at -1 s; times are 0 s or later");
  std::string short_line = tracked_hand_csv(two_frames());
  short_line.insert(short_line.size() - 1, ",7");
  EXPECT_EQ(error_of(short_line), "rec.csv:5: expected 209 comma-separated values, got 210");
  std::string side = tracked_hand_csv(two_frames());
  side.replace(side.find("# side: right"), 13, "# side: both!");
  EXPECT_EQ(error_of(side), "rec.csv:2: side 'both!' is unknown; use \"right\" or \"left\"");
}

TEST(TrackedHandFile, TheFrameLimitIsRefusedBeforeParsing) {
  // lines that would not parse: the count is refused first, before any frame is allocated
  std::string text = tracked_hand_csv_header() + "\n";
  for (std::size_t i = 0; i <= TrackedHandRecording::max_frames; ++i) text += "x\n";
  EXPECT_EQ(error_of(text), "rec.csv: 100001 frames, more than the limit of 100000; split the recording");
}

TEST(TrackedHandFile, JsonRefusals) {
  EXPECT_NE(error_of("{\"frames\": [], \"sides\": 1}", true).find("rec.json: unknown key \"sides\" (did you mean \"side\"?)"),
            std::string::npos);
  EXPECT_EQ(error_of("{\"frames\": []}", true), "rec.json: no frames; give at least one");
  EXPECT_EQ(error_of("{\"frames\": [{\"t\": 0, \"joints\": [[0]]}]}", true),
            "rec.json: /frames/0/joints: needs 26 arrays [px, py, pz, qx, qy, qz, qw, radius], in OpenXR's joint order");
  EXPECT_EQ(error_of("{\"frames\": [{\"joints\": []}]}", true), "rec.json: /frames/0/t: missing or not a number (seconds)");
  EXPECT_EQ(error_of("{\"side\": \"up\", \"frames\": []}", true), "rec.json: /side: side 'up' is unknown; use \"right\" or \"left\"");
  EXPECT_NE(error_of("[1,", true).find("rec.json: not valid JSON"), std::string::npos);
}

TEST(TrackedHandFile, NonRegularFilesAndUnknownExtensionsAreRefused) {
  graspsim::test::ScratchDir dir("tracked");
  const std::string folder = dir.sub("a.csv");
  std::filesystem::create_directory(folder);
  try {
    read_tracked_hand_file(folder);
    FAIL() << "a directory was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tracked-hand file '" + folder + "'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_tracked_hand_file(dir.sub("a.txt")), std::invalid_argument);
}

// The registry's tracked_hand device on a file, opened.
std::unique_ptr<Device> tracked_device(const graspsim::test::ScratchDir& dir, const std::string& joint) {
  const std::string file = dir.sub("rec.csv");
  write_whole_file(file, tracked_hand_csv(two_frames()), "test");
  auto d = default_registry().create("tracked_hand:0", {{"file", file}, {"joint", joint}});
  d->open();
  return d;
}

TEST(TrackedHandDevice, FollowsTheJointLinearlyAndHoldsTheEnds) {
  graspsim::test::ScratchDir dir("tracked");
  auto d = tracked_device(dir, "index_tip");  // joint 10: (10, 20, 30) mm, then 10 mm along x
  EXPECT_FALSE(d->limits().has_force_output);
  DeviceSample s;
  ASSERT_EQ(d->read(s), DeviceStatus::ok);  // tick 0: the first frame
  EXPECT_DOUBLE_EQ(s.position_m.x, 0.01);
  EXPECT_DOUBLE_EQ(s.position_m.z, 0.03);
  for (int k = 1; k < 250; ++k) d->read(s);  // tick 249 (t = 0.249 s): 249/500 of the way
  EXPECT_NEAR(s.position_m.x, 0.01 + 0.01 * 0.498, 1e-15);
  EXPECT_DOUBLE_EQ(s.position_m.y, 0.02);
  EXPECT_NEAR(s.velocity_m_per_s.x, 0.02, 1e-15);  // 10 mm in 0.5 s
  for (int k = 250; k < 700; ++k) d->read(s);  // past the end: holds the last frame, still
  EXPECT_DOUBLE_EQ(s.position_m.x, 0.02);
  EXPECT_DOUBLE_EQ(s.position_m.y, 0.02);
  EXPECT_EQ(s.velocity_m_per_s, glm::dvec3(0.0));
  EXPECT_EQ(s.sequence, 699u);
}

TEST(TrackedHandDevice, ReadAndWriteAllocateNothing) {
  graspsim::test::ScratchDir dir("tracked");
  auto d = tracked_device(dir, "thumb_tip");
  DeviceSample s;
  const graspsim::test::AllocationScope scope;
  for (int k = 0; k < 1000; ++k) {
    d->read(s);
    d->write(DeviceCommand{{0.1, 0.0, 0.0}});
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(s.sequence, 999u);
}

TEST(TrackedHandDevice, OptionsAreCheckedWithOneLineErrors) {
  graspsim::test::ScratchDir dir("tracked");
  const std::string file = dir.sub("rec.csv");
  write_whole_file(file, tracked_hand_csv(two_frames()), "test");
  const Registry r = default_registry();
  const auto message = [&](const DeviceOptions& o) {
    try {
      r.create("tracked_hand:0", o);
    } catch (const DeviceError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"file", file}, {"joint", "index_tip"}, {"jiont", "x"}}).find("unknown option 'jiont'"), std::string::npos);
  EXPECT_EQ(message({{"joint", "index_tip"}}),
            "tracked_hand:0: tracked_hand needs the recording, option file=PATH (a .csv or .json of OpenXR hand joints)");
  EXPECT_NE(message({{"file", file}, {"joint", "pinky_tip"}}).find("tracked_hand:0: option joint='pinky_tip' is not a tracked joint"),
            std::string::npos);
  EXPECT_NE(message({{"file", dir.sub("none.csv")}, {"joint", "index_tip"}}).find("tracked_hand:0: tracked-hand file '"),
            std::string::npos);
}

TEST(TrackedHandDevice, SavedStateRestoresTheSameSamples) {
  graspsim::test::ScratchDir dir("tracked");
  auto d = tracked_device(dir, "wrist");
  DeviceSample s, again;
  for (int k = 0; k < 100; ++k) d->read(s);
  std::vector<std::uint8_t> state;
  ASSERT_TRUE(d->save_state(state));
  d->read(s);
  ASSERT_TRUE(d->restore_state(state));
  d->read(again);
  EXPECT_EQ(again.position_m, s.position_m);
  EXPECT_EQ(again.sequence, s.sequence);
}

}  // namespace
}  // namespace graspsim::haptics
