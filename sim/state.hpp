#pragma once
// The mutable State: everything the step reads and changes (poses, velocities, external
// wrenches, contact cache). Hash, save and restore it; the same inputs give the same bits.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/geometric.hpp>

#include "sim/contact_constraint.hpp"
#include "sim/contact_manifold.hpp"
#include "sim/model.hpp"

namespace graspsim::sim {

/// Buffers the step works in, sized when the state is made so the step never allocates.
/// Rebuilt from the hashed state every step, so neither hashed nor serialised, and copying
/// a State copies only their sizes (a copy is a save, and should be cheap).
struct StepScratch {
  StepScratch() = default;
  StepScratch(const StepScratch& other) { resize_like(other); }
  StepScratch& operator=(const StepScratch& other) {
    resize_like(other);
    return *this;
  }
  StepScratch(StepScratch&&) = default;
  StepScratch& operator=(StepScratch&&) = default;
  ~StepScratch() = default;

  std::vector<glm::dvec3> bounds_min_m, bounds_max_m;  ///< per body, this step
  std::vector<BodyId> sweep_order;                     ///< bodies sorted by bounds_min.x
  std::vector<std::uint64_t> pairs;                    ///< candidate pairs (a << 32 | b), 2 x room
  std::size_t pair_count = 0;
  std::vector<ContactManifold> new_manifolds;          ///< narrowphase output
  std::vector<ContactConstraint> constraints;          ///< one per live manifold
  std::vector<glm::dmat3> inverse_inertia_world;       ///< per body, this step
  std::vector<std::uint32_t> velocity_changes;         ///< per body, in this step's solve
  std::vector<glm::dvec3> pseudo_linear_m_per_s;       ///< split-impulse velocities (rigid)
  std::vector<glm::dvec3> pseudo_angular_rad_per_s;
  /// soft_step, per body, since the step began: sum of h v and of h w over the sub-steps done, what the
  /// contact rows' separations have changed by (to first order).
  std::vector<glm::dvec3> moved_m;
  std::vector<glm::dvec3> turned_rad;
  double elapsed_s = 0.0;  ///< sub-steps done, in s (a kinematic body's move is its speed times it)
  std::vector<glm::dvec3> vertices_m;                  ///< one polytope transformed
  std::vector<glm::dvec3> face_normals;                ///< and its face normals
  std::vector<glm::dvec3> edge_arcs;                   ///< and its edges' Gauss-map arcs
  std::vector<double> face_sides;                      ///< its normals' sides of the other's arc
  std::vector<glm::dvec3> clip_in_m, clip_out_m;       ///< face clipping
  std::vector<std::uint32_t> clip_in_ids, clip_out_ids;
  std::vector<ContactPoint> candidates;                ///< contact points before reduction

 private:
  void resize_like(const StepScratch& other);  // a new member must be added there too
};

/// Mutable simulation state for one Model. Arrays are indexed by BodyId.
struct State {
  std::vector<glm::dvec3> position_m;     ///< centre of mass, world
  std::vector<glm::dquat> orientation;    ///< principal frame in the world
  std::vector<glm::dvec3> linear_velocity_m_per_s;
  std::vector<glm::dvec3> angular_velocity_rad_per_s;  ///< world frame
  /// External wrench for the coming step (about the centre of mass); cleared by the step.
  std::vector<glm::dvec3> external_force_n;
  std::vector<glm::dvec3> external_torque_n_m;
  /// Kinematic bodies: the principal-frame pose to land on at the end of the coming step (set
  /// by move_kinematic, with the velocities that reach it) and whether one was set; the step
  /// lands there exactly and clears the flag.
  std::vector<Pose> kinematic_target;
  std::vector<std::uint8_t> kinematic_target_set;
  /// Total contact force and torque (about the centre of mass) each body received during the
  /// last step: the contact impulses divided by dt.
  std::vector<glm::dvec3> contact_force_n;
  std::vector<glm::dvec3> contact_torque_n_m;
  /// Contact cache: the first manifold_count entries are live, sorted by key().
  std::vector<ContactManifold> manifolds;
  std::size_t manifold_count = 0;
  std::uint64_t step_count = 0;
  double time_s = 0.0;

  StepScratch scratch;

  /// The live manifolds of the last step (per-contact impulses), sorted by body pair.
  std::span<const ContactManifold> contacts() const {
    return {manifolds.data(), manifold_count};
  }
  /// Pose of a body's principal frame.
  Pose pose(BodyId id) const { return {position_m[id], orientation[id]}; }
  /// Velocity of the body-fixed point now at point_world_m (m/s).
  glm::dvec3 point_velocity(BodyId id, const glm::dvec3& point_world_m) const {
    return linear_velocity_m_per_s[id] + glm::cross(angular_velocity_rad_per_s[id], point_world_m - position_m[id]);
  }
};

/// A state at the model's initial poses and velocities, with every buffer sized.
State make_state(const Model& model);

/// 64-bit FNV-1a hash of the bits of everything the step reads (not the scratch).
std::uint64_t hash_state(const State& state);

/// Appends the state to bytes (clearing them first); restore_state reads them back into a
/// state made for the same model and throws std::invalid_argument if they do not fit it.
/// Copying a State (operator=) is the other way to save and restore it.
void save_state(const State& state, std::vector<std::uint8_t>& bytes_out);
void restore_state(const Model& model, std::span<const std::uint8_t> bytes, State& state_out);

}  // namespace graspsim::sim
