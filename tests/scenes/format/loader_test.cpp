// Scene files read as written: rotations in every form the reference allows, defaults, paths
// relative to the scene, and errors in the one-line form (file: pointer: expected, found).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <glm/gtc/quaternion.hpp>

#include "scenes/format/json_reader.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/format/scene_loader_parts.hpp"

namespace graspsim::scenes {
namespace {

const char* const kMinimal = R"({"objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}]})";

std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "s.json", "/scenes");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

glm::dquat orientation_of(const std::string& orientation_json) {
  const std::string text = R"({"objects": [{"name": "b", "shape": {"type": "sphere", "radius_m": 0.02}, "pose": {"orientation": )" +
                           orientation_json + "}}]}";
  return parse_scene(text, "s.json", "").objects[0].pose.orientation;
}

TEST(SceneLoader, TheThreeRotationFormsAgree) {
  // 90 degrees about z, written three ways; quaternions q and -q are the same rotation
  const glm::dquat a = orientation_of(R"({"axis": [0, 0, 2], "angle_deg": 90})");
  const glm::dquat b = orientation_of(R"({"quaternion_wxyz": [0.70710678118654752, 0, 0, 0.70710678118654752]})");
  const glm::dquat c = orientation_of(R"({"rpy_deg": [0, 0, 90]})");
  for (const glm::dquat& q : {b, c}) EXPECT_NEAR(std::abs(glm::dot(a, q)), 1.0, 1e-15);
  const glm::dvec3 x = a * glm::dvec3(1, 0, 0);
  EXPECT_NEAR(x.y, 1.0, 1e-15);
  // roll, pitch, yaw about the fixed x, y, z axes in that order: yaw last
  const glm::dquat rpy = orientation_of(R"({"rpy_deg": [90, 0, 90]})");
  const glm::dvec3 y = rpy * glm::dvec3(0, 1, 0);  // roll takes y to z, yaw leaves z
  EXPECT_NEAR(y.z, 1.0, 1e-15);
  // a quaternion typed with a few digits is normalised; one far from unit length is refused
  const glm::dquat typed = orientation_of(R"({"quaternion_wxyz": [0.7071, 0, 0, 0.7071]})");
  EXPECT_NEAR(glm::length(typed), 1.0, 1e-15);
  EXPECT_NE(error_of(R"({"objects": [{"name": "b", "shape": {"type": "sphere", "radius_m": 0.02}, "pose": {"orientation": {"quaternion_wxyz": [2, 0, 0, 0]}}}]})")
                .find("/objects/0/pose/orientation/quaternion_wxyz: expected a unit quaternion"),
            std::string::npos);
}

// "hand": {"wrist": ...}: the rotation's gains and range read as written, absent without the block
// (so the avatar keeps its defaults: rotation off).
TEST(SceneLoader, TheWristRotationBlockIsRead) {
  const SceneDescription s = parse_scene(R"({"objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}],
    "hand": {"wrist": {"rotation_gain_rad_per_n_m": 0.3, "rotation_stiffness_n_m_per_rad": 0.002,
                       "range_deg": {"flexion": 60, "deviation": 25, "twist": [-50, 110]}}}})", "s.json", "");
  ASSERT_TRUE(s.hand.has_value());
  EXPECT_EQ(s.hand->wrist_rotation_gain_rad_per_n_m, 0.3);
  EXPECT_EQ(s.hand->wrist_rotation_stiffness_n_m_per_rad, 0.002);
  EXPECT_EQ(s.hand->wrist_flexion_deg, 60.0);
  EXPECT_EQ(s.hand->wrist_deviation_deg, 25.0);
  EXPECT_EQ(s.hand->wrist_twist_min_deg, -50.0);
  EXPECT_EQ(s.hand->wrist_twist_max_deg, 110.0);
  const SceneDescription plain = parse_scene(R"({"objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}],
    "hand": {}})", "s.json", "");
  EXPECT_FALSE(plain.hand->wrist_rotation_gain_rad_per_n_m.has_value());
  EXPECT_FALSE(plain.hand->wrist_twist_max_deg.has_value());
  const std::string one_bound =
      R"({"objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}], "hand": {"wrist": {"range_deg": {"twist": [-10]}}}})";
  EXPECT_NE(error_of(one_bound)
                .find("/hand/wrist/range_deg/twist: expected [least, most] twist"),
            std::string::npos);
}

