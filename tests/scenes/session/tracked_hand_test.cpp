// A scene's fingers on recorded hand tracking: each tracked_hand device is its joint of the
// recording over time (interpolated between frames), mapped into the world, and a free proxy
// sits on it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "haptics/tracked_hand.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/session/run.hpp"
#include "tests/scenes/session/offline_options.hpp"
#include "tests/support/scratch_dir.hpp"

namespace graspsim::scenes {
namespace {

double column(const RunResult& r, std::size_t row, const std::string& name) {
  const int c = r.recording.column(name);
  EXPECT_GE(c, 0) << name;
  return r.recording.at(row, static_cast<std::size_t>(c));
}

// The recorded joint at t, linear between frames (what the device must give).
glm::dvec3 recorded(const haptics::TrackedHandRecording& rec, int joint, double t) {
  const auto& f = rec.frames;
  std::size_t i = 1;
  while (i < f.size() && f[i].time_s <= t) ++i;
  if (i == f.size()) return f.back().joints[static_cast<std::size_t>(joint)].position_m;
  const double u = (t - f[i - 1].time_s) / (f[i].time_s - f[i - 1].time_s);
  const glm::dvec3 a = f[i - 1].joints[static_cast<std::size_t>(joint)].position_m, b = f[i].joints[static_cast<std::size_t>(joint)].position_m;
  return a + (b - a) * u;
}

TEST(TrackedHandScene, TheTrackedFingertipsAreTheDevicePoints) {
  graspsim::test::ScratchDir dir("tracked_scene");
  const std::string example = std::string(GRASPSIM_SOURCE_DIR) + "/scenes/examples/tracked/grasp_and_turn.csv";
  std::filesystem::copy_file(example, dir.path() / "rec.csv");
  const haptics::TrackedHandRecording rec = haptics::read_tracked_hand_file(example);
  // the tracking space's origin put 1 m below the world's: the recorded hand is about 1 m up
  const SceneDescription s = parse_scene(R"({
    "duration_s": 0.5, "gravity_m_per_s2": [0, 0, 0], "objects": [],
    "fingers": [
      {"finger": "thumb", "radius_m": 0.0, "device": {"backend": "tracked_hand", "options": {"file": "rec.csv", "joint": "thumb_tip"},
       "map": {"offset_m": [0, -1, 0]}}},
      {"finger": "index", "radius_m": 0.0, "device": {"backend": "tracked_hand", "options": {"file": "rec.csv", "joint": "index_tip"},
       "map": {"offset_m": [0, -1, 0]}}}]})",
                                         (dir.path() / "scene.json").string(), dir.str());
  const RunResult r = run_scene(s, test::offline());
  ASSERT_EQ(r.recording.rows(), 500u);
  double worst = 0.0;
  for (std::size_t k = 0; k < 500; k += 7) {
    for (const auto& [finger, joint] : {std::pair<std::string, int>{"thumb", 5}, {"index", 10}}) {
      const glm::dvec3 want = recorded(rec, joint, 1e-3 * static_cast<double>(k)) + glm::dvec3(0, -1, 0);
      const glm::dvec3 got(column(r, k, finger + ".device_x_m"), column(r, k, finger + ".device_y_m"), column(r, k, finger + ".device_z_m"));
      worst = std::max(worst, glm::length(got - want));
      EXPECT_EQ(column(r, k, finger + ".proxy_x_m"), got.x);  // nothing to touch: the proxy is on its device point
    }
  }
  EXPECT_LT(worst, 1e-12);
  // the recorded grasp closes: thumb and index tips 61.6 mm apart at 0 s, 57.0 mm at 0.5 s
  const auto tip = [&](const std::string& f, std::size_t k) {
    return glm::dvec3(column(r, k, f + ".device_x_m"), column(r, k, f + ".device_y_m"), column(r, k, f + ".device_z_m"));
  };
  EXPECT_GT(glm::length(tip("thumb", 0) - tip("index", 0)) - glm::length(tip("thumb", 499) - tip("index", 499)), 3e-3);
}

TEST(TrackedHandScene, AnUnknownOptionIsOneLine) {
  graspsim::test::ScratchDir dir("tracked_scene");
  std::filesystem::copy_file(std::string(GRASPSIM_SOURCE_DIR) + "/scenes/examples/tracked/grasp_and_turn.csv", dir.path() / "rec.csv");
  const SceneDescription s = parse_scene(R"({"duration_s": 0.01, "objects": [],
    "fingers": [{"finger": "index", "device": {"backend": "tracked_hand", "options": {"file": "rec.csv", "joint": "index_tip", "loop": true}}}]})",
                                         (dir.path() / "scene.json").string(), dir.str());
  try {
    run_scene(s, test::offline());
    FAIL() << "an unknown option ran";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unknown option 'loop' for backend tracked_hand"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace graspsim::scenes
