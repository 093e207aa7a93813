// A scene's "wrist_from": {"tracked_hand": FILE}: the recording's wrist joint sets the avatar's
// palm each tick, before the controller's update, and the controller does not move it; the
// fingertip error against the tracked tips is hand evaluate --tracked's for the same n_z.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "avatar/evaluation.hpp"
#include "avatar/synergies.hpp"
#include "avatar/tracked_posture.hpp"
#include "haptics/file_io.hpp"
#include "haptics/tracked_hand.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/session/run.hpp"
#include "tests/scenes/session/offline_options.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/scratch_dir.hpp"

namespace graspsim::scenes {
namespace {

const std::string kExample = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/examples/tracked/grasp_and_turn.csv";
constexpr const char* kTips[] = {"thumb_tip", "index_tip", "middle_tip", "ring_tip", "little_tip"};
constexpr const char* kFingers[] = {"thumb", "index", "middle", "ring", "pinky"};

// Five haptic fingers on the recording's tips and the palm on its wrist, all through `map`.
std::string tracked_scene(const std::string& file, double duration_s, int synergies, const std::string& map) {
  std::string fingers;
  for (int f = 0; f < 5; ++f) {
    fingers += std::string(f ? "," : "") + R"({"finger": ")" + kFingers[f] + R"(", "radius_m": 0.0, "device": {"backend": "tracked_hand",
      "options": {"file": ")" + file + R"(", "joint": ")" + kTips[f] + R"("}, "map": )" + map + "}}";
  }
  return R"({"duration_s": )" + std::to_string(duration_s) + R"(, "gravity_m_per_s2": [0, 0, 0], "objects": [],
    "hand": {"side": "right", "synergies": )" + std::to_string(synergies) + R"(, "wrist_from": {"tracked_hand": ")" + file +
         R"(", "map": )" + map + R"(}}, "fingers": [)" + fingers + "]}";
}

double angle_between(const glm::dquat& a, const glm::dquat& b) {
  return 2.0 * std::asin(std::min(1.0, glm::length(glm::dvec3((glm::conjugate(a) * b).x, (glm::conjugate(a) * b).y, (glm::conjugate(a) * b).z))));
}

// The example recording (30 Hz) in a Z-up world (OpenXR's +Y up turned onto +Z, its origin
// 0.9 m down): after every tick the palm is the tracked wrist's palm frame, linear in position
// and slerped in angle between frames, exactly it at a frame's time; the controller never moved
// it; and the tick allocates nothing.
TEST(TrackedWrist, ThePalmIsTheTrackedWristEveryTick) {
  graspsim::test::ScratchDir dir("tracked_wrist");
  std::filesystem::copy_file(kExample, dir.path() / "rec.csv");
  const std::string map = R"({"orientation": {"axis": [1, 0, 0], "angle_deg": 90}, "offset_m": [-0.15, -0.3, -0.9]})";
  const SceneDescription s = parse_scene(tracked_scene("rec.csv", 2.0, 6, map), (dir.path() / "scene.json").string(), dir.str());
  const std::unique_ptr<SessionModel> model = compile_session(s, test::offline().compile);
  ASSERT_TRUE(model->wrist_track.has_value());
  EXPECT_EQ(model->hand->gains.wrist_gain_m_per_n, 0.0);
  const haptics::TrackedHandRecording rec = haptics::read_tracked_hand_file(kExample);
  const glm::dquat turn = glm::angleAxis(0.5 * 3.141592653589793, glm::dvec3(1, 0, 0));
  const auto palm_of_frame = [&](std::size_t i) {
    const haptics::TrackedJointSample& w = rec.frames[i].joints[1];
    return avatar::palm_of_tracked_wrist({glm::dvec3(-0.15, -0.3, -0.9) + turn * w.position_m, turn * w.orientation});
  };
  SessionState state(*model);
  Recording recording = make_recording(*model);
  SnapshotBuffer snapshots;
  size_snapshots(*model, snapshots);
  double worst_position = 0.0, worst_angle = 0.0, worst_at_frames = 0.0;
  std::size_t at_warm = 0, at_end = 0;
  test::drive_offline(*model, state, recording, snapshots, [&](std::uint64_t k, bool before) {
    if (before && k == 20) at_warm = graspsim::test::allocation_count();
    if (before) return;
    if (k == model->ticks - 1) at_end = graspsim::test::allocation_count();
    const double t = 1e-3 * static_cast<double>(k);
    const avatar::Pose got = avatar::wrist_pose(*model->hand, state.hand);
    const avatar::Pose set = model->wrist_track->at(t);
    // the controller's update ran after the palm was set and did not move it (k_w = k_r = 0)
    EXPECT_EQ(got.position_m, set.position_m) << "tick " << k;
    std::size_t i = 1;
    while (i < rec.frames.size() && rec.frames[i].time_s <= t) ++i;
    const double u = i == rec.frames.size() ? 0.0 : (t - rec.frames[i - 1].time_s) / (rec.frames[i].time_s - rec.frames[i - 1].time_s);
    const avatar::Pose a = palm_of_frame(i - 1), b = palm_of_frame(std::min(i, rec.frames.size() - 1));
    worst_position = std::max(worst_position, glm::length(got.position_m - (a.position_m + u * (b.position_m - a.position_m))));
    // slerp: the angle from the frame before is u times the angle between the two frames, about one axis
    worst_angle = std::max({worst_angle, std::abs(angle_between(a.orientation, got.orientation) - u * angle_between(a.orientation, b.orientation)),
                            std::abs(angle_between(got.orientation, b.orientation) - (1.0 - u) * angle_between(a.orientation, b.orientation))});
    if (k % 100 == 0) {  // every third frame falls on a tick (30 Hz, 1 ms)
      worst_at_frames = std::max({worst_at_frames, glm::length(got.position_m - a.position_m), angle_between(got.orientation, a.orientation)});
    }
  });
  std::printf("[ measured ] palm off the tracked wrist over 2000 ticks: %.3g m, %.3g rad; at the frames' ticks %.3g\n", worst_position,
              worst_angle, worst_at_frames);
  EXPECT_LT(worst_position, 1e-12);
  EXPECT_LT(worst_angle, 1e-9);
  EXPECT_LT(worst_at_frames, 1e-9);
  EXPECT_EQ(at_end - at_warm, 0u) << "allocations in the ticks";
  // the recording turns the wrist 35 deg about the forearm over the 2 s: the palm went with it
  EXPECT_NEAR(angle_between(palm_of_frame(0).orientation, avatar::wrist_pose(*model->hand, state.hand).orientation), 35.0 * 3.141592653589793 / 180.0, 1e-5);
}

