#pragma once
// The soft-synergy hand (Bicchi, Gabiccini and Santello 2011, "Modelling natural and artificial
// hands with synergies"; the quasi-static form SynGrasp implements): the synergies give the
// reference posture q_r = q_m + S z (the controller's), the joints are compliant about it with
// stiffness K_q, and the hand's segments touching objects take contact forces f_i >= 0 along
// their normals n_i, so that at equilibrium
//     K_q (q - q_r) = sum_i J_i^T n_i f_i,      gap_i(q) >= 0,  f_i >= 0,  gap_i f_i = 0,
// J_i the Jacobian of contact point i on its segment. Each tick linearises the gaps about the
// posture the contacts were found at, q_0: gap_i(q) = s_i + n_i^T J_i (q - q_0) (s_i the signed
// separation), and solves the complementarity problem in the forces, w = b + W f, with
// W = A K_q^-1 A^T (A's rows n_i^T J_i) and b = s + A (q_r - q_0), by projected Gauss-Seidel
// (a fixed number of sweeps: bounded time, the same bits). Each force is bounded by max_force_n,
// so a segment pushes an object at most that hard whatever the reference asks; q then follows
// from q = q_r + K_q^-1 A^T f, kept inside the joint ranges. The palm follows no joint: its
// contacts yield through a stated palm stiffness k_p (SoftHandSettings), solved in the same PGS.
#include <array>
#include <span>

#include "avatar/hand_model.hpp"

namespace graspsim::avatar {

/// Most segment contacts one tick solves.
inline constexpr int kMaxSegmentContacts = 64;

/// A segment touching an object (world frame). A segment no joint moves along the contact's
/// normal (a long finger's metacarpal) yields with the palm.
struct SegmentContact {
  int slot = 0;                     ///< the segment (bone_slot() order; the palm, kPalmSlot, follows no joint)
  glm::dvec3 point_m{0.0};          ///< on the segment's surface
  glm::dvec3 normal{0.0, 0.0, 1.0}; ///< unit, from the object to the segment
  double separation_m = 0.0;        ///< signed gap (negative: the segment is in the object)
  double separation_rate_m_per_s = 0.0;  ///< d(gap)/dt from the object's motion (read at the palm only, for its damping)
};

struct SoftHandSettings {
  double joint_stiffness_n_m_per_rad = 0.5;  ///< K_q, every joint
  double max_force_n = 20.0;                 ///< the bound on each contact's force
  /// k_p, the palm's stiffness (N/m): the palm, held by the wrist and no joint, yields as a
  /// rigid plate on this translational spring, its contacts sharing the displacement. 2 N/mm: a
  /// 100 g ball resting in it sinks 0.5 mm, and a body of 10 g or more on it stays far inside
  /// the 1 kHz step's stability bound (dt sqrt(k_p / m) = 0.45 < 2 for symplectic Euler).
  double palm_stiffness_n_per_m = 2000.0;
  /// c_p, the palm's damping (N s/m), in parallel with k_p (a Kelvin-Voigt contact: the palm's
  /// force is k_p depth - c_p d(gap)/dt, solved as the gap a time c_p / k_p ahead), so a body
  /// dropped into it comes to rest: damping ratio c_p / (2 sqrt(k_p m)) = 1 for m = 50 g, 0.7 for
  /// 100 g; the explicit damper is stable for dt c_p / m < 2, i.e. m > 10 g.
  double palm_damping_n_s_per_m = 20.0;
  int sweeps = 40;                           ///< projected Gauss-Seidel sweeps
  /// k_c, the gain of the joints' reaction into z (synergy_reaction.hpp; z per N m per tick):
  /// one contact's reference gap closes by r = k_c K_q |S^T a|^2 / |a|^2 a tick (a = J^T n)
  /// without haptic fingertips; with them the step is filtered by M^-2 of their tracking and
  /// closes the gap only along what they leave free.
  /// The Santello synergies on 6 columns have |S| = 1.33 (largest singular value), so r is at
  /// most 0.009 at K_q = 0.5: a time constant of at least 110 ticks, slower than the
  /// controller's own 20 (hand_model.hpp), so the fingertips' pull is not fought tick by tick.
  double synergy_reaction_gain_per_n_m = 0.01;
};

struct SoftHandResult {
  JointVector q = JointVector::Zero();      ///< the compliant posture
  std::array<double, kMaxSegmentContacts> force_n{};  ///< per contact, along its normal on the hand
  std::array<double, kMaxSegmentContacts> gap_m{};    ///< per contact, its linearised gap at q (m; negative: still in)
  /// per finger contact still in at q (the joints at their ranges cannot yield further): the
  /// force that would close the rest through its own compliance, -gap / W_ii (0 when out, and
  /// at the palm, which has its spring)
  std::array<double, kMaxSegmentContacts> unheld_n{};
  glm::dvec3 palm_displacement_m{0.0};  ///< u_p, the palm's yield out of what it touches (world), not applied to the shown hand
  int contacts = 0;
};

/// One tick of the soft hand: the posture about q_reference that the contacts (found at
/// q_at_contacts, with the palm frame at `wrist`) allow. Contacts past kMaxSegmentContacts are
/// left out. Allocates nothing.
void soft_posture(const HandModel& model, const Pose& wrist, const JointVector& q_reference, const JointVector& q_at_contacts,
                  std::span<const SegmentContact> contacts, const SoftHandSettings& settings, SoftHandResult& out);

}  // namespace graspsim::avatar
