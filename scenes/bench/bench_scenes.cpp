// The benchmark's scenes, built in code from the paper demo (bench_scenes.hpp).
#include "scenes/bench/bench_scenes.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "contact/contact_model.hpp"
#include "contact/primitive_meshes.hpp"
#include "scenes/format/default_scene.hpp"
#include "scenes/format/scene_loader.hpp"

namespace graspsim::scenes {
namespace {

constexpr double kHoldFromS = 5.5;       // the demo's first hold ends here; the pinch keeps it
constexpr double kBallRadiusM = 0.02;
constexpr double kOpenRadiusM = 0.045;   // the demo's devices: open around the ball
constexpr double kSqueezeRadiusM = 0.027;  // and 1 mm into it (an 8 mm finger)

SceneDescription demo() { return parse_scene(default_scene_json(true), "<built-in paper demo, left hand>", ""); }

std::size_t object_named(const SceneDescription& s, const std::string& name) {
  for (std::size_t i = 0; i < s.objects.size(); ++i)
    if (s.objects[i].name == name) return i;
  throw std::logic_error("the built-in demo has no object " + name);
}

void remove_object(SceneDescription& s, const std::string& name) {
  s.objects.erase(s.objects.begin() + static_cast<std::ptrdiff_t>(object_named(s, name)));
}

// The demo's first six device keyframes (down, close, squeeze, lift, hold) at azimuth phi
// about the ball's axis: open at 4.5 cm, squeezed at 2.7 cm (1 mm in for an 8 mm finger).
std::vector<FingertipKeyframe> pinch_keyframes(double phi_rad, double squeeze_radius_m = kSqueezeRadiusM) {
  const glm::dvec3 dir(std::cos(phi_rad), std::sin(phi_rad), 0.0);
  const auto at = [&](double t, double radius, double z) {
    FingertipKeyframe k;
    k.time_s = t;
    k.position_m = radius * dir + glm::dvec3(0.0, 0.0, z);
    return k;
  };
  const double squeeze = squeeze_radius_m;
  return {at(0.0, kOpenRadiusM, 0.09), at(1.0, kOpenRadiusM, 0.02), at(1.8, squeeze, 0.02),
          at(2.3, squeeze, 0.02), at(3.5, squeeze, 0.12), at(kHoldFromS, squeeze, 0.12)};
}

FingerDescription finger_like(const FingerDescription& model, int finger, std::vector<FingertipKeyframe> keys) {
  FingerDescription f = model;
  f.finger = finger;
  f.device.where = "<bench scene>: /fingers/" + std::to_string(finger) + "/device";
  f.device.index = -1;
  f.device.trajectory = {};
  f.device.trajectory.keyframes = std::move(keys);
  f.device.trajectory.minimum_jerk = true;
  return f;
}

}  // namespace

SceneDescription pinch_scene() {
  SceneDescription s = demo();
  s.name = "paper demo pinch (left hand): the ball squeezed, lifted 10 cm and held";
  s.expectations.clear();
  for (FingerDescription& f : s.fingers) {
    auto& keys = f.device.trajectory.keyframes;
    while (!keys.empty() && keys.back().time_s > kHoldFromS) keys.pop_back();
  }
  return s;
}

SceneDescription objects_scene(int objects) {
  if (objects < 1) throw std::invalid_argument("objects_scene: at least the ball");
  SceneDescription s = pinch_scene();
  s.name = "pinch with " + std::to_string(objects) + " objects on the table";
  remove_object(s, "cube");
  SceneObject box = s.objects[object_named(s, "ball")];
  box.shape = BoxShape{glm::dvec3(0.02)};
  box.mass_kg = 0.06;
  for (int i = 0; i + 1 < objects; ++i) {
    box.name = "box" + std::to_string(i);
    box.pose.position_m = {0.08 + 0.06 * (i % 10), -0.27 + 0.06 * (i / 10), 0.02};
    s.objects.push_back(box);
  }
  return s;
}

SceneDescription fingers_scene(int fingers) {
  if (fingers < 2 || fingers > 5) throw std::invalid_argument("fingers_scene: 2 to 5 fingers");
  SceneDescription s = pinch_scene();
  s.name = "pinch with " + std::to_string(fingers) + " fingers";
  const FingerDescription thumb = s.fingers.front();
  s.fingers.clear();
  for (int j = 0; j < fingers; ++j) {
    const double phi = -0.5 * std::numbers::pi + 2.0 * std::numbers::pi * j / fingers;
    s.fingers.push_back(finger_like(thumb, j, pinch_keyframes(phi)));
  }
  return s;
}

SceneDescription synergies_scene(int synergies) {
  if (synergies < 1 || synergies > 15) throw std::invalid_argument("synergies_scene: 1 to 15 synergies");
  SceneDescription s = pinch_scene();
  s.name = "pinch with " + std::to_string(synergies) + " synergies";
  s.hand->synergies = synergies;
  s.hand->start_z.clear();
  return s;
}

SceneDescription mesh_pinch_scene(double finger_radius_m) {
  SceneDescription s = pinch_scene();
  s.name = "pinch by fingers of " + std::to_string(finger_radius_m * 1e3).substr(0, 3) + " mm";
  remove_object(s, "cube");
  const FingerDescription model = s.fingers.front();
  s.fingers.clear();
  for (int j = 0; j < 2; ++j) {
    const double phi = j == 0 ? -0.5 * std::numbers::pi : 0.5 * std::numbers::pi;
    FingerDescription f = finger_like(model, j, pinch_keyframes(phi, kBallRadiusM + finger_radius_m - 0.001));
    f.radius_m = finger_radius_m;
    s.fingers.push_back(std::move(f));
  }
  return s;
}

SceneDescription mesh_slide_scene(double finger_radius_m, double duration_s) {
  SceneDescription s = pinch_scene();
  s.name = "fingers of " + std::to_string(finger_radius_m * 1e3).substr(0, 3) + " mm sliding on a static ball";
  remove_object(s, "cube");
  SceneObject& ball = s.objects[object_named(s, "ball")];
  ball.motion = Motion::static_body;
  ball.mass_kg.reset();
  // press 1 mm in, then slide along the equator: phi(t) = phi0 + 0.4 sin(pi (t - 1.5))
  const double press = kBallRadiusM + finger_radius_m - 0.001;
  const FingerDescription model = s.fingers.front();
  s.fingers.clear();
  for (int j = 0; j < 2; ++j) {
    const double phi0 = j == 0 ? -0.5 * std::numbers::pi : 0.5 * std::numbers::pi;
    const auto at = [&](double t, double radius, double phi) {
      FingertipKeyframe k;
      k.time_s = t;
      k.position_m = {radius * std::cos(phi), radius * std::sin(phi), kBallRadiusM};
      return k;
    };
    std::vector<FingertipKeyframe> keys = {at(0.0, kOpenRadiusM, phi0), at(1.0, press, phi0)};
    for (int i = 0; 1.5 + 0.05 * i <= duration_s + 0.05; ++i) {
      const double t = 1.5 + 0.05 * i;
      keys.push_back(at(t, press, phi0 + 0.4 * std::sin(std::numbers::pi * (t - 1.5))));
    }
    FingerDescription f = finger_like(model, j, std::move(keys));
    f.radius_m = finger_radius_m;
    f.device.trajectory.minimum_jerk = false;
    s.fingers.push_back(std::move(f));
  }
  s.duration_s = duration_s;
  return s;
}

void feel_sphere_as_mesh(SessionModel& model, const std::string& object, int rings) {
  const std::size_t b = object_named(model.scene, object);
  const auto* sphere = std::get_if<SphereShape>(&model.scene.objects[b].shape);
  if (sphere == nullptr) throw std::invalid_argument("feel_sphere_as_mesh: " + object + " is not a sphere");
  // the settings back with their meshes (the model keeps them in its proximity world)
  contact::ContactModelSettings settings = model.contact->settings();
  const contact::ProximityModel& proximity = model.contact->proximity();
  settings.meshes.clear();
  for (std::uint32_t body = 0; body < proximity.body_count(); ++body) {
    const std::uint32_t m = proximity.mesh_index_of(body);
    if (m == contact::kNoMesh) continue;
    if (settings.meshes.size() <= m) settings.meshes.resize(m + 1);
    settings.meshes[m] = *proximity.body_mesh(body);
  }
  const auto id = static_cast<std::uint32_t>(b);
  const sim::Pose& in_body = model.sim.body(id).shape_in_body;
  contact::TriangleMesh mesh = contact::sphere_mesh(sphere->radius_m, rings, 2 * rings);
  // turned so that the benchmark's contacts (on the equator, at +-90 degrees) fall inside
  // facets: unturned, every ring count puts a vertex there, and a vertex lies on the sphere
  const glm::dquat turn = glm::angleAxis(0.3, glm::normalize(glm::dvec3(1.0, 2.0, 3.0)));
  for (glm::dvec3& v : mesh.vertices_m) v = in_body.position_m + in_body.orientation * (turn * v);
  // its own mesh, whatever other body shared the tessellation
  settings.body_mesh[b] = static_cast<std::uint32_t>(settings.meshes.size());
  settings.meshes.push_back(std::move(mesh));
  model.contact = std::make_unique<contact::ContactModel>(std::move(settings));
}

}  // namespace graspsim::scenes
