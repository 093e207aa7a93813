#pragma once
// The synergy controller of the seed paper (section 3, eq. 4-5), one 1 kHz tick per call:
//   F_f   = k_vc (x_f - x_hat_f)                virtual spring on each haptic fingertip
//   sigma = S_bar^T J^T F - kappa z              synergy-space generalised force (kappa: a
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
// Joint ranges: z always stays inside the polytope {z : lo <= q_m + S z <= hi}. A step that would
// leave it is cut at the first range it meets, and its remainder slides along the ranges met
// (projected onto their null space), so the shown q = q_m + S z holds exactly, z never winds up
// beyond what is shown, and the hand leaves a range as soon as the spring pulls it back.
#include <array>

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
  int ranges_met = 0;  ///< joint ranges that cut this tick's step
};

/// One controller tick. Allocates nothing.
UpdateResult update(const HandModel& model, const FingerTargets& targets, HandState& state);

/// World position of a fingertip (m).
Vec3 world_fingertip(const HandModel& model, const HandState& state, Finger f);

}  // namespace graspsim::avatar
