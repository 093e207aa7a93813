// The scene file's top level, its common pieces (poses, names) and its materials.
#include "scenes/format/scene_loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <glm/gtc/quaternion.hpp>

#include "haptics/file_io.hpp"
#include "scenes/format/folder_paths.hpp"
#include "scenes/format/gltf_json.hpp"
#include "scenes/format/scene_loader_parts.hpp"

namespace graspsim::scenes {
namespace loader {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

std::vector<std::string_view> names_of(const std::vector<SceneMaterial>& materials) {
  std::vector<std::string_view> out;
  for (const SceneMaterial& m : materials) out.push_back(m.name);
  return out;
}

std::string did_you_mean(const std::string& name, const std::vector<std::string_view>& known) {
  const std::string near = nearest_word(name, known);
  return near.empty() ? "" : " (did you mean \"" + near + "\"?)";
}

}  // namespace

std::string Context::resolve(const JsonValue& v, const std::string& name) const {
  // a scene's name is a plain path, not a URI: "%2e%2e" is a file of that name in the folder
  const FolderPath p = confine_to_folder(base_dir.empty() ? "." : base_dir, name,
                                         {"scene", options.allow_outside_paths, "--allow-outside-paths"});
  // the path as written, cut and with control characters masked; nothing of the file it names
  if (!p.refusal.empty()) v.fail_with("the path \"" + gltf::excerpt(name, 80) + "\" " + p.refusal);
  return p.path.string();
}

glm::dquat read_orientation(const JsonValue& v) {
  v.expect_keys({"axis", "angle_deg", "quaternion_wxyz", "rpy_deg"});
  const int forms = int(v.has("axis") || v.has("angle_deg")) + int(v.has("quaternion_wxyz")) + int(v.has("rpy_deg"));
  if (forms != 1) {
    v.fail("one of {\"axis\": [x, y, z], \"angle_deg\": a}, {\"quaternion_wxyz\": [w, x, y, z]} or "
           "{\"rpy_deg\": [roll, pitch, yaw]}");
  }
  if (const auto q = v.find("quaternion_wxyz")) {
    const auto e = q->elements("a unit quaternion [w, x, y, z]", 4, 4);
    const glm::dquat out(e[0].number("a finite number"), e[1].number("a finite number"), e[2].number("a finite number"),
                         e[3].number("a finite number"));
    const double n = glm::length(out);
    // a quaternion typed to a few digits is meant as a rotation; one far from unit length is a slip
    if (!(std::abs(n - 1.0) <= 1e-3)) q->fail("a unit quaternion [w, x, y, z] (|q| within 1e-3 of 1)");
    return out / n;
  }
  if (const auto rpy = v.find("rpy_deg")) {
    const glm::dvec3 a = rpy->vec3("[roll, pitch, yaw] in degrees") * kDegree;
    // extrinsic x, then y, then z (roll, pitch, yaw about the fixed world axes)
    return glm::angleAxis(a.z, glm::dvec3(0, 0, 1)) * glm::angleAxis(a.y, glm::dvec3(0, 1, 0)) *
           glm::angleAxis(a.x, glm::dvec3(1, 0, 0));
  }
  const JsonValue axis_v = v.at("axis", "the rotation axis [x, y, z]");
  const glm::dvec3 axis = axis_v.vec3("the rotation axis");
  if (!(glm::length(axis) > 1e-12)) axis_v.fail("a non-zero rotation axis");
  const double angle = v.at("angle_deg", "the rotation angle in degrees").number("an angle in degrees");
  return glm::angleAxis(angle * kDegree, glm::normalize(axis));
}

ScenePose read_pose(const JsonValue& v) {
  v.expect_keys({"position_m", "orientation"});
  ScenePose p;
  if (const auto x = v.find("position_m")) p.position_m = x->vec3("a position in metres");
  if (const auto o = v.find("orientation")) p.orientation = read_orientation(*o);
  return p;
}

std::uint32_t read_material_name(const Context& c, const JsonValue& v) {
  const std::string name = v.string("the name of a material of \"materials\"");
  for (std::size_t i = 0; i < c.scene.materials.size(); ++i) {
    if (c.scene.materials[i].name == name) return static_cast<std::uint32_t>(i);
  }
  v.fail_with("no material named \"" + name + "\"" + did_you_mean(name, names_of(c.scene.materials)) +
              "; define it under \"materials\"");
}

std::uint32_t read_object_name(const Context& c, const JsonValue& v, bool dynamic_only) {
  const std::string name = v.string("the name of an object of \"objects\"");
  std::vector<std::string_view> known;
  for (std::size_t i = 0; i < c.scene.objects.size(); ++i) {
    const SceneObject& o = c.scene.objects[i];
    if (o.name == name) {
      if (dynamic_only && o.motion != Motion::dynamic) {
        v.fail_with("object \"" + name + "\" is not dynamic: forces and torques act on dynamic objects only");
      }
      return static_cast<std::uint32_t>(i);
    }
    known.push_back(o.name);
  }
  v.fail_with("no object named \"" + name + "\"" + did_you_mean(name, known));
}

KeyframeList read_keyframes(const JsonValue& v, const std::vector<std::string_view>& keyframe_keys, std::size_t max_keyframes,
                            const std::function<void(const JsonValue& keyframe, double time_s)>& each) {
  v.expect_keys({"interpolation", "loop", "keyframes"});
  KeyframeList list;
  if (const auto i = v.find("interpolation")) list.minimum_jerk = i->choice({"linear", "minimum_jerk"}) == "minimum_jerk";
  if (const auto l = v.find("loop")) list.loop = l->boolean();
  const auto keys = v.at("keyframes", "an array of keyframes {\"t_s\", ...}").elements("an array of keyframes", 1, max_keyframes);
  double previous = -1.0;
  for (const JsonValue& k : keys) {
    k.expect_keys(keyframe_keys);
    const JsonValue t = k.at("t_s", "the keyframe's time in seconds");
    const double time = t.non_negative("a time in seconds, 0 or later");
    if (!(time > previous)) t.fail("a time later than the keyframe before (" + std::to_string(previous) + " s)");
    previous = time;
    each(k, time);
  }
  if (list.loop && keys.size() < 2) v.fail_with("a looping path needs at least two keyframes");
  return list;
}

std::string read_named_file(const std::string& path, std::size_t max_bytes, std::string_view what) {
  try {
    return haptics::read_regular_file(path, max_bytes, what);
  } catch (const std::invalid_argument& e) {
    throw SceneError(e.what());
  }
}

void read_materials(Context& c, const JsonValue& v) {
  if (!v.is_object()) v.fail("an object of named materials, e.g. {\"rubber\": {\"static_friction\": 0.9}}");
  for (const auto& item : v.raw().items()) {
    const JsonValue m = v.at(item.key(), "a material");
    m.expect_keys({"static_friction", "dynamic_friction", "restitution", "rolling_friction_m", "torsional_friction_m",
                   "torsion_patch"});
    SceneMaterial out;
    out.name = item.key();
    if (const auto x = m.find("static_friction")) out.static_friction = x->number_in(0.0, 10.0, "a friction coefficient from 0 to 10");
    if (const auto x = m.find("dynamic_friction")) {
      out.dynamic_friction = x->number_in(0.0, 10.0, "a friction coefficient from 0 to 10");
    } else {
      out.dynamic_friction = std::min(out.dynamic_friction, out.static_friction);
    }
    if (const auto x = m.find("restitution")) out.restitution = x->number_in(0.0, 1.0, "a restitution from 0 to 1");
    if (const auto x = m.find("rolling_friction_m")) out.rolling_friction_m = x->number_in(0.0, 0.1, "a length from 0 to 0.1 m");
    if (const auto x = m.find("torsional_friction_m")) {
      out.torsional_friction_m = x->number_in(0.0, 0.1, "a length from 0 to 0.1 m");
    }
    if (const auto p = m.find("torsion_patch")) {
      p->expect_keys({"pressure", "radius_m", "coefficient", "exponent"});
      if (const auto x = p->find("pressure")) {
        out.patch.pressure = x->choice({"uniform", "hertz"}) == "hertz" ? TorsionPatch::Pressure::hertz
                                                                         : TorsionPatch::Pressure::uniform;
      }
      if (p->has("radius_m") == (p->has("coefficient") || p->has("exponent"))) {
        p->fail("either {\"radius_m\": a} (a constant patch) or {\"coefficient\": c, \"exponent\": g} (a = c f_n^g)");
      }
      if (const auto x = p->find("radius_m")) {
        out.patch.coefficient = x->number_in(0.0, 0.05, "a patch radius from 0 to 0.05 m");
      } else {
        out.patch.coefficient = p->at("coefficient", "c of a = c f_n^g").non_negative("a non-negative coefficient");
        out.patch.exponent = p->at("exponent", "g of a = c f_n^g").number_in(0.0, 1.0 / 3.0, "an exponent from 0 to 1/3");
      }
    }
    c.scene.materials.push_back(out);
  }
}

}  // namespace loader

