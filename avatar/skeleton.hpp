#pragma once
// The hand skeleton of the seed paper (section 2, Figure 1, Table 1): five Denavit-Hartenberg
// chains fixed to the palm frame at the carpus, 20 joint variables.
//
// Palm frame (right hand): origin at the carpus, +y toward the fingers, +z out of the back of the
// hand (the palm faces -z), +x toward the little finger (the thumb is on -x). This is the frame
// of the SynGrasp paradigmatic hand (data/hand/paradigmatic_hand_dh.csv), whose finger bases are
// Rz(+90 deg) then a translation; every chain here starts with that Rz(+90 deg), so each DH x
// axis points along the fingers at q = 0 and positive flexion closes the hand toward -z.
// The left hand is the right one (with the left ratios) mirrored through the y-z plane: every
// position is reflected x -> -x and every frame conjugated by that reflection, which keeps
// the frames right-handed and leaves joint angles and their signs unchanged.
#include <array>

#include "avatar/bone_lengths.hpp"
#include "avatar/hand_types.hpp"

namespace graspsim::avatar {

/// One standard Denavit-Hartenberg row: Rz(theta) Tz(d) Tx(a) Rx(alpha), theta = q + offset.
struct DhRow {
  double a_m = 0.0;               ///< link length along the new x
  double alpha_rad = 0.0;         ///< link twist about the new x
  double d_m = 0.0;               ///< offset along the old z
  double theta_offset_rad = 0.0;  ///< added to the joint angle
};

/// One finger: a fixed row 0 (the metacarpal of the long fingers; the carpal offset a_o, d_1 of
/// the thumb) and four joint rows. Joint k of the finger is the theta of rows[k].
struct FingerChain {
  DhRow fixed;                               ///< the carpus to the first joint (theta fixed)
  std::array<DhRow, kJointsPerFinger> rows;  ///< one per joint variable
  /// What of the chain's kinematics no joint moves, found once by build_skeleton so that a tick
  /// computes only what its joints move (the same numbers, so the same bits): the frame after
  /// the fixed row (the chain's root times it), the metacarpal's bone frame (the root turned by
  /// the fixed row's theta), and each joint row's cos and sin of alpha. Right-hand layout.
  using Frame = Eigen::Matrix<double, 4, 4, Eigen::DontAlign>;
  Frame first_frame = Frame::Identity();
  Frame metacarpal_frame = Frame::Identity();
  std::array<double, kJointsPerFinger> cos_alpha{}, sin_alpha{};
};

/// Bones per finger slot: mc, pp, mp, dp. The thumb has no mp (slot 2).
enum class Bone : int { mc = 0, pp = 1, mp = 2, dp = 3 };
inline constexpr int kBonesPerFinger = 4;
/// False only for the thumb's middle phalanx.
inline constexpr bool bone_exists(Finger f, Bone b) { return !(f == Finger::thumb && b == Bone::mp); }
/// Index of a bone in BonePoses.
inline constexpr int bone_slot(Finger f, Bone b) { return finger_index(f) * kBonesPerFinger + static_cast<int>(b); }

/// The constant skeleton of one hand.
struct Skeleton {
  Side side = Side::right;
  std::array<FingerChain, kFingerCount> chains;  ///< in the paper's finger order
  std::array<BoneLengths, kFingerCount> bones;   ///< the lengths the chains were built from
  HandSize size;                                 ///< what they were built for
};

/// Builds the skeleton of one side and size (documented in skeleton.cpp: rows, base angles,
/// sources). Throws std::invalid_argument when the size is out of range (check_hand_size).
Skeleton build_skeleton(Side side, const HandSize& size = {});

/// Frames of one finger in the palm frame: frames[0] after the fixed row (the first joint's
/// frame), frames[k] after joint row k (frames[4] sits at the fingertip).
struct FingerFrames {
  std::array<Pose, kJointsPerFinger + 1> frames;
};

/// Forward kinematics of one finger for its four joint angles (rad), palm frame.
FingerFrames finger_frames(const Skeleton& skeleton, Finger finger, const FingerJoints& q);

/// Fingertip position (m, palm frame): the end of the chain.
glm::dvec3 fingertip(const Skeleton& skeleton, Finger finger, const FingerJoints& q);

/// Analytic fingertip Jacobian d tip / d q_f (3 x 4, m/rad, palm frame), optionally returning
/// the tip position too.
FingerJacobian fingertip_jacobian(const Skeleton& skeleton, Finger finger, const FingerJoints& q,
                                  glm::dvec3* tip_out = nullptr);

/// The chain's tip in the finger's distal bone frame (bone_poses(), Bone::dp): (dp, 0, 0) for
/// the right hand, (-dp, 0, 0) for the left, whose frames' x axes point back along the bone.
glm::dvec3 tip_in_distal_frame(const Skeleton& skeleton, Finger finger);

/// A point fixed to the distal phalanx, given in its distal bone frame (m), in the palm frame.
/// At tip_in_distal_frame() it is fingertip(), bit for bit.
glm::dvec3 distal_point(const Skeleton& skeleton, Finger finger, const FingerJoints& q,
                        const glm::dvec3& point_in_distal_m);

/// Analytic Jacobian d x / d q_f (3 x 4, m/rad, palm frame) of the point of distal_point(),
/// optionally returning the point too. At tip_in_distal_frame() it is fingertip_jacobian().
FingerJacobian distal_point_jacobian(const Skeleton& skeleton, Finger finger, const FingerJoints& q,
                                     const glm::dvec3& point_in_distal_m, glm::dvec3* point_out = nullptr);

/// Analytic Jacobian d x / d q_f (3 x 4, m/rad, palm frame) of a point fixed to one bone of the
/// finger, given in the palm frame at posture q: column k is z_k x (x - o_k) for the joints the
/// bone follows, zero for the others (a long finger's metacarpal follows none).
FingerJacobian bone_point_jacobian(const Skeleton& skeleton, Finger finger, Bone bone, const FingerJoints& q,
                                   const glm::dvec3& point_palm_m);

/// Joint centres of one finger (m, palm frame): thumb TM, MCP, IP; long fingers MCP, PIP, DIP.
std::array<glm::dvec3, 3> joint_positions(const Skeleton& skeleton, Finger finger, const FingerJoints& q);

/// Global bone poses H_j(q) (paper eq. 2) in the palm frame, 4 slots per finger (bone_slot();
/// the thumb's mp slot repeats its dp frame and is never skinned). Each bone frame has its
/// origin at the bone's proximal joint and its x axis along the bone (right hand; the left
/// hand's frames are those conjugated by the reflection, so their x axes point back along the
/// bone). Flexion of the bone's proximal joint turns it about its z axis.
using BonePoses = std::array<Pose, kFingerCount * kBonesPerFinger>;
void bone_poses(const Skeleton& skeleton, const JointVector& q, BonePoses& out);

/// The joint angles of one finger taken out of the full vector.
inline FingerJoints finger_joints(const JointVector& q, Finger f) {
  return q.segment<kJointsPerFinger>(finger_index(f) * kJointsPerFinger);
}

}  // namespace graspsim::avatar
