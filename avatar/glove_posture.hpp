#pragma once
// The hand's posture from a data glove's curls (issue 25): curl -> joint angles -> synergy
// coordinates. A glove measures how far each finger (or joint) is bent, 0 open to 1 closed,
// and how far it is spread; the map below puts each flexion joint linearly between its range's
// bounds by its curl and the abduction joint between its bounds by the splay, and the synergy
// coordinates are the least-squares fit z = S^+ (q - q_m) (the seed paper's synergy space:
// q = q_m + S z, section 2). Allocation-free; fixed-size Eigen.
#include <array>

#include "avatar/hand_model.hpp"

namespace graspsim::avatar {

/// One finger's glove reading: curls of its three flexion joints (0 open .. 1 closed, from the
/// proximal joint out: thumb TM, MCP, IP; long fingers MCP, PIP, DIP) and its splay (-1 .. 1,
/// 0 straight), each clamped into its range.
struct GloveFingerCurls {
  std::array<double, 3> flexion{0.0, 0.0, 0.0};
  double splay = 0.0;
};
using GloveCurls = std::array<GloveFingerCurls, kFingerCount>;

/// One finger's joint angles (rad, skeleton convention): joint 0 (abduction) at the middle of
/// its range plus splay times half its width; joints 1..3 at lower + curl (upper - lower).
FingerJoints glove_finger_joints(const JointLimits& limits, Finger finger, const GloveFingerCurls& curls);
/// All twenty joint angles.
JointVector glove_joint_angles(const JointLimits& limits, const GloveCurls& curls);

/// Least-squares synergy coordinates of a posture: z minimising |q_m + S z - q|, i.e.
/// z = S^+ (q - q_m) (normal equations; S has full column rank for the Santello data).
SynergyVector fit_synergies(const HandModel& model, const JointVector& q);

/// Table 2's ranges in the skeleton's convention, for a skeleton without synergy data (the
/// glove backend's): HandModel::limits less the thumb's slide toward the data's mean posture.
JointLimits glove_limits(const Skeleton& skeleton);

}  // namespace graspsim::avatar
