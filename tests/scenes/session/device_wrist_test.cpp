// A scene's "wrist_from": {"device": {...}}: one more device after the fingers' sets the avatar's
// palm each tick (its mapped point the origin; the start's orientation turned by the device's
// rotation), a glove's fingertips are mapped by that palm and feel their forces in its frame, the
// wrist's command is always zero, and a session log holds it as one more device.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "haptics/session_log.hpp"
#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/session/check_variants.hpp"
#include "scenes/session/run.hpp"
#include "tests/scenes/session/offline_options.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/scratch_dir.hpp"

namespace graspsim::scenes {
namespace {

constexpr double kPi = 3.141592653589793;

// The wrist's scripted path in its device frame: linear between these keys.
struct Key {
  double t;
  glm::dvec3 p;
};
const Key kPath[] = {{0.0, {0.0, 0.0, 0.0}}, {0.2, {0.02, -0.01, 0.03}}, {0.4, {0.04, 0.01, 0.0}}};

glm::dvec3 path_at(double t) {
  for (std::size_t i = 1; i < std::size(kPath); ++i) {
    if (t <= kPath[i].t) {
      const double u = (t - kPath[i - 1].t) / (kPath[i].t - kPath[i - 1].t);
      return kPath[i - 1].p + u * (kPath[i].p - kPath[i - 1].p);
    }
  }
  return kPath[std::size(kPath) - 1].p;
}

// The map of the wrist device: 1.5 times larger, device y up (Rx 90 deg), 12 cm over the origin.
const glm::dquat kMapTurn = glm::angleAxis(0.5 * kPi, glm::dvec3(1, 0, 0));
const glm::dvec3 kMapOffset(0.05, 0.0, 0.12);
constexpr double kMapScale = 1.5;
const char* const kMap = R"({"scale": 1.5, "orientation": {"axis": [1, 0, 0], "angle_deg": 90}, "offset_m": [0.05, 0, 0.12]})";
// the palm's orientation at rest: 30 deg about the vertical
const glm::dquat kStart = glm::angleAxis(kPi / 6.0, glm::dvec3(0, 0, 1));
const char* const kStartJson = R"("start": {"wrist": {"orientation": {"axis": [0, 0, 1], "angle_deg": 30}}})";

std::string wrist_scene(const std::string& wrist_device, const std::string& fingers, double duration_s = 0.4) {
  return R"({"duration_s": )" + std::to_string(duration_s) + R"(, "gravity_m_per_s2": [0, 0, 0],
    "objects": [{"name": "table", "shape": {"type": "plane"}, "pose": {"position_m": [0, 0, -0.05]}}],
    "hand": {"side": "right", "synergies": 6, )" + kStartJson + R"(, "wrist_from": {"device": )" + wrist_device + R"(}},
    "fingers": [)" + fingers + "]}";
}

std::string scripted_wrist() {
  std::string keys;
  for (const Key& k : kPath) {
    char key[160];
    std::snprintf(key, sizeof key, R"(%s{"t_s": %.17g, "position_m": [%.17g, %.17g, %.17g]})", keys.empty() ? "" : ", ", k.t, k.p.x,
                  k.p.y, k.p.z);
    keys += key;
  }
  return R"({"backend": "scripted", "trajectory": {"keyframes": [)" + keys + R"(]}, "map": )" + std::string(kMap) + "}";
}

const char* const kIndexPress = R"({"finger": "index", "device": {"backend": "scripted", "trajectory": "press"}})";

std::unique_ptr<SessionModel> compiled(const std::string& text) {
  return compile_session(parse_scene(text, "wrist.json", ""), test::offline().compile);
}

// A compiled scene and its state, ticked by the test: one sample and one command per device.
struct Ticked {
  explicit Ticked(const std::string& text) : Ticked(parse_scene(text, "wrist.json", "")) {}
  explicit Ticked(const SceneDescription& scene)
      : model(compile_session(scene, test::offline().compile)), state(*model), recording(make_recording(*model)), samples(model->devices()),
        commands(model->devices()) {
    size_snapshots(*model, snapshots);
  }
  SessionStatus tick() { return scenes::tick(*model, state, samples, commands, recording, snapshots); }
  std::unique_ptr<SessionModel> model;
  SessionState state;
  Recording recording;
  SnapshotBuffer snapshots;
  std::vector<haptics::DeviceSample> samples;
  std::vector<haptics::DeviceCommand> commands;
};

