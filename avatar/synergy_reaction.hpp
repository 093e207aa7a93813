#pragma once
// The whole hand's contact reactions fed back into the synergies (issue 24): the soft hand
// (soft_hand.hpp) stops each segment on what it touches, and the joints then hold the torque
// tau = K_q (q - q_r) = sum_i J_i^T n_i f_i about the controller's reference q_r = q_m + S z.
// Its synergy-space part S^T tau is the generalised force the contacts exert on z, the same form
// as the controller's sigma = S^T J^T F for the fingertip springs (the synergy-space balance of
// Bicchi, Gabiccini and Santello 2011, sigma = S^T tau). Each tick after the soft posture
//     z <- z + k_c M^-2 S^T K_q (q - q_r),   M = I + G / mu,   then q_r = q_m + S z
// so the reference gives way where the hand is held, instead of closing on into the object
// while the shown hand rests on it. G = sum_f (J_f S_f)^T (J_f S_f) over the haptic fingers'
// tracked points and mu the controller's damping (controller.hpp): the M^-2 filter, the one the
// controller's posture spring takes, keeps the step out of the directions the haptic fingertips
// constrain (along an eigendirection of G where the tips move sqrt(g) m per unit of z it keeps
// (mu / (g + mu))^2 of its strength). The tracking has the priority (a task-priority split,
// Nakamura, Hanafusa and Yoshikawa 1987): without the filter the step moved the tips off their
// proxies, the controller pulled them back, and what neither cancelled slid the wrist and z
// along the hand's redundancy, 0.3 to 0.6 mm over the paper demo's 1.5 s hold, the thumb's
// proximal phalanx dragging the held ball and cube with it. The step is shortened, along its own
// direction, to stay inside the joint ranges (lo <= q_m + S z <= hi, the controller's invariant).
// Without contacts q = q_r exactly, the step is exactly zero and nothing changes, bit for bit.
#include <array>

#include "avatar/controller.hpp"

namespace graspsim::avatar {

struct SynergyReactionResult {
  SynergyVector dz;            ///< the step taken
  double step_fraction = 1.0;  ///< of k_c M^-2 S^T tau, after the ranges (1: the whole step)
};

/// One tick: `q_soft` the soft hand's posture about state.q (its reference), K_q every joint's
/// stiffness, k_c the gain (z per N m per tick), `haptic` the fingers whose tracked points the
/// controller drives (none: M = I, the plain step). Updates state.z and state.q. Allocates nothing.
SynergyReactionResult feed_reactions(const HandModel& model, const JointVector& q_soft, double joint_stiffness_n_m_per_rad,
                                     double gain_per_n_m, HandState& state, const std::array<bool, kFingerCount>& haptic = {});

/// M = I + G / mu at posture q for the `haptic` fingers' tracked points (the controller's metric).
SynergySquare tracking_metric(const HandModel& model, const JointVector& q, const std::array<bool, kFingerCount>& haptic);

}  // namespace graspsim::avatar
