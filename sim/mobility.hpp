#pragma once
// How a body's velocity at the end of the coming step answers a force applied now: what the
// step's integration (integrate.cpp) does with an external wrench, read from the model and the
// state, without contacts. For a coupling solved with the body's response (contact's fingers).
// Read-only: nothing here changes the state.
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "sim/model.hpp"
#include "sim/state.hpp"

namespace graspsim::sim {

/// A body's response over the coming step: an impulse J (N s) through the centre of mass and an
/// angular impulse L (N m s) give it v+ = free_linear + inverse_mass * J and
/// w+ = free_angular + inverse_inertia_world * L (the step's damping folded in). Static and
/// kinematic bodies: zero inverse mass and inertia, and the velocity they keep.
struct Mobility {
  glm::dvec3 linear_m_per_s{0.0};            ///< the velocities now, at the step's start
  glm::dvec3 angular_rad_per_s{0.0};
  double inverse_mass_per_kg = 0.0;
  glm::dmat3 inverse_inertia_world{0.0};
  glm::dvec3 free_linear_m_per_s{0.0};       ///< under gravity and the wrench already in the state
  glm::dvec3 free_angular_rad_per_s{0.0};
};

/// The body's mobility at the state's pose. Allocates nothing.
Mobility mobility(const Model& model, const State& state, BodyId body);

}  // namespace graspsim::sim