// A 1 kHz recording (every tick a frame), made from the avatar's own hand closing while its wrist
// moves and turns: the session's fingertip errors against the tracked tips, median and max over
// the ticks, are hand evaluate --tracked's controller row with one tick per frame: the same
// computation (the same palm placement, targets and updates).
TEST(TrackedWrist, FingertipErrorsAreHandEvaluateTracked) {
  graspsim::test::ScratchDir dir("tracked_wrist");
  const std::string data_path = std::string(GRASPSIM_DATA_DIR) + "/hand/santello_synergies.csv";
  const avatar::SynergyData data =
      avatar::parse_synergy_csv(haptics::read_regular_file(data_path, std::size_t{1} << 20, "synergies"), data_path);
  const avatar::HandModel reader = avatar::build_hand_model(avatar::Side::right, 15, data);
  haptics::TrackedHandRecording rec;
  rec.side = "right";
  std::vector<avatar::TrackedJoints> frames;
  constexpr int kTicks = 400;
  for (int i = 0; i <= kTicks; ++i) {
    const double u = i / static_cast<double>(kTicks);
    avatar::SynergyVector z = avatar::SynergyVector::Zero(15);
    z[0] = 0.8 * u;
    z[3] = -0.5 * u;
    z[9] = 0.3 * u;  // off the first synergies: the small n_z leave an error
    const avatar::Pose palm{{0.02 * u, 0.01 * u, 0.3 - 0.02 * u}, glm::angleAxis(0.6 * u, glm::normalize(glm::dvec3(0.2, 1.0, 0.1)))};
    frames.push_back(avatar::tracked_joints_of_posture(reader, palm, avatar::synergy_posture(reader, z)));
    haptics::TrackedHandFrame f;
    f.time_s = 1e-3 * i;
    for (std::size_t j = 0; j < f.joints.size(); ++j) f.joints[j] = {frames.back().pose[j].position_m, frames.back().pose[j].orientation, frames.back().radius_m[j]};
    rec.frames.push_back(f);
  }
  haptics::write_whole_file(dir.sub("rec.csv"), haptics::tracked_hand_csv(rec, 17), "recording");
  // what the session read back is what evaluate reads
  const haptics::TrackedHandRecording back = haptics::read_tracked_hand_file(dir.sub("rec.csv"));
  for (std::size_t i = 0; i < frames.size(); ++i)
    for (std::size_t j = 0; j < frames[i].pose.size(); ++j) frames[i].pose[j] = {back.frames[i].joints[j].position_m, back.frames[i].joints[j].orientation};
  double worst = 0.0;
  for (const int n_z : {2, 6}) {
    const SceneDescription s = parse_scene(tracked_scene("rec.csv", kTicks * 1e-3, n_z, "{}"), dir.sub("scene.json"), dir.str());
    const std::unique_ptr<SessionModel> model = compile_session(s, test::offline().compile);
    SessionState state(*model);
    Recording recording = make_recording(*model);
    SnapshotBuffer snapshots;
    size_snapshots(*model, snapshots);
    std::array<std::vector<double>, 5> errors;
    test::drive_offline(*model, state, recording, snapshots, [&](std::uint64_t k, bool before) {
      if (before) return;
      for (avatar::Finger f : avatar::kAllFingers) {
        const glm::dvec3 tracked = frames[k].pose[static_cast<std::size_t>(avatar::tracked_tip(f))].position_m;
        errors[static_cast<std::size_t>(f)].push_back(glm::length(avatar::world_fingertip(*model->hand, state.hand, f) - tracked));
      }
    });
    const avatar::TrackedEvaluation e =
        avatar::evaluate_tracked_hand(avatar::Side::right, data, std::span(frames).first(kTicks), 1);
    const avatar::FingerErrors& want = e.rows[static_cast<std::size_t>(n_z - 1)].controller;
    for (std::size_t f = 0; f < 5; ++f) {
      std::sort(errors[f].begin(), errors[f].end());
      ASSERT_EQ(errors[f].size(), static_cast<std::size_t>(kTicks));
      const double median = errors[f][static_cast<std::size_t>(0.5 * (kTicks - 1) + 0.5)], max = errors[f].back();
      std::printf("[ measured ] n_z %d %-6s session %.6f / %.6f mm, hand evaluate --tracked %.6f / %.6f mm\n", n_z, kFingers[f],
                  median * 1e3, max * 1e3, want.median_m[f] * 1e3, want.max_m[f] * 1e3);
      worst = std::max({worst, std::abs(median - want.median_m[f]), std::abs(max - want.max_m[f])});
      EXPECT_NEAR(median, want.median_m[f], 1e-12) << kFingers[f];
      EXPECT_NEAR(max, want.max_m[f], 1e-12) << kFingers[f];
      EXPECT_GT(max, 1e-4) << kFingers[f];  // a real error to compare: the tips move faster than the controller settles
    }
  }
  std::printf("[ measured ] largest difference session - hand evaluate --tracked: %.3g m\n", worst);
}