TEST(SceneLoader, DefaultsAreTheDocumentedOnes) {
  const SceneDescription s = parse_scene(kMinimal, "s.json", "");
  EXPECT_EQ(s.gravity_m_per_s2, glm::dvec3(0.0, 0.0, -9.81));
  EXPECT_EQ(s.time_step_s, 1e-3);
  EXPECT_EQ(s.duration_s, 5.0);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "default");
  EXPECT_EQ(s.objects[0].motion, Motion::dynamic);
  EXPECT_EQ(s.objects[0].density_kg_per_m3, 1000.0);
  EXPECT_FALSE(s.hand.has_value());
  // mu_d defaults to mu_s when mu_s is below the default mu_d
  const SceneDescription m = parse_scene(
      R"({"materials": {"ice": {"static_friction": 0.05}}, "objects": [{"name": "b", "shape": {"type": "plane"}, "material": "ice"}]})",
      "s.json", "");
  EXPECT_EQ(m.materials[0].dynamic_friction, 0.05);
  EXPECT_EQ(m.objects[0].motion, Motion::static_body);  // a plane is static without saying so
}

// "simulation": sim's defaults when absent, each key read into its field; "outputs.contacts" the
// pairs in the order written.
TEST(SceneLoader, SimulationSettingsAndRecordedContacts) {
  const SceneDescription d = parse_scene(kMinimal, "s.json", "");
  const sim::WorldSettings world;
  EXPECT_EQ(d.simulation.contact_solver, sim::ContactSolver::rigid);
  EXPECT_EQ(d.simulation.velocity_iterations, world.velocity_iterations);
  EXPECT_EQ(d.simulation.position_iterations, world.position_iterations);
  EXPECT_EQ(d.simulation.substeps, world.substeps);
  EXPECT_EQ(d.simulation.static_friction_speed_m_per_s, 1e-3);
  EXPECT_TRUE(d.outputs.contacts.empty());
  const SceneDescription s = parse_scene(
      R"({"objects": [{"name": "table", "shape": {"type": "plane"}}, {"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}],
          "outputs": {"contacts": [["ball", "table"]]},
          "simulation": {"contact_solver": "soft_step", "substeps": 8, "soft_iterations": 3, "relax_iterations": 0,
                         "static_friction_speed_m_per_s": 0.01},
          "expect": [{"quantity": "ball/table.slipping", "at_s": 1, "at_most": 0}]})",
      "s.json", "");
  EXPECT_EQ(s.simulation.contact_solver, sim::ContactSolver::soft_step);
  EXPECT_EQ(s.simulation.substeps, 8);
  EXPECT_EQ(s.simulation.soft_iterations, 3);
  EXPECT_EQ(s.simulation.relax_iterations, 0);
  EXPECT_EQ(s.simulation.static_friction_speed_m_per_s, 0.01);
  ASSERT_EQ(s.outputs.contacts.size(), 1u);
  EXPECT_EQ(s.outputs.contacts[0].a, 1u);
  EXPECT_EQ(s.outputs.contacts[0].b, 0u);
  // the columns are named in the order written: table/ball is not recorded
  EXPECT_NE(error_of(R"({"objects": [{"name": "table", "shape": {"type": "plane"}}, {"name": "ball", "shape": {"type": "sphere", "radius_m": 0.02}}],
          "outputs": {"contacts": [["ball", "table"]]}, "expect": [{"quantity": "table/ball.slipping", "at_s": 1, "at_most": 0}]})")
                .find("\"table/ball\" is no recorded contact"),
            std::string::npos);
  // two static objects never touch
  EXPECT_NE(error_of(R"({"objects": [{"name": "a", "shape": {"type": "plane"}}, {"name": "b", "shape": {"type": "plane"}}],
          "outputs": {"contacts": [["a", "b"]]}})")
                .find("/outputs/contacts/0: neither object is dynamic"),
            std::string::npos);
}

