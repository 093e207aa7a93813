// The session of the combined tick: device maps and clutches, scheduled forces against the exact
// discrete answer, no allocation over a whole grasp, the same bits on every run, and a recorded
// session replayed to the bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <unistd.h>

#include <glm/geometric.hpp>

#include "haptics/loop.hpp"
#include "haptics/registry.hpp"
#include "haptics/trajectory.hpp"
#include "scenes/format/default_scene.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/session/outputs.hpp"
#include "scenes/format/quantities.hpp"
#include "scenes/session/run.hpp"
#include "scenes/format/scene_loader.hpp"
#include "tests/scenes/session/offline_options.hpp"
#include "tests/support/alloc_counter.hpp"

namespace graspsim::scenes {
namespace {

using test::offline;

double column(const RunResult& r, std::size_t row, const std::string& name) {
  const int c = r.recording.column(name);
  EXPECT_GE(c, 0) << name;
  return r.recording.at(row, static_cast<std::size_t>(c));
}

// A device held at (0.01, 0, 0) in its frame, mapped with scale 2, 90 degrees about z and an
// offset: its world point is offset + 2 Rz(90) (0.01, 0, 0) = (0, 0.02, 0.5) + offset.
TEST(Session, DeviceMapsPlaceTheDevicePointInTheWorld) {
  const SceneDescription s = parse_scene(R"({
    "duration_s": 0.01, "gravity_m_per_s2": [0, 0, 0], "objects": [],
    "fingers": [{"finger": "index", "radius_m": 0.0, "device": {"backend": "scripted",
      "trajectory": {"keyframes": [{"t_s": 0, "position_m": [0.01, 0, 0]}]},
      "map": {"scale": 2, "orientation": {"axis": [0, 0, 1], "angle_deg": 90}, "offset_m": [0.1, 0, 0.5]}}}]})",
                                         "map.json", "");
  const RunResult r = run_scene(s, offline());
  ASSERT_EQ(r.recording.rows(), 10u);
  EXPECT_NEAR(column(r, 5, "index.device_x_m"), 0.1, 1e-15);
  EXPECT_NEAR(column(r, 5, "index.device_y_m"), 0.02, 1e-15);
  EXPECT_NEAR(column(r, 5, "index.device_z_m"), 0.5, 1e-15);
  // a free proxy sits on its device point
  EXPECT_EQ(column(r, 5, "index.proxy_y_m"), column(r, 5, "index.device_y_m"));
}

// A finger pressed 1 mm into a static box's top feels k * 1 mm = 1 N up in the world; its device
// frame is the world turned 90 degrees about x, so the command is (0, 1, 0) N there, times the
// force scale 0.5.
TEST(Session, ForcesGoBackIntoEachDeviceFrame) {
  SceneDescription s = parse_scene(R"({
    "duration_s": 0.05, "gravity_m_per_s2": [0, 0, 0],
    "objects": [{"name": "block", "motion": "static", "shape": {"type": "box", "half_extents_m": [0.05, 0.05, 0.05]},
                 "pose": {"position_m": [0, 0, -0.05]}}],
    "fingers": [{"finger": "index", "radius_m": 0.0, "stiffness_n_per_m": 1000, "device": {"backend": "scripted",
      "trajectory": "still", "map": {"orientation": {"axis": [1, 0, 0], "angle_deg": 90}, "force_scale": 0.5}}}]})",
                                   "frames.json", "");
  const std::unique_ptr<SessionModel> model = compile_session(std::move(s), offline().compile);
  SessionState state(*model);
  Recording recording = make_recording(*model);
  SnapshotBuffer snapshots;
  size_snapshots(*model, snapshots);
  haptics::DeviceSample sample[1];
  haptics::DeviceCommand command[1];
  sample[0].position_m = {0.0, 0.01, 0.0};  // 1 cm above the top, in the world
  ASSERT_EQ(tick(*model, state, sample, command, recording, snapshots), SessionStatus::ok);
  EXPECT_NEAR(state.device_points_m[0].z, 0.01, 1e-17);
  sample[0].position_m = {0.0, -0.001, 0.0};  // 1 mm into it
  ASSERT_EQ(tick(*model, state, sample, command, recording, snapshots), SessionStatus::ok);
  const contact::ProxyRecord& rec = state.contact.proxies[0].record;
  ASSERT_TRUE(rec.in_contact);
  // k (x_p - x_d) with the proxy on the top, a skin of 1e-10 m above it
  EXPECT_NEAR(rec.force_n.z, 1000.0 * (0.001 + 1e-10), 1e-12);
  EXPECT_NEAR(command[0].force_n[0], 0.0, 1e-12);
  EXPECT_NEAR(command[0].force_n[1], 0.5 * 1000.0 * (0.001 + 1e-10), 1e-12);
  EXPECT_NEAR(command[0].force_n[2], 0.0, 1e-12);
}

