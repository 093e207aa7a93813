#pragma once
// The per-tick API: external wrenches in, one step, poses and contact forces out.
// Nothing here allocates after the first steps (all buffers are sized by make_state).
#include <cstddef>

#include "sim/model.hpp"
#include "sim/state.hpp"

namespace graspsim::sim {

/// What happened to an external wrench request.
enum class WrenchStatus {
  applied,
  ignored_static_body,  ///< static bodies do not move; nothing applied
  rejected_bad_body,    ///< the id is not a body of this model
  rejected_non_finite,  ///< NaN or infinite input; nothing applied
};

/// Adds a force (N, world) acting at a world point to the body's wrench for the coming step.
WrenchStatus apply_force_at_point(const Model& model, State& state, BodyId body,
                                  const glm::dvec3& force_n, const glm::dvec3& point_world_m);
/// Adds a force (N, world) through the centre of mass.
WrenchStatus apply_force(const Model& model, State& state, BodyId body, const glm::dvec3& force_n);
/// Adds a torque (N m, world).
WrenchStatus apply_torque(const Model& model, State& state, BodyId body, const glm::dvec3& torque_n_m);

/// What the step reports (it never throws).
struct StepReport {
  std::size_t manifold_count = 0;
  std::size_t dropped_pairs = 0;        ///< pairs beyond WorldSettings::max_contact_pairs
  std::size_t non_finite_bodies_reset = 0;  ///< bodies whose velocity went non-finite: stopped
};

/// Advances the state by one time step (model.settings.dt_s). There is no sleeping: every
/// dynamic body is stepped every tick, so a haptic wrench acts at once.
StepReport step(const Model& model, State& state);

}  // namespace graspsim::sim