double angle_between(const glm::dquat& a, const glm::dquat& b) {
  const glm::dquat d = glm::conjugate(a) * b;
  return 2.0 * std::asin(std::min(1.0, glm::length(glm::dvec3(d.x, d.y, d.z))));
}

// A scripted wrist device moves the palm along its path: after every tick the palm's origin is
// offset + scale R p(t) of the path's linear interpolation at the tick's time and its
// orientation the start's (a point device turns nothing); the controller (its wrist gains 0)
// never moved it; the wrist's command is zero; and the tick allocates nothing.
TEST(DeviceWrist, ThePalmFollowsTheWristDeviceEveryTick) {
  Ticked t(wrist_scene(scripted_wrist(), kIndexPress));
  const std::unique_ptr<SessionModel>& model = t.model;
  ASSERT_TRUE(model->wrist_device.has_value());
  EXPECT_FALSE(model->wrist_track.has_value());
  EXPECT_EQ(model->devices(), 2u);
  EXPECT_EQ(model->hand->gains.wrist_gain_m_per_n, 0.0);
  EXPECT_EQ(model->hand->gains.wrist_rotation_gain_rad_per_n_m, 0.0);
  double worst_position = 0.0, worst_angle = 0.0, travelled = 0.0;
  std::size_t at_warm = 0, at_end = 0;
  glm::dvec3 first(0.0);
  // the loop's commands, as the tick wrote them (the wrist's is the second)
  auto devices = make_devices(*model, test::offline());
  ASSERT_EQ(devices.size(), 2u);
  EXPECT_EQ(devices[1]->name(), "scripted:1");  // after the index's scripted:0
  test::drive_offline(*model, t.state, t.recording, t.snapshots, [&](std::uint64_t k, bool before) {
    if (before && k == 20) at_warm = graspsim::test::allocation_count();
    if (before) return;
    if (k == model->ticks - 1) at_end = graspsim::test::allocation_count();
    const avatar::Pose got = avatar::wrist_pose(*model->hand, t.state.hand);
    const glm::dvec3 want = kMapOffset + kMapScale * (kMapTurn * path_at(1e-3 * static_cast<double>(k)));
    if (k == 0) first = got.position_m;
    travelled = std::max(travelled, glm::length(got.position_m - first));
    worst_position = std::max(worst_position, glm::length(got.position_m - want));
    worst_angle = std::max(worst_angle, angle_between(got.orientation, kStart));
  });
  std::printf("[ measured ] palm off the wrist device's mapped path over %llu ticks: %.3g m, %.3g rad (travelled %.4f m)\n",
              static_cast<unsigned long long>(model->ticks), worst_position, worst_angle, travelled);
  EXPECT_LT(worst_position, 1e-12);
  EXPECT_LT(worst_angle, 1e-12);
  EXPECT_GT(travelled, 0.05);  // it went somewhere: 1.5 x 3.7 cm
  EXPECT_EQ(at_end - at_warm, 0u) << "allocations in the ticks";
}

// A SpaceMouse's rotation vector r, in its own axes, turns the palm by exp(R r) about the world
// (R the map's turn): exp(R r) start, which is R exp(r) R^-1 start; the origin is its mapped point.
TEST(DeviceWrist, ASpaceMousesRotationTurnsThePalmAboutTheMappedAxis) {
  const std::string mouse = R"({"backend": "spacemouse", "options": {"control": "position"}, "map": )" + std::string(kMap) + "}";
  Ticked t(wrist_scene(mouse, kIndexPress));
  t.samples[0].position_m = {0.0, 0.0, 0.2};
  const glm::dvec3 p(0.01, 0.02, -0.005), r(0.3, -0.2, 0.5);
  t.samples[1].position_m = p;
  t.samples[1].rotation_rad = r;
  t.commands[1].force_n = {1.0, 2.0, 3.0};  // whatever was there: the tick writes zero
  ASSERT_EQ(t.tick(), SessionStatus::ok);
  const avatar::Pose got = avatar::wrist_pose(*t.model->hand, t.state.hand);
  const glm::dvec3 world_axis = kMapTurn * (r / glm::length(r));
  const glm::dquat want = glm::angleAxis(glm::length(r), world_axis) * kStart;
  EXPECT_LT(glm::length(got.position_m - (kMapOffset + kMapScale * (kMapTurn * p))), 1e-12);
  EXPECT_LT(angle_between(got.orientation, want), 1e-12);
  EXPECT_NEAR(angle_between(got.orientation, kStart), glm::length(r), 1e-12);
  EXPECT_EQ(t.commands[1].force_n, glm::dvec3(0.0));
  // too few samples (the fingers' alone) is the caller's mistake: nothing read or written
  SessionState fresh(*t.model);
  EXPECT_EQ(tick(*t.model, fresh, std::span(t.samples.data(), 1), std::span(t.commands.data(), 1), t.recording, t.snapshots),
            SessionStatus::wrong_span_sizes);
  EXPECT_NE(explain_status(*t.model, fresh).find("2 devices"), std::string::npos) << explain_status(*t.model, fresh);
}

