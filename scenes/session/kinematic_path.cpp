// Where a kinematic object's path puts its frame: linear or minimum-jerk between keyframes,
// orientations by slerp.
#include <cmath>

#include <glm/gtc/quaternion.hpp>

#include "scenes/session/session.hpp"

namespace graspsim::scenes {

ScenePose pose_on_path(const KinematicPath& path, double t_s) {
  const auto& k = path.keyframes;
  double t = t_s;
  const double first = k.front().time_s, last = k.back().time_s;
  if (path.loop && t > last) t = first + std::fmod(t - first, last - first);
  if (t <= first) return k.front().pose;
  if (t >= last) return k.back().pose;
  std::size_t i = 1;
  while (k[i].time_s < t) ++i;
  const double u = (t - k[i - 1].time_s) / (k[i].time_s - k[i - 1].time_s);
  // minimum jerk (Flash & Hogan 1985): zero velocity and acceleration at every keyframe
  const double s = path.interpolation == KinematicPath::Interpolation::linear ? u : u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
  const ScenePose& a = k[i - 1].pose;
  const ScenePose& b = k[i].pose;
  return {a.position_m + (b.position_m - a.position_m) * s, glm::slerp(a.orientation, b.orientation, s)};
}

}  // namespace graspsim::scenes
