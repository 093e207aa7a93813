// The scene's objects: shapes (primitives, hulls, glTF meshes), motion, mass, material, colour,
// and the keyframed paths of kinematic objects.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>

#include "haptics/file_io.hpp"
#include "scenes/format/gltf_mesh.hpp"
#include "scenes/format/scene_loader.hpp"
#include "scenes/format/scene_loader_parts.hpp"

namespace graspsim::scenes::loader {
namespace {

constexpr std::size_t kMaxHullPoints = 100000;
constexpr double kMaxSize = 10.0;  // m: larger is a unit slip (millimetres given as metres)

double length_m(const JsonValue& v, const char* what) {
  return v.number_in(1e-5, kMaxSize, std::string("a ") + what + " from 1e-5 to 10 m");
}

std::vector<glm::dvec3> read_points(const JsonValue& v, double scale) {
  std::vector<glm::dvec3> out;
  for (const JsonValue& p : v.elements("an array of at least 4 points [x, y, z] in metres", 4, kMaxHullPoints)) {
    out.push_back(p.vec3("a point in metres") * scale);
  }
  return out;
}

MeshShape read_mesh(const Context& c, const JsonValue& v) {
  MeshShape m;
  const JsonValue file = v.at("file", "the path of a glTF 2.0 file (.glb or .gltf), relative to the scene");
  m.file = c.resolve(file, file.string("a file path"));
  if (const auto s = v.find("scale")) m.scale = s->number_in(1e-4, 1e4, "a scale factor from 1e-4 to 1e4");
  auto cached = c.meshes.find(m.file);
  if (cached == c.meshes.end()) {
    cached = c.meshes.emplace(m.file, load_gltf_mesh(m.file)).first;
    ++c.mesh_reads;
  }
  LoadedMesh loaded = cached->second;  // a copy: each object scales its own
  for (glm::dvec3& x : loaded.vertices_m) x *= m.scale;
  require_solid_mesh(loaded, m.file);
  m.vertices_m = std::move(loaded.vertices_m);
  m.triangles = std::move(loaded.triangles);
  if (const auto parts = v.find("convex_parts")) {
    // inline, or a JSON file of the same array beside the scene
    nlohmann::json from_file;
    std::string file_name;
    std::optional<JsonValue> list = parts;
    if (parts->is_string()) {
      file_name = c.resolve(*parts, parts->string("a .json file of convex parts"));
      const std::string text = read_named_file(file_name, kMaxSceneFileBytes, "convex parts file");
      from_file = parse_json(text, file_name);
      list.emplace(from_file, "", file_name);
      m.convex_parts_file = file_name;
    }
    for (const JsonValue& part : list->elements("an array of convex parts, each an array of at least 4 points", 1, 256)) {
      m.convex_parts_m.push_back(read_points(part, m.scale));
    }
  }
  return m;
}

SceneShape read_shape(const Context& c, const JsonValue& v) {
  const JsonValue type = v.at("type", "the shape type: sphere, box, capsule, hull, plane or mesh");
  const std::string t = type.choice({"sphere", "box", "capsule", "hull", "plane", "mesh"});
  if (t == "sphere") {
    v.expect_keys({"type", "radius_m"});
    return SphereShape{length_m(v.at("radius_m", "the radius in metres"), "radius")};
  }
  if (t == "box") {
    v.expect_keys({"type", "half_extents_m", "size_m"});
    if (v.has("half_extents_m") == v.has("size_m")) v.fail("a box with either \"half_extents_m\" or \"size_m\" (full edges)");
    const bool half = v.has("half_extents_m");
    const JsonValue e = half ? v.at("half_extents_m", "") : v.at("size_m", "");
    glm::dvec3 h = e.vec3(half ? "half extents in metres" : "edge lengths in metres") * (half ? 1.0 : 0.5);
    if (!(std::min({h.x, h.y, h.z}) >= 0.5e-5 && std::max({h.x, h.y, h.z}) <= kMaxSize)) e.fail("positive extents up to 10 m");
    return BoxShape{h};
  }
  if (t == "capsule") {
    v.expect_keys({"type", "radius_m", "half_height_m"});
    return CapsuleShape{length_m(v.at("radius_m", "the radius in metres"), "radius"),
                        length_m(v.at("half_height_m", "half the length of the axis segment, metres"), "half height")};
  }
  if (t == "hull") {
    v.expect_keys({"type", "points_m"});
    return HullShape{read_points(v.at("points_m", "the points whose convex hull is the shape"), 1.0)};
  }
  if (t == "plane") {
    v.expect_keys({"type", "half_size_m"});
    PlaneShape p;
    if (const auto s = v.find("half_size_m")) p.half_size_m = s->number_in(0.01, 100.0, "a half size from 0.01 to 100 m");
    return p;
  }
  v.expect_keys({"type", "file", "scale", "convex_parts"});
  return read_mesh(c, v);
}

std::array<double, 3> read_colour(const JsonValue& v) {
  std::array<double, 3> rgb{};
  if (v.is_string()) {
    const std::string s = v.string("a colour");
    unsigned r = 0, g = 0, b = 0;
    char rest = 0;
    if (s.size() != 7 || std::sscanf(s.c_str(), "#%2x%2x%2x%c", &r, &g, &b, &rest) != 3) v.fail("a colour \"#rrggbb\" or [r, g, b] from 0 to 1");
    return {r / 255.0, g / 255.0, b / 255.0};
  }
  const auto e = v.elements("a colour \"#rrggbb\" or [r, g, b] from 0 to 1", 3, 3);
  for (int i = 0; i < 3; ++i) rgb[static_cast<std::size_t>(i)] = e[static_cast<std::size_t>(i)].number_in(0.0, 1.0, "a colour component from 0 to 1");
  return rgb;
}

KinematicPath read_path(const JsonValue& v) {
  KinematicPath path;
  const KeyframeList list = read_keyframes(v, {"t_s", "position_m", "orientation"}, 100000, [&](const JsonValue& k, double t) {
    PoseKeyframe key;
    key.time_s = t;
    if (const auto p = k.find("position_m")) key.pose.position_m = p->vec3("a position in metres");
    if (const auto o = k.find("orientation")) key.pose.orientation = read_orientation(*o);
    path.keyframes.push_back(key);
  });
  path.interpolation = list.minimum_jerk ? haptics::Interpolation::minimum_jerk : haptics::Interpolation::linear;
  path.loop = list.loop;
  return path;
}

bool valid_name(const std::string& s) {
  return !s.empty() && s.size() <= 64 &&
         std::all_of(s.begin(), s.end(), [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'; });
}

SceneObject read_object(const Context& c, const JsonValue& v) {
  v.expect_keys({"name", "shape", "motion", "pose", "velocity_m_per_s", "angular_velocity_rad_per_s", "mass_kg",
                 "density_kg_per_m3", "material", "colour", "path"});
  SceneObject o;
  const JsonValue name = v.at("name", "a name of letters, digits, '_' or '-'");
  o.name = name.string("a name");
  if (!valid_name(o.name)) name.fail("a name of 1 to 64 letters, digits, '_' or '-' (it names forces.csv columns)");
  for (const SceneObject& other : c.scene.objects) {
    if (other.name == o.name) name.fail_with("a second object named \"" + o.name + "\": names must be unique");
  }
  o.shape = read_shape(c, v.at("shape", "a shape {\"type\": ...}"));
  const bool plane = std::holds_alternative<PlaneShape>(o.shape);
  if (const auto m = v.find("motion")) {
    const std::string s = m->choice({"static", "dynamic", "kinematic"});
    o.motion = s == "static" ? Motion::static_body : s == "dynamic" ? Motion::dynamic : Motion::kinematic;
    if (plane && o.motion != Motion::static_body) m->fail_with("a plane is always static");
  } else if (plane) {
    o.motion = Motion::static_body;
  }
  if (const auto p = v.find("pose")) {
    if (o.motion == Motion::kinematic) p->fail_with("a kinematic object takes its pose from its \"path\": remove \"pose\"");
    o.pose = read_pose(*p);
  }
  const auto path = v.find("path");
  if (o.motion == Motion::kinematic) {
    if (!path) v.fail_with("missing key \"path\": a kinematic object moves along keyframes");
    o.path = read_path(*path);
    o.pose = o.path.keyframes.front().pose;
  } else if (path) {
    path->fail_with("only kinematic objects (\"motion\": \"kinematic\") follow a path");
  }
  const bool dynamic = o.motion == Motion::dynamic;
  const auto only_dynamic = [&](const char* key) {
    const auto x = v.find(key);
    if (x && !dynamic) x->fail_with(std::string("\"") + key + "\" is for dynamic objects only");
    return x;
  };
  if (const auto x = only_dynamic("velocity_m_per_s")) o.velocity_m_per_s = x->vec3("a velocity in m/s");
  if (const auto x = only_dynamic("angular_velocity_rad_per_s")) o.angular_velocity_rad_per_s = x->vec3("an angular velocity in rad/s");
  const auto mass = only_dynamic("mass_kg");
  const auto density = only_dynamic("density_kg_per_m3");
  if (mass && density) density->fail_with("give \"mass_kg\" or \"density_kg_per_m3\", not both");
  if (mass) o.mass_kg = mass->number_in(1e-6, 1e4, "a mass from 1e-6 to 1e4 kg");
  if (density) o.density_kg_per_m3 = density->number_in(1.0, 1e5, "a density from 1 to 1e5 kg/m^3");
  if (const auto m = v.find("material")) o.material = read_material_name(c, *m);
  if (const auto col = v.find("colour")) o.colour = read_colour(*col);
  return o;
}

}  // namespace

void read_objects(Context& c, const JsonValue& v) {
  for (const JsonValue& o : v.elements("an array of objects", 0, 10000)) c.scene.objects.push_back(read_object(c, o));
}

}  // namespace graspsim::scenes::loader