// A glove's fingertip is in the palm's frame: with a wrist device its world point is the tick's
// palm origin + scale Q p (the map's offset and turn give way to the palm's), and its force goes
// back into the palm's frame, Q^-1 F.
TEST(DeviceWrist, AGlovesTipsAreMappedByTheTicksPalm) {
  const std::string glove = R"({"finger": "index", "stiffness_n_per_m": 500, "device": {"backend": "glove",
      "options": {"port": "/dev/ttyUSB7"}, "map": {"scale": 1.25}}})";
  Ticked t(wrist_scene(scripted_wrist(), glove));
  ASSERT_TRUE(t.model->fingers[0].in_palm);
  // the palm replaces the map's offset and turn: a glove map giving them is refused, naming it
  std::string offset = glove;
  offset.replace(offset.find(R"("scale": 1.25)"), 13, R"("scale": 1.25, "offset_m": [0, 0, 0.1])");
  try {
    compiled(wrist_scene(scripted_wrist(), offset));
    ADD_FAILURE() << "compiled";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("wrist.json: /fingers/0/device/map: the wrist device"), std::string::npos) << e.what();
  }
  // the tip 9 cm along the palm's fingers (y) and 2 cm to its palm side (-z), 2.5 cm below the
  // palm's origin; the wrist device lowers the palm 0.6 mm a tick from 9 cm up: the tip reaches
  // the table's top (z = -0.05) after some 190 ticks and pushes into it
  const glm::dvec3 tip(0.0, 0.09, -0.02);
  double worst = 0.0, worst_force = 0.0, largest_force = 0.0;
  for (int k = 0; k < 300; ++k) {
    t.samples[0].position_m = tip;
    t.samples[1].position_m = {0.0, -0.02 - 4e-4 * k, 0.0};  // device y: world z, 1.5 times
    ASSERT_EQ(t.tick(), SessionStatus::ok) << explain_status(*t.model, t.state);
    const avatar::Pose palm = avatar::wrist_pose(*t.model->hand, t.state.hand);
    worst = std::max(worst, glm::length(t.state.device_points_m[0] - (palm.position_m + 1.25 * (palm.orientation * tip))));
    const glm::dvec3 world_force = t.state.contact.proxies[0].record.force_n;
    worst_force = std::max(worst_force, glm::length(t.commands[0].force_n - glm::conjugate(kStart) * world_force));
    largest_force = std::max(largest_force, glm::length(world_force));
    EXPECT_EQ(t.commands[1].force_n, glm::dvec3(0.0));
  }
  std::printf("[ measured ] glove tip off palm + 1.25 Q p: %.3g m; force off Q^-1 F: %.3g N (largest %.3f N)\n", worst, worst_force,
              largest_force);
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_force, 1e-12);
  EXPECT_GT(largest_force, 1.0);  // the tip pressed the table: a force to turn
}

// check's scene turned about gravity (check_variants.hpp) turns the wrist device's map and the
// start, so the palm turns; a glove's fingers ride on the palm and keep their bare map. Turning
// their map too made every turned variant of a glove-and-wrist scene a compile error ("remove
// offset_m and orientation") the user never wrote. The turned run's tips are the first's, turned.
TEST(DeviceWrist, ASceneTurnedAboutGravityTurnsTheGlovesTipsWithThePalm) {
  const std::string glove = R"({"finger": "index", "device": {"backend": "glove", "options": {"port": "/dev/ttyUSB7"},
      "map": {"scale": 1.25}}})";
  const SceneDescription scene = parse_scene(wrist_scene(scripted_wrist(), glove), "wrist.json", "");
  const double angle = 0.5;
  const SceneDescription turned = turned_about_gravity(scene, angle);
  const glm::dquat q = glm::angleAxis(angle, glm::dvec3(0, 0, 1));  // zero gravity: about +z
  Ticked a(scene);
  Ticked b(turned);
  double worst = 0.0;
  for (int k = 0; k < 50; ++k) {
    for (Ticked* t : {&a, &b}) {
      t->samples[0].position_m = {0.01, 0.09, -0.02};
      t->samples[1].position_m = {0.0, 2e-4 * k, 0.0};
      ASSERT_EQ(t->tick(), SessionStatus::ok) << explain_status(*t->model, t->state);
    }
    worst = std::max(worst, glm::length(b.state.device_points_m[0] - q * a.state.device_points_m[0]));
  }
  EXPECT_LT(worst, 1e-12);
}

