#pragma once
// Tracked hands (OpenXR XR_EXT_hand_tracking, 26 joints) and the avatar: the joints of a
// posture (the generator of test recordings), and the posture of tracked joints (the wrist pose,
// 20 joint angles, their projection on the synergies). README "Tracked hands" gives the layout
// and the angle conventions.
#include <array>

#include "avatar/hand_model.hpp"

namespace graspsim::avatar {

/// XR_EXT_hand_tracking's joint order: palm, wrist, thumb metacarpal/proximal/distal/tip, then
/// index, middle, ring, little: metacarpal/proximal/intermediate/distal/tip.
inline constexpr int kTrackedJointCount = 26;
inline constexpr int kTrackedPalm = 0;
inline constexpr int kTrackedWrist = 1;
/// The k-th tracked joint of a finger, k = 0 (metacarpal base) .. 4 (tip); the thumb has no
/// intermediate joint and its k runs 0..3 (metacarpal, proximal, distal, tip).
inline constexpr int tracked_joint(Finger f, int k) { return f == Finger::thumb ? 2 + k : 1 + 5 * finger_index(f) + k; }
inline constexpr int tracked_tip(Finger f) { return f == Finger::thumb ? 5 : tracked_joint(f, 4); }

/// One tracked frame: each joint's pose (OpenXR axes: +Z back along the bone away from the tip,
/// +Y out of the back of the hand, X = Y x Z) in the tracking space, and its radius (m).
struct TrackedJoints {
  std::array<Pose, kTrackedJointCount> pose{};
  std::array<double, kTrackedJointCount> radius_m{};
};

/// The joints of the avatar's hand in posture q with its palm frame at `palm` (world): exact,
/// for recordings made from known postures. Radii are fixed per finger (README).
TrackedJoints tracked_joints_of_posture(const HandModel& model, const Pose& palm, const JointVector& q);

/// The posture read from tracked joints.
struct TrackedPosture {
  Pose palm;               ///< the avatar's palm frame in the tracking space (from the wrist joint)
  JointVector q_rad;       ///< 20 joint angles, skeleton convention, not clamped to the ranges
  double min_flexion_cos = 1.0;  ///< smallest cos of a proximal segment's angle out of the palm plane
};

/// The avatar's palm frame of OpenXR's wrist joint (same origin; axes x = X, y = -Z toward the
/// fingers, z = Y out of the back; README "Tracked hands"), for either hand.
Pose palm_of_tracked_wrist(const Pose& wrist_joint);

/// Wrist pose and joint angles of tracked joints (README "Tracked hands": angles between segment
/// directions about the model's joint axes, abduction in the palm plane). Exact for
/// tracked_joints_of_posture() of the same model, up to rounding.
TrackedPosture posture_of_tracked_joints(const HandModel& model, const TrackedJoints& joints);

/// z = S^+ (q - q_m): the least-squares synergy coordinates of a posture (n_z of the model).
SynergyVector project_on_synergies(const HandModel& model, const JointVector& q);

/// World fingertip of finger f in posture q with the palm frame at `palm`.
glm::dvec3 fingertip_at(const HandModel& model, const Pose& palm, const JointVector& q, Finger f);

}  // namespace graspsim::avatar
