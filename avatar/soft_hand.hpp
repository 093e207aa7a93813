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
// from q = q_r + K_q^-1 A^T f, kept inside the joint ranges.
#include <array>
#include <span>

#include "avatar/hand_model.hpp"

namespace graspsim::avatar {

/// Most segment contacts one tick solves.
inline constexpr int kMaxSegmentContacts = 64;

/// A segment touching an object (world frame).
struct SegmentContact {
  int slot = 0;                     ///< the segment (bone_slot() order; the palm, kPalmSlot, follows no joint)
  glm::dvec3 point_m{0.0};          ///< on the segment's surface
  glm::dvec3 normal{0.0, 0.0, 1.0}; ///< unit, from the object to the segment
  double separation_m = 0.0;        ///< signed gap (negative: the segment is in the object)
};

struct SoftHandSettings {
  double joint_stiffness_n_m_per_rad = 0.5;  ///< K_q, every joint
  double max_force_n = 20.0;                 ///< the bound on each contact's force
  int sweeps = 40;                           ///< projected Gauss-Seidel sweeps
};

struct SoftHandResult {
  JointVector q = JointVector::Zero();      ///< the compliant posture
  std::array<double, kMaxSegmentContacts> force_n{};  ///< per contact, along its normal on the hand
  std::array<double, kMaxSegmentContacts> gap_m{};    ///< per contact, its linearised gap at q (m; negative: still in)
  int contacts = 0;
};

/// One tick of the soft hand: the posture about q_reference that the contacts (found at
/// q_at_contacts, with the palm frame at `wrist`) allow. Contacts past kMaxSegmentContacts are
/// left out. Allocates nothing.
void soft_posture(const HandModel& model, const Pose& wrist, const JointVector& q_reference, const JointVector& q_at_contacts,
                  std::span<const SegmentContact> contacts, const SoftHandSettings& settings, SoftHandResult& out);

}  // namespace graspsim::avatar
