#pragma once
// The skinned hand mesh: a glTF 2.0 hand (data/hand/webxr-generic-hand/{right,left}.glb, WebXR
// joint layout) driven by this skeleton with linear blend skinning (seed paper eq. 2, after
// Kavan 2007): v_i = sum_j w_ij K_j(q) v_i^0, sum_j w_ij = 1.
//
// Retargeting: each glTF joint follows one bone of the skeleton (wrist: the palm; X-metacarpal:
// mc; X-phalanx-proximal: pp; -intermediate: mp; -distal and -tip: dp). A joint keeps its bind
// orientation turned by its bone's rotation since the reference posture q = 0,
// dR_b = A R_b(q) R_b(0)^T A^T (A: palm frame -> mesh frame), and its position hangs off the
// previous joint of its finger by the mesh's own bone vector turned by that joint's dR, so the
// mesh keeps its own proportions. K_j = G_j(q) * inverse_bind_j; at q = 0, G_j is the bind pose.
// The mesh's bind pose is an open flat hand, which q = 0 (straight fingers) approximates.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "avatar/skeleton.hpp"

namespace graspsim::avatar {

/// A skinned hand mesh loaded from glTF, with the mapping of its joints onto the skeleton.
struct HandMesh {
  Side side = Side::kRight;
  std::vector<Eigen::Vector3d> bind_positions;  ///< v_i^0, mesh frame (m)
  std::vector<std::uint32_t> indices;           ///< triangles
  std::vector<std::array<int, 4>> vertex_joints;
  std::vector<std::array<double, 4>> vertex_weights;  ///< normalised to sum 1 at load
  std::vector<std::string> joint_names;
  std::vector<Eigen::Matrix4d> inverse_bind;  ///< per joint
  std::vector<Eigen::Matrix4d> bind_global;   ///< per joint, the bind pose G_j^0
  std::vector<int> bone_slot;                 ///< per joint: index into BoneTransforms, -1 = palm
  std::vector<int> chain_parent;              ///< per joint: previous joint of its finger, -1 = none
  Transform palm_to_mesh = Transform::Identity();  ///< A: palm frame -> mesh frame
};

/// Loads a WebXR-layout hand .glb. Throws std::invalid_argument naming the file and what is
/// wrong (missing skin, joint, attribute, or unsupported component type).
HandMesh load_hand_mesh(const std::string& path, Side side);

/// Joint matrices K_j(q) = G_j(q) inverse_bind_j (mesh frame), one per glTF joint.
void skinning_matrices(const HandMesh& mesh, const Skeleton& skeleton, const JointVector& q,
                       std::vector<Eigen::Matrix4d>& out);

/// Linear blend skinning (eq. 2) of every vertex with the given joint matrices.
void skin_vertices(const HandMesh& mesh, const std::vector<Eigen::Matrix4d>& joint_matrices,
                   std::vector<Eigen::Vector3d>& out);

}  // namespace graspsim::avatar
