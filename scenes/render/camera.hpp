#pragma once
// Where the renderer looks from: the scene's camera, or one that frames the objects and the
// hand; and the box the light's shadow map covers.
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "scenes/session/session.hpp"

namespace graspsim::render {

/// An axis-aligned box in the world (m).
struct Bounds {
  glm::dvec3 lo{0.0}, hi{0.0};
  glm::dvec3 centre() const { return 0.5 * (lo + hi); }
  double radius() const;  ///< half the diagonal
};

/// What a run shows: every object but the planes at its start pose, and the hand at its start
/// posture, each bounded by its own box.
Bounds interest_bounds(const scenes::SessionModel& model);

/// The scene's camera when it gives one; otherwise one looking at the interest box from the
/// front (-y), above and a little to the side, far enough for the box to fill about 3/4 of the
/// field of view.
scenes::Camera camera_for(const scenes::SessionModel& model);

/// View and projection matrices (OpenGL clip space) of a camera for an image of width/height
/// `aspect`; near and far planes around the interest box.
struct ViewMatrices {
  glm::dmat4 view{1.0}, projection{1.0};
};
ViewMatrices view_matrices(const scenes::Camera& camera, double aspect, const Bounds& interest);

}  // namespace graspsim::render