// A scheduled force on a free sphere in zero gravity: semi-implicit Euler gives exactly
// v_n = n F dt / m and x_n = x_0 + dt^2 F / m n (n + 1) / 2 (nothing else acts on it).
TEST(Session, ScheduledForcesMatchTheDiscreteAnswer) {
  const SceneDescription s = parse_scene(R"({
    "duration_s": 0.2, "gravity_m_per_s2": [0, 0, 0],
    "objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}, "mass_kg": 0.5, "pose": {"position_m": [0, 0, 1]}}],
    "fingers": [{"finger": "index", "device": {"backend": "scripted", "trajectory": "still"}}],
    "forces": [{"object": "ball", "start_s": 0.0, "end_s": 0.1, "force_n": [2, 0, 0]}]})",
                                         "force.json", "");
  const RunResult r = run_scene(s, offline());
  // row k holds the pose at the start of tick k, after k steps; the force acts on ticks 0..99
  for (const std::size_t k : {10u, 50u, 100u}) {
    const double n = static_cast<double>(k);
    EXPECT_NEAR(column(r, k, "ball.x_m"), 1e-6 * 2.0 / 0.5 * n * (n + 1.0) / 2.0, 1e-15) << k;
  }
  // after the force ends the ball coasts at 100 * 2 * 1e-3 / 0.5 = 0.4 m/s
  const double x150 = column(r, 150, "ball.x_m"), x199 = column(r, 199, "ball.x_m");
  EXPECT_NEAR((x199 - x150) / 0.049, 0.4, 1e-12);
}

// A scheduled force whose magnitude ramps from 0 to 1 over its first 0.1 s (keyframes), then holds:
// the same semi-implicit Euler sum with F_k = 2 min(10 t_k, 1) on tick k, t_k = k dt.
TEST(Session, RampedForcesMatchTheDiscreteAnswer) {
  const SceneDescription s = parse_scene(R"({
    "duration_s": 0.2, "gravity_m_per_s2": [0, 0, 0],
    "objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}, "mass_kg": 0.5, "pose": {"position_m": [0, 0, 1]}}],
    "forces": [{"object": "ball", "start_s": 0.0, "end_s": 0.15, "force_n": [2, 0, 0],
                "ramp": [{"t_s": 0, "scale": 0}, {"t_s": 0.1, "scale": 1}]}]})",
                                         "ramp.json", "");
  const RunResult r = run_scene(s, offline());
  double v = 0.0, x = 0.0;
  for (std::size_t k = 0; k < 199; ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    const double f = t < 0.15 ? 2.0 * std::min(10.0 * t, 1.0) : 0.0;
    v += f * 1e-3 / 0.5;
    x += v * 1e-3;
    if (k % 25 == 24) {
      EXPECT_NEAR(column(r, k + 1, "ball.x_m"), x, 1e-15) << k;
    }
  }
  // the discrete impulse: 2 * 10 dt^2 (0 + 1 + ... + 99) on the ramp and 2 * 50 dt on the hold,
  // 0.099 + 0.1 N s (the continuous ramp gives 0.1 + 0.1), so the ball leaves at 0.199 / 0.5 m/s
  EXPECT_NEAR(v, 0.398, 1e-12);
  EXPECT_THROW(parse_scene(R"({"objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}],
    "forces": [{"object": "ball", "start_s": 0, "end_s": 1, "force_n": [1, 0, 0],
                "ramp": [{"t_s": 0.5, "scale": 0}, {"t_s": 0.5, "scale": 1}]}]})", "bad.json", ""), SceneError);
}

