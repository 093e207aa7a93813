#pragma once
// The palm driven by a second device (issue 25): a scene's "hand": {"wrist_from": {"device":
// {...}}} makes one more device after the fingers' (a Falcon as the wrist point, a SpaceMouse's
// six axes), and each tick its sample sets the avatar's palm before the synergy controller's
// update (the controller's wrist gains are then 0). A glove user's fingertips are in the palm's
// frame: the glove's fingers are mapped by this tick's palm instead of their fixed map, so they
// move with the wrist device, and their forces go back into the palm's frame.
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "avatar/controller.hpp"
#include "scenes/format/scene.hpp"

namespace graspsim::scenes {

/// The wrist device as the tick reads it, compiled once.
struct WristDevice {
  DeviceMap map;                             ///< its point into the world (scale, orientation, offset_m, clutch)
  glm::dquat start{1.0, 0.0, 0.0, 0.0};      ///< the palm's orientation with the device at rest ("start": {"wrist"})
};

/// The unit quaternion of a rotation vector r (angle |r| about r / |r|): exp(r); the identity
/// exactly at r = 0.
glm::dquat rotation_of(const glm::dvec3& rotation_rad);

/// The palm of this tick's wrist sample: its origin the device's mapped (and clutched) point, its
/// orientation exp(R r) start = R exp(r) R^-1 start, R the map's orientation and r the device's
/// rotation vector (DeviceSample::rotation_rad) in its own axes. The map turns the device's axes
/// into the world for the rotation as for the point, so at rest (r = 0: a Falcon, a scripted
/// device, a SpaceMouse let go) the palm keeps the start's orientation. No allocation.
inline avatar::Pose palm_of_wrist_sample(const WristDevice& w, const glm::dvec3& origin_m, const glm::dvec3& rotation_rad) {
  if (rotation_rad == glm::dvec3(0.0)) return {origin_m, w.start};  // exactly the start's, as the Falcon's
  const glm::dquat& r = w.map.orientation;
  return {origin_m, glm::normalize(r * rotation_of(rotation_rad) * glm::conjugate(r) * w.start)};
}

/// The device point into the world by a palm (a glove finger's fingertip, in the palm's frame):
/// origin + scale * orientation * p, the map's scale kept.
inline glm::dvec3 point_in_palm(const avatar::Pose& palm, double scale, const glm::dvec3& p_m) {
  return palm.position_m + scale * (palm.orientation * p_m);
}

}  // namespace graspsim::scenes
