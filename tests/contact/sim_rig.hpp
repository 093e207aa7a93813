#pragma once
// One dynamic sim body felt by haptic fingers through SimContact, for the contact tests that need
// the body to move: the combined tick (contact, its reactions into sim, a test's own force and
// torque, one sim step).
#include <gtest/gtest.h>

#include <memory>
#include <span>
#include <vector>

#include "contact/contact.hpp"
#include "sim/sim.hpp"

namespace graspsim::contact::test {

struct SimRig {
  sim::Model sim_model;
  sim::State sim_state;
  std::unique_ptr<ContactModel> model;
  std::unique_ptr<ContactState> state;
  std::unique_ptr<SimContact> bridge;

  /// felt: a mesh in the body's shape frame to touch instead of the one sim's shape gives.
  SimRig(const sim::BodySettings& body, std::vector<FingerSettings> fingers, const Material& finger_material,
         const TriangleMesh* felt = nullptr) {
    sim::ModelBuilder builder;
    builder.add_body(body);
    sim_model = builder.build();
    sim_state = sim::make_state(sim_model);
    ContactModelSettings settings = contact_settings_from_sim(sim_model, std::move(fingers), {finger_material});
    if (felt != nullptr) {
      TriangleMesh in_body = *felt;
      const sim::Pose& shape = sim_model.body(0).shape_in_body;
      for (glm::dvec3& p : in_body.vertices_m) p = shape.orientation * p + shape.position_m;
      settings.meshes[settings.body_mesh[0]] = std::move(in_body);
      settings.round_surfaces.clear();  // felt on that mesh, not on the shape's exact surface
    }
    model = std::make_unique<ContactModel>(settings);
    state = std::make_unique<ContactState>(*model);
    bridge = std::make_unique<SimContact>(*model);
  }

  void tick(std::span<const glm::dvec3> devices, const glm::dvec3& force_n, const glm::dvec3& torque_n_m) {
    ASSERT_EQ(bridge->update(sim_model, sim_state, devices, 1e-3, *state), ContactStatus::ok);
    ASSERT_EQ(bridge->apply(sim_model, sim_state), ContactStatus::ok);
    sim::apply_force(sim_model, sim_state, 0, force_n);
    sim::apply_torque(sim_model, sim_state, 0, torque_n_m);
    sim::step(sim_model, sim_state);
  }
};

}  // namespace graspsim::contact::test
