// The palm driven by a tracked hand's wrist; tracked_wrist.hpp says what and why.
#include "scenes/session/tracked_wrist.hpp"

#include <algorithm>

#include <glm/gtc/quaternion.hpp>

#include "avatar/tracked_posture.hpp"

namespace graspsim::scenes {

avatar::Pose WristTrack::at(double t_s) const {
  const auto next = std::upper_bound(time_s.begin(), time_s.end(), t_s);
  if (next == time_s.begin()) return palm.front();
  const auto i = static_cast<std::size_t>(next - time_s.begin());
  if (i == time_s.size() || time_s[i - 1] == t_s) return palm[i - 1];
  const double u = (t_s - time_s[i - 1]) / (time_s[i] - time_s[i - 1]);
  const avatar::Pose& a = palm[i - 1];
  const avatar::Pose& b = palm[i];
  return {a.position_m + (b.position_m - a.position_m) * u, glm::slerp(a.orientation, b.orientation, u)};
}

WristTrack compile_wrist_track(const WristFromDescription& from) {
  WristTrack track;
  const DeviceMap& m = from.map;
  for (const TrackedWristKey& k : from.keys) {
    // the tracking space into the world as read_inputs maps a device point; the joint's axes turn
    // with it (palm_of_tracked_wrist renormalises)
    const avatar::Pose joint{m.offset_m + m.scale * (m.orientation * k.position_m), m.orientation * k.orientation};
    track.time_s.push_back(k.time_s);
    track.palm.push_back(avatar::palm_of_tracked_wrist(joint));
  }
  return track;
}

}  // namespace graspsim::scenes
