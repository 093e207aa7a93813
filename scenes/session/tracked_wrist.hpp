#pragma once
// The palm driven by a tracked hand's wrist (issue 25): a scene's "hand": {"wrist_from":
// {"tracked_hand": FILE, "map": {...}}} sets the avatar's wrist position and orientation each
// tick, before the synergy controller's update, from the recording's wrist joint at the tick's
// time (mapped into the world as a device point is). The controller's wrist gains are then 0, so
// the palm is where the recording puts it, and the haptic fingertips and synergies follow.
#include <vector>

#include "avatar/controller.hpp"
#include "scenes/format/scene.hpp"

namespace graspsim::scenes {

/// Each frame's palm frame in the world (avatar::palm_of_tracked_wrist of the mapped wrist joint),
/// compiled once.
struct WristTrack {
  std::vector<double> time_s;       ///< strictly increasing
  std::vector<avatar::Pose> palm;   ///< one per time

  /// The palm at t: between two frames its position linear and its orientation by slerp (the
  /// shorter way), at a frame's time that frame's pose exactly; the first frame's before it and
  /// the last one's after it. No allocation (a binary search).
  avatar::Pose at(double t_s) const;
};

/// The track of a scene's "wrist_from" (a loaded description: at least one key).
WristTrack compile_wrist_track(const WristFromDescription& from);

/// The tick's wrist input: the palm of `state` where the track puts it at t (avatar::set_wrist_pose).
/// Allocates nothing.
inline void place_tracked_wrist(const WristTrack& track, const avatar::HandModel& hand, double t_s, avatar::HandState& state) {
  avatar::set_wrist_pose(hand, track.at(t_s), state);
}

}  // namespace graspsim::scenes