// Each mistake is one line naming the place and the fix.
TEST(TrackedWrist, MistakesAreOneLine) {
  graspsim::test::ScratchDir dir("tracked_wrist");
  std::filesystem::copy_file(kExample, dir.path() / "rec.csv");
  const auto refused = [&](const std::string& hand, const std::string& want) {
    const std::string text = R"({"duration_s": 0.01, "objects": [], "hand": )" + hand +
                             R"(, "fingers": [{"finger": "index", "device": {"backend": "scripted", "trajectory": "press"}}]})";
    try {
      parse_scene(text, (dir.path() / "scene.json").string(), dir.str());
      ADD_FAILURE() << "accepted: " << hand;
    } catch (const std::exception& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(want), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  };
  refused(R"({"side": "right", "wrist_from": {"tracked_hand": "rec.csv", "device": "falcon"}})", "device");
  refused(R"({"side": "right", "wrist_from": {"map": {}}})", "tracked_hand");
  refused(R"({"side": "right", "wrist_from": {"tracked_hand": "missing.csv"}})", "missing.csv");
  refused(R"({"side": "left", "wrist_from": {"tracked_hand": "rec.csv"}})", "records a right hand but the scene's hand is left");
  refused(R"({"side": "right", "wrist_from": {"tracked_hand": "rec.csv"}, "gains": {"wrist_gain_m_per_n": 0.004}})", "remove \"gains\"");
  refused(R"({"side": "right", "wrist_from": {"tracked_hand": "rec.csv"}, "wrist": {"rotation_gain_rad_per_n_m": 0.3}})", "remove \"wrist\"");
  refused(R"({"side": "right", "wrist_from": {"tracked_hand": "rec.csv"}, "start": {"wrist": {"position_m": [0, 0, 0]}}})", "remove \"start\"");
  refused(R"({"side": "right", "wrist_from": {"tracked_hand": "rec.csv", "map": {"force_scale": 2}}})", "force_scale");
}

}  // namespace
}  // namespace graspsim::scenes
