// The contact reactions fed back into z (synergy_reaction.hpp).
#include "avatar/synergy_reaction.hpp"

#include <algorithm>

#include <Eigen/Cholesky>

#include "avatar/linalg.hpp"

namespace graspsim::avatar {

SynergySquare tracking_metric(const HandModel& model, const JointVector& q, const std::array<bool, kFingerCount>& haptic) {
  const int n = model.synergy_count;
  SynergySquare metric = SynergySquare::Zero(n, n);
  for (Finger f : kAllFingers) {
    const int i = finger_index(f);
    if (!haptic[static_cast<std::size_t>(i)]) continue;
    const FingerJacobian j = distal_point_jacobian(model.skeleton, f, finger_joints(q, f), model.tracked_point_m[static_cast<std::size_t>(i)]);
    const Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxSynergies> js = j * model.synergies.middleRows<kJointsPerFinger>(i * kJointsPerFinger);
    metric.noalias() += js.transpose() * js;
  }
  metric /= model.gains.damping_m2_per_rad2;
  metric.diagonal().array() += 1.0;
  return metric;
}

SynergyReactionResult feed_reactions(const HandModel& model, const JointVector& q_soft, double joint_stiffness_n_m_per_rad,
                                     double gain_per_n_m, HandState& state, const std::array<bool, kFingerCount>& haptic) {
  SynergyReactionResult r;
  const JointVector tau = joint_stiffness_n_m_per_rad * (q_soft - state.q);
  r.dz = gain_per_n_m * (model.synergies.transpose() * tau);
  if (r.dz.isZero(0.0)) return r;  // no contact: z exactly as it was
  if (std::any_of(haptic.begin(), haptic.end(), [](bool b) { return b; })) {
    // M^-2: twice through M's Cholesky factor (M is symmetric positive definite, >= I)
    const Eigen::LLT<SynergySquare> m(tracking_metric(model, state.q, haptic));
    r.dz = m.solve(m.solve(r.dz));
  }
  // the largest t in [0, 1] with lo <= q + t S dz <= hi (q inside: the controller keeps it)
  const JointVector dq = model.synergies * r.dz;
  double t = 1.0;
  for (int j = 0; j < kJointCount; ++j) {
    if (dq[j] > 0.0) t = std::min(t, std::max(0.0, (model.limits.upper_rad[j] - state.q[j]) / dq[j]));
    if (dq[j] < 0.0) t = std::min(t, std::max(0.0, (model.limits.lower_rad[j] - state.q[j]) / dq[j]));
  }
  r.step_fraction = t;
  r.dz *= t;
  state.z += r.dz;
  state.q = synergy_posture(model, state.z);
  return r;
}

}  // namespace graspsim::avatar