TEST(SceneLoader, BoxSizesAndHalfExtentsAgree) {
  const auto box = [](const std::string& shape) {
    return std::get<BoxShape>(parse_scene(R"({"objects": [{"name": "b", "shape": )" + shape + "}]}", "s.json", "").objects[0].shape);
  };
  EXPECT_EQ(box(R"({"type": "box", "size_m": [0.1, 0.2, 0.3]})").half_extents_m, glm::dvec3(0.05, 0.1, 0.15));
  EXPECT_EQ(box(R"({"type": "box", "half_extents_m": [0.05, 0.1, 0.15]})").half_extents_m, glm::dvec3(0.05, 0.1, 0.15));
}

TEST(SceneLoader, TrajectoryFilesAreFoundRelativeToTheSceneAndReadWithIt) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "graspsim_loader_trajectory";
  std::filesystem::create_directories(dir / "paths");
  std::ofstream(dir / "paths" / "tap.csv") << "t,x,y,z,buttons\n0,0,0,0.01,0\n0.5,0,0,-0.002,1\n";
  const SceneDescription s = parse_scene(
      R"({"objects": [], "fingers": [{"finger": "index", "device": {"backend": "scripted", "trajectory": "paths/tap.csv"}}]})",
      "s.json", dir.string());
  const TrajectoryDescription& t = s.fingers[0].device.trajectory;
  EXPECT_EQ(t.file, (dir / "paths" / "tap.csv").string());
  // the loader read the keyframes: the devices are made from them, not from the file
  ASSERT_EQ(t.keyframes.size(), 2u);
  EXPECT_EQ(t.keyframes[1].time_s, 0.5);
  EXPECT_EQ(t.keyframes[1].position_m, glm::dvec3(0, 0, -0.002));
  EXPECT_EQ(t.keyframes[1].buttons, 1u);
  // a missing file is the scene's error, naming the scene and the key, before anything is compiled
  const std::string missing = [&] {
    try {
      parse_scene(R"({"objects": [], "fingers": [{"finger": "index", "device": {"backend": "scripted", "trajectory": "paths/gone.json"}}]})",
                  "s.json", dir.string());
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_EQ(missing.rfind("s.json: /fingers/0/device/trajectory: ", 0), 0u) << missing;
  EXPECT_NE(missing.find("gone.json"), std::string::npos) << missing;
  std::filesystem::remove_all(dir);
}

TEST(SceneLoader, DeviceOptionsThatNameAFileAreFoundBesideTheScene) {
  // a replayed log and the Falcon's firmware were opened from the current folder, not the scene's
  const SceneDescription s = parse_scene(
      R"({"objects": [], "fingers": [{"finger": "index", "device": {"backend": "replay", "options": {"file": "logs/a.gslog"}}},)"
      R"( {"finger": "thumb", "device": {"backend": "falcon", "options": {"firmware": "fw/falcon.bin", "index_hint": 2}}}]})",
      "s.json", "/data/scenes");
  EXPECT_EQ(s.fingers[0].device.options.at(0), (std::pair<std::string, std::string>("file", "/data/scenes/logs/a.gslog")));
  EXPECT_EQ(s.fingers[1].device.options.at(0), (std::pair<std::string, std::string>("firmware", "/data/scenes/fw/falcon.bin")));
  EXPECT_EQ(s.fingers[1].device.options.at(1).second, "2");  // other options as written
}

TEST(SceneLoader, ErrorsNameTheFileThePointerTheExpectedAndTheFound) {
  EXPECT_EQ(error_of(R"({"objects": [{"name": "ball", "shape": {"type": "sphere", "radius_m": -1}}]})"),
            "s.json: /objects/0/shape/radius_m: expected a radius from 1e-5 to 10 m, found -1");
  EXPECT_EQ(error_of(R"({"objects": [], "gravity": [0, 0, -9.81]})"),
            "s.json: /gravity: unknown key \"gravity\" (did you mean \"gravity_m_per_s2\"?); known keys here: graspsim_scene, "
            "name, description, gravity_m_per_s2, time_step_s, duration_s, materials, objects, hand, fingers, forces, camera, "
            "outputs, simulation, expect, expect_hash");
  // a key with '/' or '~' in it is escaped in the pointer (RFC 6901)
  EXPECT_NE(error_of(R"({"materials": {"a/b~c": {"static_friction": "high"}}, "objects": []})").find("/materials/a~1b~0c/static_friction"),
            std::string::npos);
}

// The messages of values just past a limit: the value that broke it, as given (not rounded to
// the limit it broke), a count's limit, the line of a number too large for a double.
TEST(SceneLoader, ErrorsSayTheValueAndTheLimitThatItBroke) {
  EXPECT_EQ(error_of(R"({"objects": [], "duration_s": 86400.0000001})"),
            "s.json: /duration_s: expected a duration from 0 to 86400 s, found 86400.0000001");
  std::string many = R"({"objects": [], "forces": [)";
  for (int i = 0; i <= 10000; ++i) many += std::string(i ? "," : "") + "{}";
  EXPECT_NE(error_of(many + "]}").find("(at most 10000), found an array of 10001 values"), std::string::npos) << error_of(many + "]}");
  EXPECT_EQ(error_of("{\"objects\": [],\n \"duration_s\": 1e999}"),
            "s.json: line 2: not valid JSON: number overflow parsing '1e999'");
}

TEST(SceneLoader, NearestWordSuggestsOnlyNearMisses) {
  EXPECT_EQ(nearest_word("materails", {"materials", "objects"}), "materials");
  EXPECT_EQ(nearest_word("colour", {"color_rgb", "colour", "material"}), "colour");
  EXPECT_EQ(nearest_word("xyz", {"materials", "objects"}), "");
  EXPECT_EQ(nearest_word("obejcts", {"materials", "objects"}), "objects");
}

}  // namespace
}  // namespace graspsim::scenes

