#pragma once
// The constant hand model: skeleton, synergy subspace and joint ranges, built once (at load time)
// and read by every controller tick.
#include <numbers>
#include <string>

#include "avatar/skeleton.hpp"
#include "avatar/synergies.hpp"

namespace graspsim::avatar {

/// The wrist's range about its start orientation (rad), wrist_turn.hpp. The start is the scene's
/// neutral posture. Defaults: the normal ranges of the American Academy of Orthopaedic Surgeons
/// ("Joint Motion: Method of Measuring and Recording", 1965): wrist flexion 80 and extension 70
/// deg, radial deviation 20 and ulnar 30 deg, forearm pronation and supination 80 deg each. The
/// swing's cone is an ellipse symmetric about the start, so each semi-axis is the smaller of its
/// pair (extension 70, radial deviation 20): the hand never bends further than a person's would.
struct WristRange {
  double flexion_rad = 70.0 * std::numbers::pi / 180.0;    ///< swing about the palm's x (flexion/extension)
  double deviation_rad = 20.0 * std::numbers::pi / 180.0;  ///< swing about the palm's z (radial/ulnar)
  double twist_min_rad = -80.0 * std::numbers::pi / 180.0; ///< twist about the palm's +y, least
  double twist_max_rad = 80.0 * std::numbers::pi / 180.0;  ///< twist about the palm's +y, most
};

/// Gains of the synergy controller (seed paper section 3), SI units. See controller.hpp.
struct ControllerGains {
  /// k_vc, virtual spring stiffness (N/m). The paper's k_vc = 0.05 with positions in mm and
  /// forces in N is 0.05 N/mm = 50 N/m.
  double spring_n_per_m = 50.0;
  /// k_sigma, synergy gain (units of z per N m of sigma). The paper's 0.004 rad/(N mm) is
  /// 4 rad/(N m); this default is larger because the step is damped (controller.hpp): the
  /// loop gain per tick is at most k_sigma k_vc mu = 1000 * 50 * 1e-6 = 0.05, so a reachable
  /// target is approached like exp(-t / 20 ms), 0.5 mm from 5 cm away in about 90 ticks.
  double synergy_gain_rad_per_n_m = 1000.0;
  /// mu, damping of the step (m^2/rad^2): below it the step is the paper's k_sigma * sigma.
  double damping_m2_per_rad2 = 1.0e-6;
  /// kappa, posture spring (N m per unit of z) pulling z toward 0 (the mean posture): sigma
  /// becomes S_bar^T J^T F - kappa M^-2 z, M = I + G/mu (controller.cpp). Through the damped
  /// step it relaxes, by k_sigma kappa = 10 % per tick, the synergy directions the fingertips do
  /// not constrain (n_z > 3 x haptic fingers), keeping the redundant hand natural and away from
  /// its ranges; the M^-2 filter fades it out along directions the fingertips constrain, so it
  /// does not hold a tip off its target.
  double posture_stiffness_n_m_per_rad = 1.0e-4;
  /// k_w, wrist gain of eq. 5 (m of wrist motion per N per tick); 0 keeps the palm still.
  double wrist_gain_m_per_n = 0.0;
  /// k_r, wrist rotation gain (rad of wrist turn per N m of the couplings' moment per tick,
  /// wrist_turn.hpp); 0 (the default) keeps the wrist's turn as it is, as in the paper. The
  /// moment's loop gain per tick is about k_r k_vc sum |p_i - p_w|^2 (2 x 50 N/m x (0.12 m)^2 =
  /// 1.4 per unit k_r for a pinch): keep it well under 1 (the scenes use k_r = 0.3).
  double wrist_rotation_gain_rad_per_n_m = 0.0;
  /// k_r0, the turn's spring back to the start orientation (N m per rad of turn).
  double wrist_rotation_stiffness_n_m_per_rad = 0.0;
  /// Where the turn stops.
  WristRange wrist_range;
  /// Spring stretch above which the force saturates (m), so far targets pull at a bounded rate.
  double max_stretch_m = 0.05;
};

/// Everything constant about one hand, built once (at load time) and read by every tick.
struct HandModel {
  Side side = Side::right;
  Skeleton skeleton;
  int synergy_count = 2;                           ///< n_z, 1..15
  JointVector mean_rad = JointVector::Zero();      ///< q_m, skeleton convention
  SynergyMatrix synergies;                         ///< S, first n_z columns, skeleton convention
  JointLimits limits;                              ///< reconciled Table 2 ranges
  JointMapping mapping;                            ///< data -> skeleton conventions
  ControllerGains gains;
  /// Per finger, the point the controller drives to its target: any point fixed to the distal
  /// phalanx, in its distal bone frame (m; see bone_poses()). build_hand_model sets the chain's
  /// tip (tip_in_distal_frame()); the session may set e.g. the finger pad less the proxy radius.
  std::array<glm::dvec3, kFingerCount> tracked_point_m{};
  /// The palm frame's start orientation in the world. The wrist translates (eq. 5) and, with
  /// ControllerGains::wrist_rotation_gain_rad_per_n_m, turns by HandState::wrist_turn on these
  /// axes; HandState::wrist_m is on them too. Every world point and target of the avatar goes
  /// through it here, not at the caller: world = palm_orientation * (wrist_m + wrist_turn * x_palm).
  glm::dquat palm_orientation{1.0, 0.0, 0.0, 0.0};
};

/// Builds the model of one side and size with n_z synergies from parsed data. Throws
/// std::invalid_argument when n_z is outside 1..15 or the size out of range.
HandModel build_hand_model(Side side, int synergy_count, const SynergyData& data, const HandSize& size = {});

/// q_m + S z (rad), unclamped. z must have n_z entries.
JointVector synergy_posture(const HandModel& model, const SynergyVector& z);

/// Clamps q into the model's ranges; returns the number of joints it moved.
int clamp_to_limits(const HandModel& model, JointVector& q);

/// The tracked point of one finger in the palm frame (m).
inline glm::dvec3 tracked_point(const HandModel& model, Finger f, const JointVector& q) {
  return distal_point(model.skeleton, f, finger_joints(q, f), model.tracked_point_m[static_cast<std::size_t>(finger_index(f))]);
}

/// Fingertip of one finger in the palm frame (m).
inline glm::dvec3 fingertip(const HandModel& model, Finger f, const JointVector& q) {
  return fingertip(model.skeleton, f, finger_joints(q, f));
}

}  // namespace graspsim::avatar