// A wrist sample that is not finite (a Python tick()'s row, a damaged log) is refused as the wrist
// device's, naming it, with zero force to every device; the palm keeps its last pose, so a glove's
// tips stay finite. Before, the NaN went into the hand's state and the message blamed the state.
TEST(DeviceWrist, ANonFiniteWristSampleIsRefusedNamingTheWristDevice) {
  const std::string glove = R"({"finger": "index", "device": {"backend": "glove", "options": {"port": "/dev/ttyUSB7"},
      "map": {"scale": 1.25}}})";
  for (int bad = 0; bad < 2; ++bad) {
    Ticked t(wrist_scene(scripted_wrist(), glove));
    t.samples[0].position_m = {0.0, 0.09, -0.02};
    for (int k = 0; k < 10; ++k) ASSERT_EQ(t.tick(), SessionStatus::ok) << explain_status(*t.model, t.state);
    const avatar::Pose before = avatar::wrist_pose(*t.model->hand, t.state.hand);
    if (bad == 0) t.samples[1].position_m.y = std::nan("");
    else t.samples[1].rotation_rad.z = std::numeric_limits<double>::infinity();
    t.commands[0].force_n = t.commands[1].force_n = glm::dvec3(1.0);
    EXPECT_EQ(t.tick(), SessionStatus::wrist_refused_input);
    const std::string why = explain_status(*t.model, t.state);
    EXPECT_NE(why.find("the wrist device (scripted, wrist.json: /hand/wrist_from/device) gave a sample that is not finite"), std::string::npos) << why;
    EXPECT_NE(why.find("at tick 10"), std::string::npos) << why;
    for (const haptics::DeviceCommand& c : t.commands) EXPECT_EQ(c.force_n, glm::dvec3(0.0));
    const avatar::Pose after = avatar::wrist_pose(*t.model->hand, t.state.hand);
    EXPECT_EQ(after.position_m, before.position_m);
    EXPECT_TRUE(std::isfinite(t.state.device_points_m[0].x) && std::isfinite(t.state.device_points_m[0].y));
  }
}

// The wrist's clutch re-centres the workspace: while its button is held the palm stays where it
// was whatever the device does; released, the offset it gathered stays (the palm moves on from
// where it was held, by the device's motion since the release).
TEST(DeviceWrist, TheWristsClutchHoldsThePalmAndKeepsTheOffset) {
  const std::string wrist = R"({"backend": "falcon", "clutch_button": 2, "map": )" + std::string(kMap) + "}";
  Ticked t(wrist_scene(wrist, kIndexPress));
  t.samples[0].position_m = {0.0, 0.0, 0.2};
  const auto palm_at = [&](const glm::dvec3& p, std::uint32_t buttons) {
    t.samples[1].position_m = p;
    t.samples[1].buttons = buttons;
    EXPECT_EQ(t.tick(), SessionStatus::ok);
    return avatar::wrist_pose(*t.model->hand, t.state.hand).position_m;
  };
  const glm::dvec3 a(0.01, 0.0, 0.0), b(0.03, 0.01, 0.0), c(0.04, 0.01, -0.01);
  const glm::dvec3 held = palm_at(a, 0);
  EXPECT_LT(glm::length(palm_at(a, 1u << 2) - held), 1e-15);
  EXPECT_LT(glm::length(palm_at(b, 1u << 2) - held), 1e-15) << "held: the palm stays";
  EXPECT_LT(glm::length(palm_at(b, 0) - held), 1e-15) << "released where it was held";
  // then it moves by the device's motion since, mapped: scale R (c - b)
  EXPECT_LT(glm::length(palm_at(c, 0) - (held + kMapScale * (kMapTurn * (c - b)))), 1e-12);
  EXPECT_LT(glm::length(palm_at(c, 1u << 1) - (held + kMapScale * (kMapTurn * (c - b)))), 1e-12) << "another button is no clutch";
}

