#include "avatar/glove_posture.hpp"

#include <Eigen/Cholesky>
#include <algorithm>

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

JointLimits glove_limits(const Skeleton& skeleton) {
  // as reconciled_limits maps them (the long fingers' abduction is on its own axis, unmapped),
  // without the thumb's slide, which needs the data's mean
  const JointMapping mapping = data_to_skeleton(skeleton);
  const JointLimits data = table2_limits_data_convention();
  JointLimits l;
  for (int j = 0; j < kJointCount; ++j) {
    const bool own_axis_abduction = j >= kJointsPerFinger && j % kJointsPerFinger == 0;
    double a = data.lower_rad[j], b = data.upper_rad[j];
    if (!own_axis_abduction) {
      a = mapping.sign[j] * a + mapping.offset_rad[j];
      b = mapping.sign[j] * b + mapping.offset_rad[j];
    }
    l.lower_rad[j] = std::min(a, b);
    l.upper_rad[j] = std::max(a, b);
  }
  return l;
}

}  // namespace graspsim::avatar
