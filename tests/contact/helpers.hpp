#pragma once
// Small builders shared by the contact tests: a model from meshes and fingers, and a driver that
// ticks it with fixed poses.
#include <cstdint>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "contact/contact_model.hpp"
#include "contact/contact_state.hpp"
#include "contact/primitive_meshes.hpp"
#include "sim/sim.hpp"

namespace graspsim::contact::test {

/// One body per mesh, all with material 0 (mu_s, mu_d), and the given fingers.
inline ContactModelSettings settings_for(std::vector<TriangleMesh> meshes, std::vector<FingerSettings> fingers,
                                         double mu_s = 0.0, double mu_d = 0.0) {
  ContactModelSettings s;
  for (std::uint32_t i = 0; i < meshes.size(); ++i) {
    s.body_mesh.push_back(i);
    s.body_material.push_back(0);
  }
  s.meshes = std::move(meshes);
  s.materials = {Material{mu_s, mu_d}};
  s.fingers = std::move(fingers);
  return s;
}

inline FingerSettings finger(double radius_m, double k = 1000.0, double b = 0.0) {
  FingerSettings f;
  f.radius_m = radius_m;
  f.stiffness_n_per_m = k;
  f.damping_ns_per_m = b;
  f.soft.torsional_stiffness_n_m_per_rad = 0.0;
  return f;
}

/// A square ground of half width w at z = 0: a flat box whose top face is z = 0.
inline TriangleMesh ground_mesh(double w = 0.2) {
  TriangleMesh m = box_mesh({w, w, 0.01}, 1);
  for (glm::dvec3& v : m.vertices_m) v.z -= 0.01;
  return m;
}

/// Ticks the model with every body at the origin (or the given poses).
struct Driver {
  const ContactModel& model;
  ContactState state;
  std::vector<BodyPose> poses;
  std::vector<BodyWrench> wrenches;
  explicit Driver(const ContactModel& m) : model(m), state(m), poses(m.body_count()), wrenches(m.body_count()) {}
  ContactStatus tick(std::span<const glm::dvec3> devices, double dt_s = 1e-3) {
    for (BodyWrench& w : wrenches) w = BodyWrench{};
    return update(model, poses, devices, dt_s, state, wrenches);
  }
  ContactStatus tick(const glm::dvec3& device, double dt_s = 1e-3) { return tick(std::span(&device, 1), dt_s); }
  const ProxyRecord& record(std::size_t i = 0) const { return state.proxies[i].record; }
};

/// sim's model of one free sphere named "ball" (mu_s = mu_d = mu, no restitution).
inline sim::Model ball_model(double radius_m, double mass_kg, double mu) {
  sim::ModelBuilder builder;
  sim::BodySettings ball;
  ball.shape = sim::SphereSettings{radius_m};
  ball.mass_kg = mass_kg;
  ball.material = {mu, mu, 0.0};
  ball.name = "ball";
  builder.add_body(ball);
  return builder.build();
}

/// Bisects the factor in [0.8, 1.2] at which `holds` turns true (to 0.1 %); it must fail at 0.8
/// and hold at 1.2.
template <class Holds>
double bisect_threshold(Holds holds) {
  double fails = 0.8, held = 1.2;
  EXPECT_FALSE(holds(fails));
  EXPECT_TRUE(holds(held));
  while (held - fails > 0.002) {
    const double mid = 0.5 * (fails + held);
    (holds(mid) ? held : fails) = mid;
  }
  return 0.5 * (fails + held);
}

/// Prints the state hash at the end of a seeded run, so that a change meant to keep every answer
/// (a refactor) can be checked bit for bit: grep the test output for "state hash".
inline void print_state_hash(const char* run, std::uint64_t hash) {
  std::printf("state hash %s: %016llx\n", run, static_cast<unsigned long long>(hash));
}

}  // namespace graspsim::contact::test
