#include "contact/sim_bridge.hpp"

#include <stdexcept>
#include <string>

#include "sim/step.hpp"

namespace graspsim::contact {

ContactModelSettings contact_settings_from_sim(const sim::Model& model, std::vector<FingerSettings> fingers,
                                               const std::vector<Material>& finger_materials) {
  ContactModelSettings s;
  s.materials.clear();
  for (sim::BodyId b = 0; b < model.body_count(); ++b) {
    const sim::Body& body = model.body(b);
    if (body.mesh.triangles.empty()) {
      s.body_mesh.push_back(kNoMesh);
    } else {
      s.body_mesh.push_back(static_cast<std::uint32_t>(s.meshes.size()));
      s.meshes.push_back(body.mesh);
    }
    s.body_material.push_back(b);
    s.materials.push_back(Material{body.material.static_friction, body.material.dynamic_friction});
  }
  const auto offset = static_cast<std::uint32_t>(s.materials.size());
  for (const Material& m : finger_materials) s.materials.push_back(m);
  for (std::size_t f = 0; f < fingers.size(); ++f) {
    if (fingers[f].material >= finger_materials.size()) {
      throw std::invalid_argument("contact_settings_from_sim: finger " + std::to_string(f) + " uses material " +
                                  std::to_string(fingers[f].material) + " but only " +
                                  std::to_string(finger_materials.size()) + " finger materials were given");
    }
    fingers[f].material += offset;
  }
  s.fingers = std::move(fingers);
  return s;
}

namespace {

void read_poses(const sim::State& sim_state, std::span<BodyPose> out) {
  for (std::size_t b = 0; b < out.size(); ++b) out[b] = sim_state.pose(static_cast<sim::BodyId>(b));
}

}  // namespace

SimContact::SimContact(const ContactModel& model)
    : model_(model), poses_(model.body_count()), wrenches_(model.body_count()) {}

ContactStatus SimContact::update(const sim::State& sim_state, std::span<const glm::dvec3> device_points_in,
                                 double dt_s, ContactState& state) {
  for (BodyWrench& w : wrenches_) w = BodyWrench{};
  if (sim_state.position_m.size() != poses_.size()) return ContactStatus::bad_input;
  read_poses(sim_state, poses_);
  return contact::update(model_, poses_, device_points_in, dt_s, state, wrenches_);
}

std::string SimContact::explain_bad_input(const sim::State& sim_state, std::span<const glm::dvec3> device_points_in,
                                          double dt_s, const ContactState& state) const {
  if (sim_state.position_m.size() != poses_.size()) {
    return "contact update: the sim state holds " + std::to_string(sim_state.position_m.size()) +
           " bodies and the contact model " + std::to_string(poses_.size()) +
           ": build the contact model from the sim model this state belongs to (contact_settings_from_sim)";
  }
  std::vector<BodyPose> poses(poses_.size());
  read_poses(sim_state, poses);
  return contact::explain_bad_input(model_, poses, device_points_in, dt_s, state, wrenches_);
}

void SimContact::apply(const sim::Model& sim_model, sim::State& sim_state) const {
  for (sim::BodyId b = 0; b < wrenches_.size(); ++b) {
    if (sim_model.body(b).motion != sim::MotionType::dynamic) continue;
    // the torque is already about the centre of mass, so the force goes through it
    sim::apply_force(sim_model, sim_state, b, wrenches_[b].force_n);
    sim::apply_torque(sim_model, sim_state, b, wrenches_[b].torque_nm);
  }
}

}  // namespace graspsim::contact
