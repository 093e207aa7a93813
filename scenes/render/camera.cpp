// The camera and the interest box.
#include "scenes/render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "avatar/controller.hpp"

namespace graspsim::render {
namespace {

void grow(Bounds& b, bool& empty, const glm::dvec3& p) {
  if (empty) {
    b.lo = b.hi = p;
    empty = false;
    return;
  }
  b.lo = glm::min(b.lo, p);
  b.hi = glm::max(b.hi, p);
}

}  // namespace

double Bounds::radius() const { return 0.5 * glm::length(hi - lo); }

Bounds interest_bounds(const scenes::SessionModel& model) {
  Bounds b;
  bool empty = true;
  for (std::size_t i = 0; i < model.scene.objects.size(); ++i) {
    const scenes::SceneObject& o = model.scene.objects[i];
    if (std::holds_alternative<scenes::PlaneShape>(o.shape)) continue;
    const sim::Body& body = model.sim.body(static_cast<sim::BodyId>(i));
    for (const glm::dvec3& v : body.mesh.vertices_m) {
      // body frame -> shape frame -> world at the start pose
      const glm::dvec3 s = glm::conjugate(body.shape_in_body.orientation) * (v - body.shape_in_body.position_m);
      grow(b, empty, o.pose.position_m + o.pose.orientation * s);
    }
  }
  if (model.hand && model.hand_mesh) {
    // the hand where the run starts it
    avatar::SkinnedHand skinned = avatar::make_skinned_hand(*model.hand_mesh);
    avatar::skin_hand(*model.hand_mesh, model.hand_start.q, avatar::wrist_pose(*model.hand, model.hand_start), skinned);
    for (const glm::dvec3& p : skinned.positions_m) grow(b, empty, p);
  }
  for (const scenes::FingerDescription& f : model.scene.fingers) {
    if (f.device.trajectory.keyframes.empty()) continue;
    const scenes::DeviceMap& m = f.device.map;
    grow(b, empty, m.offset_m + m.scale * (m.orientation * f.device.trajectory.keyframes.front().position_m));
  }
  if (empty) b = Bounds{glm::dvec3(-0.1), glm::dvec3(0.1)};
  // never thinner than a few centimetres, so a lone object still gets a sensible view
  const glm::dvec3 c = b.centre();
  const glm::dvec3 half = glm::max(0.5 * (b.hi - b.lo), glm::dvec3(0.03));
  return Bounds{c - half, c + half};
}

scenes::Camera camera_for(const scenes::SessionModel& model) {
  if (model.scene.camera.given) return model.scene.camera;
  const Bounds b = interest_bounds(model);
  scenes::Camera c;
  c.target_m = b.centre();
  const double fov = c.field_of_view_deg * std::numbers::pi / 180.0;
  const double distance = b.radius() / std::sin(0.5 * fov) / 0.75;
  c.position_m = c.target_m + distance * glm::normalize(glm::dvec3(0.3, -1.0, 0.65));
  return c;
}

ViewMatrices view_matrices(const scenes::Camera& camera, double aspect, const Bounds& interest) {
  ViewMatrices m;
  m.view = glm::lookAt(camera.position_m, camera.target_m, camera.up);
  const double d = glm::length(interest.centre() - camera.position_m);
  const double r = interest.radius();
  // near plane in front of everything of interest (and never behind the eye), far past the table's visible part
  const double near_m = std::clamp(d - 2.0 * r, 0.01, 1.0);
  const double far_m = d + 10.0 * r + 1.0;
  m.projection = glm::perspective(camera.field_of_view_deg * std::numbers::pi / 180.0, aspect, near_m, far_m);
  return m;
}

}  // namespace graspsim::render