namespace graspsim::scenes {
namespace {

// Objects naming one mesh file share one read of it (each used to read it again: a scene of
// 100 copies of a 250 MiB mesh read 25 GB); a second file is a second read; each object keeps
// its own scale.
TEST(SceneLoader, AMeshSharedByObjectsIsReadOnce) {
  const std::string mug = "meshes/mug.glb";
  const std::string objects = R"({"objects": [
    {"name": "a", "shape": {"type": "mesh", "file": ")" + mug + R"("}},
    {"name": "b", "shape": {"type": "mesh", "file": ")" + mug + R"(", "scale": 2}},
    {"name": "c", "shape": {"type": "mesh", "file": ")" + mug + R"("}}]})";
  const nlohmann::json doc = nlohmann::json::parse(objects);
  SceneDescription scene;
  scene.materials.emplace_back();
  loader::Context c{scene, std::string(GRASPSIM_SOURCE_DIR) + "/scenes/regression", {}, {}, 0};
  loader::read_objects(c, JsonValue(doc, "", "shared.json").at("objects", ""));
  ASSERT_EQ(scene.objects.size(), 3u);
  EXPECT_EQ(c.mesh_reads, 1u);
  const auto& a = std::get<MeshShape>(scene.objects[0].shape);
  const auto& b = std::get<MeshShape>(scene.objects[1].shape);
  ASSERT_EQ(a.vertices_m.size(), b.vertices_m.size());
  EXPECT_EQ(b.vertices_m[5], a.vertices_m[5] * 2.0);
  EXPECT_EQ(std::get<MeshShape>(scene.objects[2].shape).vertices_m, a.vertices_m);
}

}  // namespace
}  // namespace graspsim::scenes
