#pragma once
// The synergy controller of the seed paper (section 3, eq. 4-5), one 1 kHz tick per call:
//   F_f   = k_vc (x_f - x_hat_f)                virtual spring on each haptic fingertip
//   sigma = S_bar^T J^T F - kappa M^-2 z         synergy-space generalised force (kappa: a
//                                                weak posture spring, see ControllerGains)
//   dz    = k_sigma (I + S_bar^T J^T J S_bar / mu)^-1 sigma
//   z    <- z + dz, restricted to the joint ranges (no wind-up), q = q_m + S z
//   P_w  <- P_w + k_w F_w                        wrist translation, F_w the mean spring force
//   T    <- T exp(k_r (M_w - k_r0 log T))        wrist rotation, M_w = sum (p_i - p_w) x F_i
//                                                (wrist_turn.hpp; off with k_r = 0, the default)
// Why the damped step: the paper's plain step k_sigma sigma has a loop gain k_sigma k_vc |J S|^2
// of about 2 per tick with its SI-converted gains, which rings at 1 kHz. (I + G/mu)^-1, with
// G = S_bar^T J^T J S_bar, keeps the step a descent direction built from the paper's sigma,
// equals the paper's step where G << mu and bounds the loop gain by k_sigma k_vc mu elsewhere
// (a damped least-squares step, Wampler 1986).
//
// Joint ranges: z stays inside the polytope P = {z : lo <= q_m + S z <= hi}. Each tick takes the
// step of P nearest, in the metric M = I + G/mu, to the damped step (range_qp.hpp: an exact
// active-set QP warm-started from the last tick's active ranges), so the shown q = q_m + S z
// holds exactly and z never winds up beyond what is shown.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "avatar/hand_model.hpp"

namespace graspsim::avatar {

/// Targets x_f in the world (m) of each finger's tracked point (HandModel::tracked_point_m, by
/// default the fingertip); only active fingers pull.
struct FingerTargets {
  std::array<bool, kFingerCount> active{};
  std::array<glm::dvec3, kFingerCount> position_m{};

  /// Thumb and index targets, the pinch of the paper.
  static FingerTargets pinch(const glm::dvec3& thumb_m, const glm::dvec3& index_m);
};

/// The mutable state the tick updates in place. The palm frame is the wrist frame: world =
/// R (wrist_m + T x_palm), R = HandModel::palm_orientation (the start orientation), T =
/// wrist_turn (the identity unless the wrist rotation gain turns it). Copying it is a save (no
/// allocation: z is stored inline); save_state / restore_state give the same as bytes.
struct HandState {
  SynergyVector z;                         ///< synergy coordinates (n_z)
  JointVector q = JointVector::Zero();     ///< shown posture q_m + S z (rad)
  glm::dvec3 wrist_m{0.0};                 ///< P_w, the palm origin on the palm's axes (m): wrist_pose() gives it in the world
  /// Joint range bounds holding the last step (bit 2 j: joint j's lower bound, 2 j + 1: its
  /// upper), the warm start of the next tick's active-set solve; 0 at the mean posture.
  std::uint64_t active_ranges = 0;
  /// T, the wrist's turn from its start orientation, on the palm's start axes (unit quaternion):
  /// the palm frame's orientation in the world is R T.
  glm::dquat wrist_turn{1.0, 0.0, 0.0, 0.0};

  /// One finger's tracked point and its Jacobian at the posture they were computed at. update()
  /// keeps them for the fingers it drove at the posture it leaves, so that each chain is computed
  /// once a tick: world_tracked_point() (the session's publish) and the next tick's start read
  /// them instead of computing the same chain again. Derived from q alone (never saved, no state
  /// of its own): used only while the finger's four angles and tracked point are, bit for bit,
  /// those it was computed at, so a q changed by anything else is computed afresh.
  struct FingerKinematics {
    bool valid = false;
    FingerJoints q = FingerJoints::Zero();  ///< the finger's angles it was computed at
    glm::dvec3 point_in_distal_m{0.0};     ///< HandModel::tracked_point_m it was computed for
    glm::dvec3 point_m{0.0};               ///< the tracked point on the palm's axes (distal_point)
    FingerJacobian jacobian = FingerJacobian::Zero();  ///< distal_point_jacobian there
  };
  std::array<FingerKinematics, kFingerCount> kinematics{};
};

/// The mean posture (z = 0) with the palm's origin at `wrist_m` in the world.
HandState mean_state(const HandModel& model, const glm::dvec3& wrist_m = glm::dvec3(0.0));

/// The palm frame in the world: its origin R wrist_m and orientation R T.
Pose wrist_pose(const HandModel& model, const HandState& state);

/// Puts the palm frame at `palm` in the world (the inverse of wrist_pose): wrist_m = R^T p and
/// wrist_turn = R^T Q, renormalised (exactly the identity when it is one). For a wrist driven from
/// outside, e.g. a tracked hand's; the controller's gains then must not move it (k_w = k_r = 0).
void set_wrist_pose(const HandModel& model, const Pose& palm, HandState& state);

/// What a tick did. Anything but ok left the state as it was.
enum class UpdateStatus {
  ok,
  no_active_finger,   ///< nothing to track
  invalid_target,     ///< an active target is NaN or infinite
  invalid_state,      ///< the state has another n_z than the model, a non-finite z, q or wrist, or a turn that is not a unit quaternion
  numerical_failure,  ///< the step was not finite (e.g. gains that make M singular)
};

/// The status's name in words ("ok", "no active finger", ...).
std::string_view to_string(UpdateStatus status);

/// What one tick did.
struct UpdateResult {
  UpdateStatus status = UpdateStatus::ok;
  int ranges_met = 0;  ///< joint range bounds holding this tick's step (the QP's active set)
};

/// One controller tick. Allocates nothing.
UpdateResult update(const HandModel& model, const FingerTargets& targets, HandState& state);

/// Why update() refused with `status`, in words that name the finger or field and the fix;
/// empty for ok. Allocates: call it after a refusal, outside the tick.
std::string explain(UpdateStatus status, const HandModel& model, const FingerTargets& targets,
                    const HandState& state);

/// World position of a fingertip, the end of the chain (m), palm orientation included.
glm::dvec3 world_fingertip(const HandModel& model, const HandState& state, Finger f);

/// World position of a finger's tracked point, the one update() drives to its target (m), palm
/// orientation included.
glm::dvec3 world_tracked_point(const HandModel& model, const HandState& state, Finger f);

/// Writes every field of the state as bytes (clearing them first), for the session to hash and
/// keep. The same state always gives the same bytes. An unturned wrist (T exactly the identity)
/// writes the bytes of the paper's state, without T, so that hashes of runs without wrist
/// rotation stay what they were; a turned one adds T under another tag.
void save_state(const HandState& state, std::vector<std::uint8_t>& bytes_out);

/// Reads bytes written by save_state into `state_out`. Throws std::invalid_argument, leaving
/// state_out as it was, when they are not a saved hand state or were saved for another n_z.
void restore_state(const HandModel& model, std::span<const std::uint8_t> bytes, HandState& state_out);

}  // namespace graspsim::avatar