// A scene of objects alone runs too: a box dropped 5 cm comes to rest on the table at its half
// height, within sim's penetration slop (2e-4 m).
TEST(Session, ObjectsRunAloneWithoutFingers) {
  const SceneDescription s = parse_scene(R"({"duration_s": 1.0,
    "objects": [{"name": "table", "shape": {"type": "plane"}},
                {"name": "box", "shape": {"type": "box", "half_extents_m": [0.02, 0.02, 0.02]}, "mass_kg": 0.1,
                 "pose": {"position_m": [0, 0, 0.07]}}]})",
                                         "drop.json", "");
  const RunResult r = run_scene(s, offline());
  ASSERT_EQ(r.recording.rows(), 1000u);
  const double z = column(r, 999, "box.z_m");
  EXPECT_LE(z, 0.02 + 1e-9);
  EXPECT_GE(z, 0.02 - 2e-4);
  EXPECT_EQ(r.loop.reason, haptics::StopReason::requested);
}

// While its clutch button is held, moving the device does not move its world point; after release
// the point moves with the device again, offset by how far the device moved while held: from
// tick 100 (0.01 m) to tick 199 (0.01 + 0.02 * 0.99 m), the last tick with the button down.
TEST(Session, AClutchRecentresTheWorkspace) {
  const SceneDescription s = parse_scene(R"({
    "duration_s": 0.4, "gravity_m_per_s2": [0, 0, 0], "objects": [],
    "fingers": [{"finger": "thumb", "radius_m": 0, "device": {"backend": "scripted", "clutch_button": 1,
      "trajectory": {"keyframes": [{"t_s": 0, "position_m": [0, 0, 0]}, {"t_s": 0.1, "position_m": [0.01, 0, 0], "buttons": 2},
                                   {"t_s": 0.2, "position_m": [0.03, 0, 0]}, {"t_s": 0.3, "position_m": [0.04, 0, 0]}]}}}]})",
                                         "clutch.json", "");
  const RunResult r = run_scene(s, offline());
  const auto x = [&](std::size_t row) { return column(r, row, "thumb.device_x_m"); };
  EXPECT_NEAR(x(50), 0.005, 1e-15);          // before the clutch: the device's own point
  EXPECT_NEAR(x(150), 0.01, 1e-15);          // held from 0.1 s: frozen where it was
  EXPECT_NEAR(x(199), 0.01, 1e-15);
  const double behind = 0.02 * 0.99;
  EXPECT_NEAR(x(250), 0.035 - behind, 1e-15);  // released at 0.2 s: moves again, 19.8 mm behind
  EXPECT_NEAR(x(399), 0.04 - behind, 1e-15);
}

SceneDescription paper_demo() { return parse_scene(default_scene_json(true), "<paper demo>", ""); }