SceneDescription parse_scene(std::string_view text, const std::string& file, const std::string& base_dir, const LoadOptions& options) {
  const nlohmann::json doc = parse_json(text, file);
  SceneDescription scene;
  scene.file = file;
  loader::Context c{scene, base_dir, options, {}, 0};
  const JsonValue top(doc, "", scene.file);
  top.expect_keys({"graspsim_scene", "name", "description", "gravity_m_per_s2", "time_step_s", "duration_s",
                   "materials", "objects", "hand", "fingers", "forces", "camera", "outputs", "simulation", "expect", "expect_hash"});
  if (const auto v = top.find("graspsim_scene")) v->integer_in(1, 1, "the scene format version, 1");
  if (const auto v = top.find("name")) scene.name = v->string("a name");
  if (const auto v = top.find("description")) scene.description = v->string("a description");
  if (const auto v = top.find("gravity_m_per_s2")) {
    scene.gravity_m_per_s2 = v->vec3("gravity in m/s^2");
    if (!(glm::length(scene.gravity_m_per_s2) <= 100.0)) v->fail("gravity of at most 100 m/s^2");
  }
  if (const auto v = top.find("time_step_s")) scene.time_step_s = v->number_in(1e-5, 0.01, "a time step from 1e-5 to 0.01 s");
  if (const auto v = top.find("duration_s")) {
    scene.duration_s = v->number_in(0.0, kMaxDurationS, "a duration from 0 to " + std::to_string(int(kMaxDurationS)) + " s");
  }
  if (const auto v = top.find("materials")) loader::read_materials(c, *v);
  if (scene.materials.empty()) {
    SceneMaterial fallback;
    fallback.name = "default";
    scene.materials.push_back(fallback);
  }
  loader::read_objects(c, top.at("objects", "an array of objects"));
  if (const auto v = top.find("hand")) loader::read_hand(c, *v);
  if (const auto v = top.find("fingers")) loader::read_fingers(c, *v);
  if (const auto v = top.find("forces")) loader::read_wrenches(c, *v);
  if (const auto v = top.find("camera")) loader::read_camera(c, *v);
  if (const auto v = top.find("outputs")) loader::read_outputs(c, *v);
  if (const auto v = top.find("simulation")) loader::read_simulation(c, *v);
  if (const auto v = top.find("expect")) loader::read_expectations(c, *v);
  if (const auto v = top.find("expect_hash")) scene.expect_hash = loader::read_expect_hash(*v);
  return scene;
}

