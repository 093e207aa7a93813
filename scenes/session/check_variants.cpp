// Expectations over a scene turned about gravity (check_variants.hpp).
#include "scenes/session/check_variants.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "scenes/session/check_columns.hpp"

namespace graspsim::scenes {

using check_detail::number;

SceneDescription turned_about_gravity(const SceneDescription& scene, double angle_rad) {
  const double g = glm::length(scene.gravity_m_per_s2);
  // the turn is about the direction gravity points along (up = -gravity), through the origin
  const glm::dvec3 up = g > 0.0 ? -scene.gravity_m_per_s2 / g : glm::dvec3(0.0, 0.0, 1.0);
  const glm::dquat q = glm::angleAxis(angle_rad, up);
  const auto turn = [&](ScenePose& p) {
    p.position_m = q * p.position_m;
    p.orientation = glm::normalize(q * p.orientation);
  };
  SceneDescription s = scene;
  for (SceneObject& o : s.objects) {
    turn(o.pose);
    o.velocity_m_per_s = q * o.velocity_m_per_s;
    o.angular_velocity_rad_per_s = q * o.angular_velocity_rad_per_s;
    for (PoseKeyframe& k : o.path.keyframes) turn(k.pose);
  }
  // x_world = offset + scale R x_device becomes q x_world: the offset and R turn with it
  const auto turn_map = [&](DeviceMap& m) {
    m.offset_m = q * m.offset_m;
    m.orientation = glm::normalize(q * m.orientation);
  };
  // a glove's fingers beside a wrist device are placed by the palm (their map must stay bare:
  // session_compile), so they turn with the palm, not by their own map
  const bool wrist_device = s.hand && s.hand->wrist_from && s.hand->wrist_from->device;
  for (FingerDescription& f : s.fingers) {
    if (!(wrist_device && f.device.backend == "glove")) turn_map(f.device.map);
  }
  if (s.hand) turn(s.hand->wrist);
  // a wrist device's palm, exp(R r) start, turns with R and the start
  if (wrist_device) turn_map(s.hand->wrist_from->device->map);
  for (ScheduledWrench& w : s.wrenches) {  // point_m is in the object's frame: it turns with it
    w.force_n = q * w.force_n;
    w.torque_n_m = q * w.torque_n_m;
  }
  s.camera.position_m = q * s.camera.position_m;
  s.camera.target_m = q * s.camera.target_m;
  s.camera.up = q * s.camera.up;
  for (Expectation& e : s.expectations) e.axis = q * e.axis;
  return s;
}

void check_variants(const SceneDescription& scene, const RunOptions& options, std::vector<ExpectationResult>& results) {
  for (std::size_t i = 0; i < scene.expectations.size() && i < results.size(); ++i) {
    const Expectation& e = scene.expectations[i];
    if (e.turned_about_gravity_rad.empty()) continue;
    ExpectationResult& res = results[i];
    double lo = res.measured, hi = res.measured;
    bool all_passed = res.passed;
    for (const double angle : e.turned_about_gravity_rad) {
      SceneDescription turned = turned_about_gravity(scene, angle);
      turned.expectations = {turned.expectations[i]};
      turned.expectations[0].turned_about_gravity_rad.clear();
      const RunResult run = run_scene(std::move(turned), options);
      const std::vector<ExpectationResult> r = evaluate_expectations(*run.model, run.recording);
      const bool stopped = run.loop.reason != haptics::StopReason::requested || !run.session_error.empty();
      all_passed = all_passed && !stopped && r[0].passed;
      lo = std::min(lo, r[0].measured);
      hi = std::max(hi, r[0].measured);
    }
    const double spread = hi - lo;
    res.passed = all_passed && spread <= e.within;  // NaN spread fails
    res.bound += ", spread <= " + number(e.within);
    res.detail += "; with " + std::to_string(e.turned_about_gravity_rad.size()) + " turns about gravity: from " + number(lo) +
                  " to " + number(hi) + ", spread " + number(spread) + (all_passed ? "" : ", a variant failed its bound");
  }
}

}  // namespace graspsim::scenes