// The whole pinch, lift and hold of the default scene, through the haptic loop: after the first
// ticks, nothing allocates (the loop, the devices, contact, the hand, sim, the recording with
// recorded object contacts, a scheduled force with a ramp of keyframes).
void expect_no_allocation_after_warm_up(bool whole_hand) {
  SceneDescription demo = paper_demo();
  demo.hand->whole_hand_contact = whole_hand;
  for (std::uint32_t o = 0; o < demo.objects.size(); ++o) {
    if (demo.objects[o].motion != Motion::dynamic) continue;
    ScheduledWrench w;
    w.object = o;
    w.end_s = 4.0;
    w.force_n = {0.0, 0.0, 1e-3};
    w.ramp = {{0.5, 0.0}, {1.0, 1.0}, {2.0, 0.5}, {3.0, 0.0}};
    demo.wrenches.push_back(w);
    break;
  }
  ASSERT_EQ(demo.wrenches.size(), 1u);
  // and the contacts of every object with the first (the table) recorded
  for (std::uint32_t o = 1; o < demo.objects.size(); ++o) demo.outputs.contacts.push_back({o, 0});
  ASSERT_GE(demo.outputs.contacts.size(), 1u);
  std::unique_ptr<SessionModel> model = compile_session(demo, offline().compile);
  SessionState state(*model);
  Recording recording = make_recording(*model);
  SnapshotBuffer snapshots;
  size_snapshots(*model, snapshots);
  std::size_t at_warm = 0, at_end = 0;
  const std::uint64_t warm = 20, ticks = model->ticks;
  test::drive_offline(*model, state, recording, snapshots, [&](std::uint64_t t, bool before) {
    if (before && t == warm) at_warm = graspsim::test::allocation_count();
    if (!before && t == ticks - 1) at_end = graspsim::test::allocation_count();
  });
  EXPECT_EQ(recording.rows(), ticks);
  EXPECT_EQ(at_end - at_warm, 0u) << "allocations during " << ticks - warm << " ticks of the grasp";
  std::printf("[ measured ] allocations over ticks %llu..%llu of the paper demo%s: %zu\n", static_cast<unsigned long long>(warm),
              static_cast<unsigned long long>(ticks), whole_hand ? " with whole-hand contact" : "", at_end - at_warm);
}

TEST(Session, AWholeGraspAllocatesNothingAfterWarmUp) { expect_no_allocation_after_warm_up(false); }

// and with the whole hand touching: the segments' contacts, the soft posture and their friction
TEST(Session, AWholeHandGraspAllocatesNothingAfterWarmUp) { expect_no_allocation_after_warm_up(true); }

// Two offline runs of one scene give the same bits: the same forces.csv and state hash; a run
// recorded to a session log and replayed from it gives a bit-identical forces.csv, and every
// command replayed equals the recorded one.
TEST(Session, RunsAreReproducibleAndReplaysBitIdentical) {
  const RunResult a = run_scene(paper_demo(), offline());
  const RunResult b = run_scene(paper_demo(), offline());
  const std::string csv_a = forces_csv(*a.model, a.recording, 1);
  EXPECT_EQ(csv_a, forces_csv(*b.model, b.recording, 1));
  EXPECT_EQ(a.final_hash, b.final_hash);
  std::printf("[ measured ] state hash after the paper demo: %016llx\n", static_cast<unsigned long long>(a.final_hash));

  const std::string log = testing::TempDir() + "/graspsim_demo_" + std::to_string(::getpid()) + ".gslog";
  RunOptions rec = offline();
  rec.record_path = log;
  const RunResult recorded = run_scene(paper_demo(), rec);
  RunOptions rep = offline();
  rep.replay_path = log;
  const RunResult replayed = run_scene(paper_demo(), rep);
  EXPECT_EQ(forces_csv(*recorded.model, recorded.recording, 1), csv_a);
  EXPECT_EQ(forces_csv(*replayed.model, replayed.recording, 1), csv_a);
  EXPECT_EQ(replayed.final_hash, a.final_hash);
  EXPECT_EQ(replayed.replay_compared, 2 * a.model->ticks);
  EXPECT_EQ(replayed.replay_mismatched, 0u);
  std::filesystem::remove(log);
}

