// The contact state's own operations: sizing, placing a proxy, forgetting motion, the hash.
#include "contact/contact_state.hpp"

#include "sim/hash.hpp"

namespace graspsim::contact {

ContactState::ContactState(const ContactModel& model)
    : proxies(model.finger_count()),
      scene(model.proximity(), 1u << 14, model.finger_count()),
      model(&model),
      last_poses(model.body_count()),
      coupling(model.finger_count(), model.body_count()),
      predictions(model.body_count()) {}

void ContactState::place_proxy(std::size_t i, const glm::dvec3& world_point_m) {
  ProxyState& ps = proxies[i];
  ps = ProxyState{};
  ps.position_m = world_point_m;
  ps.placed = true;
  ps.last_proxy_world_m = world_point_m;
  ps.last_device_m = world_point_m;
}

void ContactState::forget_motion() {
  have_last_poses = false;
  for (BodyPrediction& p : predictions) p.valid = false;
  // each proxy starts again where it was, as if just placed: no velocity across the jump, and the
  // start rule, since a body may have landed on it (or its own may have moved off under it)
  for (std::size_t i = 0; i < proxies.size(); ++i) {
    if (proxies[i].placed) place_proxy(i, proxies[i].last_proxy_world_m);
  }
}

std::uint64_t ContactState::hash() const {
  sim::Fnv1a h;
  const auto vec = [&h](const glm::dvec3& v) { h.bytes(&v.x, sizeof(double) * 3); };
  const auto quat = [&h](const glm::dquat& q) {
    const double wxyz[4] = {q.w, q.x, q.y, q.z};
    h.value_of(wxyz);
  };
  for (const ProxyState& p : proxies) {
    vec(p.position_m);
    h.value_of(p.anchor_body);
    const unsigned char flags[4] = {p.placed, p.has_velocity, p.slipping, p.torsion_slipping};
    h.value_of(flags);
    vec(p.last_proxy_world_m);
    vec(p.last_device_m);
    h.value_of(p.torsion_proxy_rad);
    h.value_of(p.torsion_relative_rad);
    h.value_of(p.torsion_rate_rad_per_s);
    quat(p.last_anchor_orientation);
    // what the next update reads of the last record: whether it touched, and along which normal
    h.value_of(static_cast<unsigned char>(p.record.in_contact));
    vec(p.record.normal);
  }
  // the last update's poses decide which bodies moved into a proxy at the next
  h.value_of(static_cast<unsigned char>(have_last_poses));
  for (std::uint32_t b = 0; b < last_poses.size(); ++b) {
    vec(scene.pose(b).position_m);
    quat(scene.pose(b).orientation);
  }
  // and the coupling solve its predictions
  // (only those it made: a state that never solved hashes as before there was a solve)
  for (std::uint32_t b = 0; b < predictions.size(); ++b) {
    const BodyPrediction& p = predictions[b];
    if (!p.valid) continue;
    h.value_of(b);
    vec(p.start_linear_m_per_s);
    vec(p.start_angular_rad_per_s);
    vec(p.end_linear_m_per_s);
    vec(p.end_angular_rad_per_s);
  }
  return h.value;
}

}  // namespace graspsim::contact
