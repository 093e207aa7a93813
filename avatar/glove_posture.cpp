#include "avatar/glove_posture.hpp"

#include <Eigen/Cholesky>
#include <algorithm>

#include "avatar/synergies.hpp"

namespace graspsim::avatar {
namespace {

double clamp01(double v) { return v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v); }

}  // namespace

FingerJoints glove_finger_joints(const JointLimits& limits, Finger finger, const GloveFingerCurls& curls) {
  FingerJoints q;
  const int j0 = joint_index(finger, 0);
  const double lo = limits.lower_rad[j0], hi = limits.upper_rad[j0];
  const double s = std::clamp(curls.splay, -1.0, 1.0);
  q[0] = 0.5 * (lo + hi) + s * 0.5 * (hi - lo);
  for (int k = 1; k < kJointsPerFinger; ++k) {
    const int j = joint_index(finger, k);
    q[k] = limits.lower_rad[j] + clamp01(curls.flexion[static_cast<std::size_t>(k - 1)]) * (limits.upper_rad[j] - limits.lower_rad[j]);
  }
  return q;
}

JointVector glove_joint_angles(const JointLimits& limits, const GloveCurls& curls) {
  JointVector q;
  for (const Finger f : kAllFingers)
    q.segment<kJointsPerFinger>(joint_index(f, 0)) = glove_finger_joints(limits, f, curls[static_cast<std::size_t>(finger_index(f))]);
  return q;
}

SynergyVector fit_synergies(const HandModel& model, const JointVector& q) {
  const SynergyMatrix& s = model.synergies;
  const SynergySquare gram = s.transpose() * s;
  const SynergyVector rhs = s.transpose() * (q - model.mean_rad);
  return gram.ldlt().solve(rhs);
}

JointLimits glove_limits(const Skeleton& skeleton) { return table2_limits(data_to_skeleton(skeleton)); }

}  // namespace graspsim::avatar
