// A body whose motion diverges is a fault the session reports (issue 27): zero force to every
// device from that tick, a status and words naming the body, never a run that ends as asked.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "haptics/registry.hpp"
#include "scenes/session/run.hpp"
#include "scenes/format/scene_loader.hpp"
#include "tests/scenes/session/offline_options.hpp"

namespace graspsim::scenes {
namespace {

using test::offline;

// A 100 g "rocket" pushed by 1500 N gains 15 m/s a tick (no gravity): 90 m/s after 6 steps, 105
// after 7, so the tick of index 6 is the first past kDivergedSpeed. A finger pressed 1 mm into a
// static block feels k * 1 mm = 1 N until then, and nothing from then on.
constexpr const char* kRocket = R"({
  "duration_s": 0.05, "gravity_m_per_s2": [0, 0, 0],
  "objects": [
    {"name": "block", "motion": "static", "shape": {"type": "box", "half_extents_m": [0.05, 0.05, 0.05]},
     "pose": {"position_m": [0, 0, -0.05]}},
    {"name": "rocket", "shape": {"type": "sphere", "radius_m": 0.01}, "mass_kg": 0.1,
     "pose": {"position_m": [1, 0, 0.5]}}],
  "forces": [{"object": "rocket", "start_s": 0, "end_s": 1, "force_n": [1500, 0, 0]}],
  "fingers": [{"finger": "index", "radius_m": 0.0, "stiffness_n_per_m": 1000, "device": {"backend": "scripted",
    "trajectory": "still"}}]})";

TEST(Divergence, AFastBodyIsAFaultNamingItWithZeroForce) {
  SceneDescription s = parse_scene(kRocket, "rocket.json", "");
  const std::unique_ptr<SessionModel> model = compile_session(std::move(s), offline().compile);
  EXPECT_EQ(model->diverged_speed_m_per_s, kDivergedSpeed);
  SessionState state(*model);
  Recording recording = make_recording(*model);
  SnapshotBuffer snapshots;
  size_snapshots(*model, snapshots);
  haptics::DeviceSample sample[1];
  haptics::DeviceCommand command[1];
  sample[0].position_m = {0.0, 0.0, 0.01};  // placed 1 cm above the block
  ASSERT_EQ(tick(*model, state, sample, command, recording, snapshots), SessionStatus::ok);
  sample[0].position_m = {0.0, 0.0, -0.001};  // then 1 mm into it
  for (int k = 1; k < 6; ++k) {
    ASSERT_EQ(tick(*model, state, sample, command, recording, snapshots), SessionStatus::ok) << "tick " << k;
    EXPECT_NEAR(command[0].force_n[2], 1.0, 1e-6);
  }
  EXPECT_EQ(tick(*model, state, sample, command, recording, snapshots), SessionStatus::body_diverged);
  EXPECT_EQ(state.diverged.object, 1u);
  EXPECT_NEAR(state.diverged.speed_m_per_s, 105.0, 1e-9);
  EXPECT_EQ(state.diverged.tick, 6u);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(command[0].force_n[a], 0.0);
  const std::string why = explain_status(*model, state);
  EXPECT_NE(why.find("object 1 (\"rocket\") diverged"), std::string::npos) << why;
  EXPECT_NE(why.find("105 m/s at tick 6"), std::string::npos) << why;
  EXPECT_NE(why.find("zero force"), std::string::npos) << why;
  // and it stays: the next tick feels nothing either
  EXPECT_EQ(tick(*model, state, sample, command, recording, snapshots), SessionStatus::body_diverged);
  EXPECT_EQ(command[0].force_n[2], 0.0);
  // a reset clears it
  reset_session(*model, state);
  EXPECT_EQ(state.status, SessionStatus::ok);
}

// A run of it stops early with the words, not "as requested".
TEST(Divergence, ARunOfItStopsEarlyNamingTheBody) {
  const RunResult r = run_scene(parse_scene(kRocket, "rocket.json", ""), offline());
  EXPECT_NE(r.session_error.find("(\"rocket\") diverged"), std::string::npos) << r.session_error;
  EXPECT_LT(r.recording.rows(), 50u);
}

// A scene may start a body fast: a ball thrown at 150 m/s is no fault (twice its start speed on
// top of kDivergedSpeed is the bound), and coasts the whole run.
TEST(Divergence, ABodyStartedFastIsNoFault) {
  const RunResult r = run_scene(parse_scene(R"({
    "duration_s": 0.05, "gravity_m_per_s2": [0, 0, -9.81],
    "objects": [{"name": "shot", "shape": {"type": "sphere", "radius_m": 0.01}, "mass_kg": 0.01,
                 "pose": {"position_m": [0, 0, 1]}, "velocity_m_per_s": [150, 0, 0]}]})",
                                            "shot.json", ""),
                                offline());
  EXPECT_EQ(r.session_error, "");
  EXPECT_EQ(r.recording.rows(), 50u);
}

}  // namespace
}  // namespace graspsim::scenes
