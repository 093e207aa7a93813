#pragma once
// The skinned hand (seed paper eq. 2, linear blend skinning after Kavan 2007): a glTF 2.0 hand
// mesh (data/hand/webxr-generic-hand/, or any skinned hand through HandJointNames) fitted to the
// model's skeleton, then moved by it: v_i(q) = sum_j w_ij K_j(q) v_i^rest, sum_j w_ij = 1.
//
// Fitting (hand_mesh_fit.cpp), once at load: the mesh's palm is turned and scaled onto the
// palm frame (a least-squares fit of the wrist and the four MCPs); per finger, the rest posture
// rest_rad is the model posture whose bones best match the directions of the mesh's bones; each
// mesh bone is then mapped onto the model's bone at that posture (turned onto it, stretched
// along it to its length, scaled across it by the hand's overall scale), so that the mesh's
// joints sit on the model's joints and the end of its skin on the model's fingertip. Skinning
// moves each bone rigidly from the rest posture: K_b(q) = H_b(q) H_b(rest)^-1 (palm frame).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>

#include "avatar/hand_model.hpp"

namespace graspsim::avatar {

/// Largest .glb a caller should read (the shipped ones are under 100 kB).
inline constexpr std::size_t kMaxHandMeshBytes = std::size_t{64} << 20;

/// Skinning slots: the 20 bone slots of bone_slot(), then the palm.
inline constexpr int kPalmSlot = kFingerCount * kBonesPerFinger;
inline constexpr int kSkinSlots = kPalmSlot + 1;

/// The glTF node names of a hand's skin joints, by role. Every skin joint must be named here,
/// and every name here must be a skin joint. Defaults: the WebXR hand (webxr()).
struct HandJointNames {
  std::string wrist;  ///< follows the palm; its position is the palm frame's origin (carpus)
  /// Per finger (paper order): metacarpal base, proximal phalanx base (MCP), intermediate
  /// phalanx base (PIP; empty for the thumb), distal phalanx base (DIP / thumb IP), tip. The
  /// thumb's metacarpal base is its TM joint; a long finger's follows the palm.
  std::array<std::array<std::string, 5>, kFingerCount> fingers;

  /// wrist; thumb-metacarpal, thumb-phalanx-proximal, thumb-phalanx-distal, thumb-tip;
  /// index-finger-metacarpal, index-finger-phalanx-proximal, -intermediate, -distal,
  /// index-finger-tip; the same for middle, ring and pinky.
  static HandJointNames webxr();
};

/// Where a pinch touches a finger: a point on the skinned surface of its distal phalanx, the
/// most palmar point of the distal pad, in the distal bone frame (bone_poses(), Bone::dp). The
/// session tracks point_m - r * normal for a proxy of radius r (HandModel::tracked_point_m).
struct FingerPad {
  glm::dvec3 point_m{0.0};     ///< on the skin, distal bone frame
  glm::dvec3 normal{0.0};      ///< outward unit surface normal there, distal bone frame
  double half_thickness_m = 0.0;  ///< half the finger's thickness through the pad along the normal
};

/// A skinned hand fitted to one skeleton (constant; built once at load time).
struct HandMesh {
  Side side = Side::right;
  Skeleton skeleton;                            ///< the skeleton it was fitted to
  JointVector rest_rad = JointVector::Zero();   ///< the posture of the mesh's bind pose
  std::vector<glm::dvec3> rest_positions_m;     ///< fitted vertices at rest, palm frame
  std::vector<glm::dvec3> rest_normals;         ///< unit, at rest, palm frame
  std::vector<std::uint32_t> triangles;         ///< 3 vertex indices per triangle
  std::vector<std::array<std::uint8_t, 4>> vertex_slots;  ///< per vertex: skinning slots
  std::vector<std::array<double, 4>> vertex_weights;      ///< per vertex: weights, sum 1
  std::vector<std::string> joint_names;         ///< the glTF skin joints
  std::vector<int> joint_slots;                 ///< per glTF joint: the slot it follows
  std::vector<glm::dvec3> rest_joints_m;        ///< per glTF joint: fitted position at rest
  std::array<FingerPad, kFingerCount> pads;     ///< per finger
  std::array<glm::dmat4, kSkinSlots> rest_inverse;  ///< H_b(rest)^-1 per slot (identity: palm)
};

/// Reads a skinned hand from the bytes of a .glb (`where` names them in messages) and fits it
/// to the model's skeleton, its rest posture sought near the model's mean. Throws std::invalid_argument "<where>: <what> (<fix>)" for bytes that are not
/// a .glb, no skinned mesh, no joints, no JOINTS_0 / WEIGHTS_0 / NORMAL, weights that do not
/// sum to 1, a joint name not in `names` or a name of `names` not in the skin, or bones that
/// cannot be matched to the model's. Reads no file: the caller does.
HandMesh load_hand_mesh(std::string_view glb_bytes, const std::string& where, const HandModel& model,
                        const HandJointNames& names = HandJointNames::webxr());

/// The skinned hand of one posture: outputs sized once by make_skinned_hand.
struct SkinnedHand {
  std::vector<glm::dvec3> positions_m;  ///< per vertex, world
  std::vector<glm::dvec3> normals;      ///< per vertex, unit
  /// K_b(q) per slot (world), for a renderer that skins on the GPU: v = sum_k w_k K_k v_rest.
  std::array<glm::dmat4, kSkinSlots> slot_matrices{};
};

/// Outputs sized for `mesh`.
SkinnedHand make_skinned_hand(const HandMesh& mesh);

/// Skins the mesh at posture q with the palm frame at `wrist` in the world (paper eq. 2; see
/// wrist_pose()); normals by the cofactor of each vertex's blended matrix. Allocates nothing.
void skin_hand(const HandMesh& mesh, const JointVector& q, const Pose& wrist, SkinnedHand& out);

/// Distance along the unit direction `dir` from `origin` to the nearest triangle it crosses
/// (t > 1e-9 m), or nullopt (Moller and Trumbore 1997).
std::optional<double> ray_mesh_distance(const std::vector<glm::dvec3>& positions,
                                        const std::vector<std::uint32_t>& triangles, const glm::dvec3& origin,
                                        const glm::dvec3& dir);

}  // namespace graspsim::avatar
