#pragma once
// The synergy controller of the seed paper (section 3, eq. 4-5), one 1 kHz tick per call:
//   F_f   = k_vc (x_f - x_hat_f)                virtual spring on each haptic fingertip
//   sigma = S_bar^T J^T F - kappa M^-2 z         synergy-space generalised force (kappa: a
//                                                weak posture spring, see ControllerGains)
//   dz    = k_sigma (I + S_bar^T J^T J S_bar / mu)^-1 sigma
//   z    <- z + dz, restricted to the joint ranges (no wind-up), q = q_m + S z
//   P_w  <- P_w + k_w F_w                        wrist translation, F_w the mean spring force
// The damping matrix is why the defaults differ from the paper's k_sigma: the paper's plain step
// k_sigma sigma has a loop gain k_sigma k_vc |J S|^2, about 2 per tick with its SI-converted gains
// (4 * 50 * 0.1^2), which overshoots and rings at 1 kHz, while along weakly coupled synergies it
// crawls. Multiplying sigma by the positive definite (I + G/mu)^-1, G = S_bar^T J^T J S_bar, keeps
// it a descent direction built from the paper's sigma, equals the paper's step where G << mu, and
// bounds the loop gain by k_sigma k_vc mu (a damped least-squares step, Wampler 1986) elsewhere.
//
// Joint ranges: z always stays inside the convex polytope P = {z : lo <= q_m + S z <= hi}. Each
// tick takes the step of P nearest, in the metric M = I + G/mu, to the damped step above: the QP
//   min_dz 0.5 (dz - dz_des)^T M (dz - dz_des)  s.t.  z + dz in P,
// solved exactly by a primal active-set method warm-started from the last tick's active ranges
// (range_qp.hpp; Nocedal & Wright 2006, Algorithm 16.3). It is a projected damped Gauss-Newton
// step: the shown q = q_m + S z holds exactly, z never winds up beyond what is shown, a range is
// released as soon as its Lagrange multiplier says the step points back into P (the spring pulls
// the hand away from it), and at vertices where several ranges meet the step still slides along
// every feasible direction.
#include <array>
#include <cstdint>

#include "avatar/hand_model.hpp"

namespace graspsim::avatar {

/// Fingertip targets x_f in the world (m); only active fingers pull.
struct FingerTargets {
  std::array<bool, kFingerCount> active{};
  std::array<Vec3, kFingerCount> position_m{};

  /// Thumb and index targets, the pinch of the paper.
  static FingerTargets pinch(const Vec3& thumb_m, const Vec3& index_m);
};

/// The mutable state the tick updates in place. The palm frame is the wrist frame: world =
/// wrist_m + palm (the paper neglects wrist rotation).
struct HandState {
  SynergyVector z;                         ///< synergy coordinates (n_z)
  JointVector q = JointVector::Zero();     ///< shown posture q_m + S z (rad)
  Vec3 wrist_m = Vec3::Zero();             ///< P_w, palm origin in the world (m)
  /// Joint range bounds holding the last step (bit 2 j: joint j's lower bound, 2 j + 1: its
  /// upper), the warm start of the next tick's active-set solve; 0 at the mean posture.
  std::uint64_t active_ranges = 0;
};

/// The mean posture (z = 0) with the palm at `wrist_m`.
HandState mean_state(const HandModel& model, const Vec3& wrist_m = Vec3::Zero());

enum class UpdateStatus {
  kOk,
  kNoActiveFinger,    ///< nothing to track; state unchanged
  kInvalidTarget,     ///< a target is NaN or infinite; state unchanged
  kNumericalFailure,  ///< the step was not finite; state unchanged
};

/// What one tick did.
struct UpdateResult {
  UpdateStatus status = UpdateStatus::kOk;
  int ranges_met = 0;  ///< joint range bounds holding this tick's step (the QP's active set)
};

/// One controller tick. Allocates nothing.
UpdateResult update(const HandModel& model, const FingerTargets& targets, HandState& state);

/// World position of a fingertip (m).
Vec3 world_fingertip(const HandModel& model, const HandState& state, Finger f);

}  // namespace graspsim::avatar
