#pragma once
// Joins contact to sim: a contact model from sim's bodies (their meshes and friction), the
// update fed from sim's State, and the reaction wrenches handed to sim for its next step.
#include <span>
#include <string>
#include <vector>

#include "contact/contact_model.hpp"
#include "contact/contact_state.hpp"
#include "sim/model.hpp"
#include "sim/state.hpp"

namespace graspsim::contact {

/// The largest radial error of a round body's mesh as a share of its radius (see below).
inline constexpr double kMaxRelativeRadialError = 5e-4;

/// One contact body per sim body (same ids), with its mu_s / mu_d as its material and the surface
/// sim simulates: a sphere or a capsule its exact round surface (settings.round_surfaces), a box
/// or hull its exact faces, a half-space a closed slab under its square so that it has an inside.
/// A sphere's or capsule's mesh is a tessellation within max_radial_error_m of the true surface
/// (sphere_surface_mesh, capsule_surface_mesh), for bounds and body_mesh(); no query reads its
/// triangles. A round body whose radius times kMaxRelativeRadialError exceeds that (past 2 cm by
/// default) is tessellated within that share of its radius instead, so that its mesh has as many
/// triangles as a 2 cm sphere's (a fixed 0.01 mm gave an 8 m ball four million).
/// finger_materials are appended after the bodies' materials and each finger's `material`
/// indexes finger_materials. Another mesh may replace settings.meshes[settings.body_mesh[b]]: it
/// must be in sim's body frame (the centre-of-mass principal frame), i.e. a shape-frame mesh
/// moved by the whole body.shape_in_body pose; clear settings.round_surfaces[that index] too.
/// Throws std::invalid_argument for a bad finger material or a max_radial_error_m that is not
/// positive or that would need millions of triangles.
ContactModelSettings contact_settings_from_sim(const sim::Model& model, std::vector<FingerSettings> fingers,
                                               const std::vector<Material>& finger_materials,
                                               double max_radial_error_m = 1e-5);

/// The contact update with the body poses and responses read from sim's state (copied into
/// buffers sized once; no allocation): the fingers on a dynamic body are coupled to it
/// implicitly, with its mass and inertia (contact/README.md, "Coupling").
class SimContact {
 public:
  /// Sized once for the model's bodies.
  explicit SimContact(const ContactModel& model);
  /// dt_s: the step sim takes (sim_model.settings.dt_s); the coupling's damping divides by it.
  /// bad_input, as contact::update, or if the sim model or state has another number of bodies.
  ContactStatus update(const sim::Model& sim_model, const sim::State& sim_state,
                       std::span<const glm::dvec3> device_points_in, double dt_s, ContactState& state);
  /// The same with the body poses the caller already read from `sim_state` (one per body, in
  /// body order), so that a tick reads them once.
  ContactStatus update(const sim::Model& sim_model, const sim::State& sim_state, std::span<const BodyPose> poses,
                       std::span<const glm::dvec3> device_points_in, double dt_s, ContactState& state);
  /// Why update() would refuse these inputs, in words (see contact::explain_bad_input); empty if
  /// it would take them. Allocates: call it after a refusal, outside the tick.
  std::string explain_bad_input(const sim::State& sim_state, std::span<const glm::dvec3> device_points_in,
                                double dt_s, const ContactState& state) const;
  /// This tick's reaction wrenches, one per body.
  std::span<const BodyWrench> wrenches() const { return wrenches_; }
  /// Adds them to sim's external wrenches for its coming step (dynamic bodies only). bad_input,
  /// writing nothing, if the sim model or state does not have the contact model's bodies (one
  /// of another scene).
  ContactStatus apply(const sim::Model& sim_model, sim::State& sim_state) const;

 private:
  const ContactModel& model_;
  std::vector<BodyPose> poses_;       // read from sim's state each tick
  std::vector<BodyResponse> responses_;  // and how each body answers a force over the coming step
  std::vector<BodyWrench> wrenches_;  // this tick's reactions
};

}  // namespace graspsim::contact
