#pragma once
// The whole hand's contact reactions fed back into the synergies (issue 24): the soft hand
// (soft_hand.hpp) stops each segment on what it touches, and the joints then hold the torque
// tau = K_q (q - q_r) = sum_i J_i^T n_i f_i about the controller's reference q_r = q_m + S z.
// Its synergy-space part S^T tau is the generalised force the contacts exert on z, the same form
// as the controller's sigma = S^T J^T F for the fingertip springs (the synergy-space balance of
// Bicchi, Gabiccini and Santello 2011, sigma = S^T tau). Each tick after the soft posture
//     z <- z + k_c S^T K_q (q - q_r),        then q_r = q_m + S z
// so the reference gives way where the hand is held, and z settles where the controller's pull
// through the proxies and the contacts' push balance, instead of closing on into the object
// while the shown hand rests on it. The step is shortened, along its own direction, to stay
// inside the joint ranges (lo <= q_m + S z <= hi, the controller's invariant). Without contacts
// q = q_r exactly, the step is exactly zero and nothing changes, bit for bit.
#include "avatar/controller.hpp"

namespace graspsim::avatar {

struct SynergyReactionResult {
  SynergyVector dz;            ///< the step taken
  double step_fraction = 1.0;  ///< of k_c S^T tau, after the ranges (1: the whole step)
};

/// One tick: `q_soft` the soft hand's posture about state.q (its reference), K_q every joint's
/// stiffness, k_c the gain (z per N m per tick). Updates state.z and state.q. Allocates nothing.
SynergyReactionResult feed_reactions(const HandModel& model, const JointVector& q_soft, double joint_stiffness_n_m_per_rad,
                                     double gain_per_n_m, HandState& state);

}  // namespace graspsim::avatar
