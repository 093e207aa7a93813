#include "contact/sim_bridge.hpp"

#include <algorithm>

#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "contact/primitive_meshes.hpp"
#include "sim/mobility.hpp"
#include "sim/step.hpp"

namespace graspsim::contact {
namespace {

// sim draws a half-space (solid z <= 0 of its shape frame) as one square; contact gets a slab under
// that square, as deep as it is wide, so that the ground has an inside: a proxy placed below the
// table top waits instead of being trapped under an open sheet (contact_state.hpp).
TriangleMesh closed_half_space(const sim::Body& body) {
  TriangleMesh slab = body.mesh;  // the top square, outward (up) in the body frame
  const glm::dvec3 down = body.shape_in_body.orientation * glm::dvec3(0.0, 0.0, -1.0);
  const double depth = glm::length(slab.vertices_m[1] - slab.vertices_m[0]);
  const auto top = static_cast<std::uint32_t>(slab.vertices_m.size());
  for (std::uint32_t i = 0; i < top; ++i) slab.vertices_m.push_back(slab.vertices_m[i] + down * depth);
  // the square's corners run counter-clockwise seen from above (0, 1, 2, 3): the bottom reversed
  // and a side per edge, each wound outwards
  slab.triangles.push_back({top + 0, top + 2, top + 1});
  slab.triangles.push_back({top + 0, top + 3, top + 2});
  for (std::uint32_t i = 0; i < top; ++i) {
    const std::uint32_t j = (i + 1) % top;
    slab.triangles.push_back({i, top + i, top + j});
    slab.triangles.push_back({i, top + j, j});
  }
  return slab;
}

// A round primitive's surface within max_radial_error_m, or kMaxRelativeRadialError of its
// radius if that is larger (primitive_meshes.hpp), moved from the shape frame into the body frame.
TriangleMesh round_surface(const sim::Body& body, double max_radial_error_m) {
  const double error_m = std::max(max_radial_error_m, kMaxRelativeRadialError * body.radius_m);
  TriangleMesh mesh = body.kind == sim::ShapeKind::sphere
                          ? sphere_surface_mesh(body.radius_m, error_m)
                          : capsule_surface_mesh(body.radius_m, body.half_height_m, error_m);
  for (glm::dvec3& v : mesh.vertices_m) v = to_world(body.shape_in_body, v);
  return mesh;
}

// The exact surface of a round body (body frame), or none: the segment sim sweeps by its radius.
RoundSurface exact_round(const sim::Body& body) {
  if (body.kind != sim::ShapeKind::sphere && body.kind != sim::ShapeKind::capsule) return {};
  const double h = body.kind == sim::ShapeKind::capsule ? body.half_height_m : 0.0;
  return RoundSurface{to_world(body.shape_in_body, glm::dvec3(0.0, 0.0, -h)),
                      to_world(body.shape_in_body, glm::dvec3(0.0, 0.0, h)), body.radius_m};
}

// What contact touches of a body: its true surface (see contact_settings_from_sim).
TriangleMesh felt_surface(const sim::Body& body, double max_radial_error_m) {
  switch (body.kind) {
    case sim::ShapeKind::sphere:
    case sim::ShapeKind::capsule:
      return round_surface(body, max_radial_error_m);
    case sim::ShapeKind::half_space:
      return closed_half_space(body);
    case sim::ShapeKind::box:
    case sim::ShapeKind::convex_hull:
    case sim::ShapeKind::compound:  // its parts' closed shells; a scene gives a mesh's own triangles
      break;
  }
  return body.mesh;  // flat faces: sim's mesh is the surface
}

}  // namespace

ContactModelSettings contact_settings_from_sim(const sim::Model& model, std::vector<FingerSettings> fingers,
                                               const std::vector<Material>& finger_materials,
                                               double max_radial_error_m) {
  if (!(max_radial_error_m > 0.0) || !std::isfinite(max_radial_error_m)) {
    throw std::invalid_argument("contact_settings_from_sim: max_radial_error_m must be a positive length in metres "
                                "(the default 1e-5 is 0.01 mm)");
  }
  ContactModelSettings s;
  s.materials.clear();
  for (sim::BodyId b = 0; b < model.body_count(); ++b) {
    const sim::Body& body = model.body(b);
    if (body.mesh.triangles.empty()) {
      s.body_mesh.push_back(kNoMesh);
    } else {
      s.body_mesh.push_back(static_cast<std::uint32_t>(s.meshes.size()));
      s.meshes.push_back(felt_surface(body, max_radial_error_m));
      s.round_surfaces.push_back(exact_round(body));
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

void read_responses(const sim::Model& sim_model, const sim::State& sim_state, std::span<BodyResponse> out) {
  for (std::size_t b = 0; b < out.size(); ++b) out[b] = sim::mobility(sim_model, sim_state, static_cast<sim::BodyId>(b));
}

}  // namespace

SimContact::SimContact(const ContactModel& model)
    : model_(model), poses_(model.body_count()), responses_(model.body_count()), wrenches_(model.body_count()) {}

ContactStatus SimContact::update(const sim::Model& sim_model, const sim::State& sim_state,
                                 std::span<const glm::dvec3> device_points_in, double dt_s, ContactState& state) {
  if (sim_state.position_m.size() != poses_.size()) {
    for (BodyWrench& w : wrenches_) w = BodyWrench{};
    return ContactStatus::bad_input;
  }
  read_poses(sim_state, poses_);
  return update(sim_model, sim_state, poses_, device_points_in, dt_s, state);
}

ContactStatus SimContact::update(const sim::Model& sim_model, const sim::State& sim_state, std::span<const BodyPose> poses,
                                 std::span<const glm::dvec3> device_points_in, double dt_s, ContactState& state) {
  for (BodyWrench& w : wrenches_) w = BodyWrench{};
  if (sim_state.position_m.size() != poses_.size() || sim_model.body_count() != poses_.size() || poses.size() != poses_.size()) {
    return ContactStatus::bad_input;
  }
  read_responses(sim_model, sim_state, responses_);
  return contact::update(model_, poses, responses_, device_points_in, dt_s, state, wrenches_);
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
  return contact::explain_bad_input(model_, poses, device_points_in, dt_s, state, wrenches_, responses_);
}

ContactStatus SimContact::apply(const sim::Model& sim_model, sim::State& sim_state) const {
  // a model or state of another scene (reloaded without its contact model) would index past
  // its bodies: refuse before writing anything
  if (sim_model.body_count() != wrenches_.size() || sim_state.position_m.size() != wrenches_.size() ||
      sim_state.external_force_n.size() != wrenches_.size() || sim_state.external_torque_n_m.size() != wrenches_.size()) {
    return ContactStatus::bad_input;
  }
  for (sim::BodyId b = 0; b < wrenches_.size(); ++b) {
    if (sim_model.body(b).motion != sim::MotionType::dynamic) continue;
    // the torque is already about the centre of mass, so the force goes through it
    sim::apply_force(sim_model, sim_state, b, wrenches_[b].force_n);
    sim::apply_torque(sim_model, sim_state, b, wrenches_[b].torque_n_m);
  }
  return ContactStatus::ok;
}

}  // namespace graspsim::contact