// The devices' samples of the paper demo at tick k, from its trajectories (what the scripted
// devices read: the trajectory at k dt), so that a test can replay any stretch of ticks.
struct DemoInput {
  explicit DemoInput(const SessionModel& model) {
    for (const FingerDescription& f : model.scene.fingers) {
      std::vector<haptics::Keyframe> keys;
      for (const FingertipKeyframe& k : f.device.trajectory.keyframes) keys.push_back({k.time_s, k.position_m, k.buttons});
      paths.emplace_back(keys, haptics::Interpolation::minimum_jerk, false);
    }
    samples.resize(paths.size());
    commands.resize(paths.size());
  }
  std::span<const haptics::DeviceSample> at(std::uint64_t tick, double dt) {
    for (std::size_t i = 0; i < paths.size(); ++i) samples[i].position_m = paths[i].evaluate(static_cast<double>(tick) * dt).position_m;
    return samples;
  }
  std::vector<haptics::Trajectory> paths;
  std::vector<haptics::DeviceSample> samples;
  std::vector<haptics::DeviceCommand> commands;
};

struct DemoSession {
  DemoSession() : model(compile_session(paper_demo(), offline().compile)), state(*model), input(*model) {
    recording = make_recording(*model);
    size_snapshots(*model, snapshots);
  }
  void run_to(std::uint64_t end) {
    while (state.tick < end) {
      ASSERT_EQ(tick(*model, state, input.at(state.tick, model->dt_s), input.commands, recording, snapshots), SessionStatus::ok);
    }
  }
  std::unique_ptr<SessionModel> model;
  SessionState state;
  DemoInput input;
  Recording recording;
  SnapshotBuffer snapshots;
};

// A copy of the session mid-grasp is a save: the run goes on to the same hash as one never
// interrupted, and so does a run from the copy restored; the copy allocates nothing.
TEST(Session, ACopyIsASaveThatRestoresToTheSameBits) {
  DemoSession straight;
  straight.run_to(6000);
  const std::uint64_t expected = hash_session(straight.state);

  DemoSession d;
  d.run_to(5000);  // the ball held 10 cm up
  SessionState saved = d.state;
  d.run_to(6000);
  EXPECT_EQ(hash_session(d.state), expected);
  std::size_t allocations = 0;
  {
    graspsim::test::AllocationScope scope;
    d.state = saved;  // the restore, into a state of the same model
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(d.state.tick, 5000u);
  d.run_to(6000);
  EXPECT_EQ(hash_session(d.state), expected);
  EXPECT_NE(hash_session(saved), expected);
  std::printf("[ measured ] session hash at tick 6000: %016llx, straight and restored from tick 5000\n",
              static_cast<unsigned long long>(expected));
}

// A reset while the ball is held 10 cm up puts it back on the table, and the fingers, which rode
// on it, are released where they are instead of being carried down with it: no force. Without
// forget_motion (sim's state put back alone), the proxies ride the ball down and the springs
// pull the devices after it.
TEST(Session, AResetReleasesTheFingersInsteadOfDraggingThem) {
  DemoSession d;
  d.run_to(4500);
  ASSERT_GT(d.state.sim.position_m[1].z, 0.11);  // ball lifted
  SessionState jumped = d.state;                   // the same jump without forgetting the motion
  reset_session(*d.model, d.state);
  EXPECT_EQ(d.state.tick, 0u);
  EXPECT_EQ(d.state.sim.position_m[1], d.model->sim.body(1).initial_pose.position_m);
  const auto held_samples = d.input.at(4500, d.model->dt_s);
  ASSERT_EQ(tick(*d.model, d.state, held_samples, d.input.commands, d.recording, d.snapshots), SessionStatus::ok);
  for (std::size_t f = 0; f < 2; ++f) EXPECT_EQ(glm::length(d.state.contact.proxies[f].record.force_n), 0.0) << f;

  jumped.sim = SessionState(*d.model).sim;
  ASSERT_EQ(tick(*d.model, jumped, held_samples, d.input.commands, d.recording, d.snapshots), SessionStatus::ok);
  EXPECT_GT(glm::length(jumped.contact.proxies[0].record.force_n), 1.0);  // 8.3 N: dragged down with the ball
}

}  // namespace
}  // namespace graspsim::scenes