std::vector<NamedFile> files_of(const SceneDescription& scene) {
  std::vector<NamedFile> out;
  if (!scene.file.empty()) out.push_back({"the scene", scene.file});
  for (const SceneObject& o : scene.objects) {
    const auto* m = std::get_if<MeshShape>(&o.shape);
    if (m == nullptr) continue;
    out.push_back({"the mesh of \"" + o.name + "\"", m->file});
    if (!m->convex_parts_file.empty()) out.push_back({"the convex parts of \"" + o.name + "\"", m->convex_parts_file});
  }
  for (std::size_t i = 0; i < scene.fingers.size(); ++i) {
    const DeviceDescription& d = scene.fingers[i].device;
    const std::string finger = "finger " + std::to_string(i);
    if (!d.trajectory.file.empty()) out.push_back({"the trajectory of " + finger, d.trajectory.file});
    for (const auto& [key, value] : d.options)
      if (key == "file" || key == "firmware") out.push_back({"the " + key + " of " + finger + "'s device", value});
  }
  return out;
}

SceneDescription load_scene(const std::string& path, const LoadOptions& options) {
  const std::string text = loader::read_named_file(path, kMaxSceneFileBytes, "scene file");
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  return parse_scene(text, path, dir.string(), options);
}

}  // namespace graspsim::scenes
