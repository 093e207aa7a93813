// The contact reactions fed back into z (synergy_reaction.hpp).
#include "avatar/synergy_reaction.hpp"

#include <algorithm>

namespace graspsim::avatar {

SynergyReactionResult feed_reactions(const HandModel& model, const JointVector& q_soft, double joint_stiffness_n_m_per_rad,
                                     double gain_per_n_m, HandState& state) {
  SynergyReactionResult r;
  const JointVector tau = joint_stiffness_n_m_per_rad * (q_soft - state.q);
  r.dz = gain_per_n_m * (model.synergies.transpose() * tau);
  if (r.dz.isZero(0.0)) return r;  // no contact: z exactly as it was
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
