// Where a kinematic object's path puts its frame: the keyframes' positions blended by the one
// interpolator of fingertip trajectories (haptics/interpolation.hpp), orientations by slerp.
#include <glm/gtc/quaternion.hpp>

#include "haptics/interpolation.hpp"
#include "scenes/session/session.hpp"

namespace graspsim::scenes {

ScenePose pose_on_path(const KinematicPath& path, double t_s) {
  const std::span<const PoseKeyframe> k(path.keyframes);
  const haptics::KeyframeSpan at = haptics::locate(k, t_s, path.loop, [](const PoseKeyframe& f) { return f.time_s; });
  if (at.segment == 0) return k.front().pose;
  if (at.segment == k.size()) return k.back().pose;
  const double s = haptics::blend(path.interpolation, at.fraction).shape;
  const ScenePose& a = k[at.segment - 1].pose;
  const ScenePose& b = k[at.segment].pose;
  return {a.position_m + (b.position_m - a.position_m) * s, glm::slerp(a.orientation, b.orientation, s)};
}

}  // namespace graspsim::scenes