// Recorded with its wrist device, a session log holds fingers + 1 devices and replays to the
// same bits; a log of the fingers alone is refused in one line.
TEST(DeviceWrist, RecordThenReplayGivesTheSameBits) {
  graspsim::test::ScratchDir dir("device_wrist");
  const std::string log = (dir.path() / "wrist.gslog").string();
  RunOptions record = test::offline();
  record.record_path = log;
  const std::string text = wrist_scene(scripted_wrist(), kIndexPress);
  const RunResult a = run_scene(parse_scene(text, "wrist.json", ""), record);
  ASSERT_EQ(a.loop.reason, haptics::StopReason::requested) << a.loop.message;
  const haptics::SessionLog back = haptics::read_session_log(log);
  ASSERT_EQ(back.devices(), 2u);
  EXPECT_EQ(back.header.device_names[1], "scripted:1");
  for (std::size_t t = 0; t < back.ticks(); ++t) ASSERT_EQ(back.command(t, 1).force_n, glm::dvec3(0.0)) << "tick " << t;
  RunOptions replay = test::offline();
  replay.replay_path = log;
  const RunResult b = run_scene(parse_scene(text, "wrist.json", ""), replay);
  EXPECT_EQ(b.final_hash, a.final_hash);
  EXPECT_GT(b.replay_compared, 0u);
  EXPECT_EQ(b.replay_mismatched, 0u);
  // the same fingers without the wrist device: the log has one device too many
  const std::string fingers_only = R"({"duration_s": 0.4, "objects": [], "hand": {"side": "right", "synergies": 6},
    "fingers": [)" + std::string(kIndexPress) + "]}";
  try {
    run_scene(parse_scene(fingers_only, "fingers.json", ""), replay);
    ADD_FAILURE() << "replayed";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the log holds 2 devices and the scene has 1 haptic fingers"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

// Each mistake is one line naming the place and the fix.
TEST(DeviceWrist, MistakesAreOneLine) {
  const auto refused = [&](const std::string& hand, const std::string& want) {
    const std::string text = R"({"duration_s": 0.01, "objects": [], "hand": )" + hand + R"(, "fingers": [)" + kIndexPress + "]}";
    try {
      parse_scene(text, "scene.json", "");
      ADD_FAILURE() << "accepted: " << hand;
    } catch (const std::exception& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(want), std::string::npos) << m;
      EXPECT_NE(m.find("scene.json"), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  };
  const std::string falcon = R"({"device": {"backend": "falcon"}})";
  refused(R"({"side": "right", "wrist_from": )" + falcon + R"(, "gains": {"wrist_gain_m_per_n": 0.004}})", "remove \"gains\"");
  refused(R"({"side": "right", "wrist_from": )" + falcon + R"(, "wrist": {"rotation_gain_rad_per_n_m": 0.3}})", "remove \"wrist\"");
  refused(R"({"side": "right", "wrist_from": )" + falcon + R"(, "start": {"wrist": {"position_m": [0, 0, 0]}}})",
          "/hand/start/wrist/position_m: the wrist device sets the palm's origin");
  refused(R"({"side": "right", "wrist_from": {"device": {"backend": "falcon", "idx": 1}}})", "/hand/wrist_from/device");
  refused(R"({"side": "right", "wrist_from": {"device": {"backend": "falcon"}, "map": {}}})", "/hand/wrist_from");
  refused(R"({"side": "right", "wrist_from": {"device": {"backend": "glove"}}})", "a glove device cannot be the wrist");
  refused(R"({"side": "right", "wrist_from": {"device": {"backend": "tracked_hand"}}})", "{\"tracked_hand\": FILE}");
  refused(R"({"side": "right", "wrist_from": {"device": {"backend": "operator", "trajectory": "press"}}})", "cannot be the wrist");
  refused(R"({"side": "right", "wrist_from": {"device": {"backend": "falcon", "map": {"force_scale": 2}}}})",
          "/hand/wrist_from/device/map/force_scale: the wrist device gets no force");
  refused(R"({"side": "right", "wrist_from": {"device": {"backend": "falcon"}, "tracked_hand": "rec.csv"}})", "not both");
  refused(R"({"side": "right", "wrist_from": {"device": {"backend": "scripted"}}})", "trajectory");
}

// A wrist device whose name a finger took is refused when the devices are made, naming its place.
TEST(DeviceWrist, TheWristDevicesNameIsItsOwn) {
  const std::string wrist = R"({"backend": "scripted", "index": 0, "trajectory": "still"})";
  const std::unique_ptr<SessionModel> model = compiled(wrist_scene(wrist, kIndexPress));
  try {
    make_devices(*model, test::offline());
    ADD_FAILURE() << "made";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/hand/wrist_from/device: device scripted:0 is already used by a finger"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace graspsim::scenes
