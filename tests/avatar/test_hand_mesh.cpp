// Skinned mesh: the WebXR hand loads, its weights sum to 1, the reference posture reproduces the
// bind mesh, and skinning moves the mesh's fingers the way the skeleton moves.
#include <gtest/gtest.h>

#include <cstdio>

#include "avatar/hand_mesh.hpp"
#include "tests/avatar/test_support.hpp"

namespace graspsim::avatar {
namespace {

std::string glb(Side side) {
  return std::string(GRASPSIM_DATA_DIR) + "/hand/webxr-generic-hand/" + (side == Side::kRight ? "right" : "left") + ".glb";
}

int joint(const HandMesh& m, const std::string& name) {
  for (std::size_t j = 0; j < m.joint_names.size(); ++j)
    if (m.joint_names[j] == name) return static_cast<int>(j);
  return -1;
}

TEST(AvatarHandMesh, LoadsBothHandsWithUnitWeights) {
  for (Side side : {Side::kRight, Side::kLeft}) {
    const HandMesh m = load_hand_mesh(glb(side), side);
    EXPECT_EQ(m.bind_positions.size(), 1360u);
    EXPECT_EQ(m.indices.size(), 3u * 2314u);
    EXPECT_EQ(m.joint_names.size(), 25u);
    for (const auto& w : m.vertex_weights) EXPECT_NEAR(w[0] + w[1] + w[2] + w[3], 1.0, 1e-12);
    EXPECT_NEAR(m.palm_to_mesh.linear().determinant(), 1.0, 1e-12);
    // the bind pose and the inverse bind matrices agree: G_j^0 * IBM_j = I
    for (std::size_t j = 0; j < m.inverse_bind.size(); ++j)
      EXPECT_LT((m.bind_global[j] * m.inverse_bind[j] - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-5);
  }
}

TEST(AvatarHandMesh, ReferencePostureReproducesTheBindMesh) {
  for (Side side : {Side::kRight, Side::kLeft}) {
    const HandMesh m = load_hand_mesh(glb(side), side);
    const Skeleton s = build_skeleton(side);
    std::vector<Eigen::Matrix4d> k;
    std::vector<Eigen::Vector3d> v;
    skinning_matrices(m, s, JointVector::Zero(), k);
    skin_vertices(m, k, v);
    double worst = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) worst = std::max(worst, (v[i] - m.bind_positions[i]).norm());
    EXPECT_LT(worst, 1e-5);  // float data: the bind matrices invert to about 1e-6
  }
}

TEST(AvatarHandMesh, SkinnedFingersFollowTheSkeleton) {
  for (Side side : {Side::kRight, Side::kLeft}) {
    const HandMesh m = load_hand_mesh(glb(side), side);
    const HandModel model = test::model(side, 2);
    std::vector<Eigen::Matrix4d> k;
    skinning_matrices(m, model.skeleton, model.mean_rad, k);
    for (Finger f : {Finger::kIndex, Finger::kMiddle}) {
      const std::string tip = std::string(finger_name(f)) + "-finger-tip";
      const int j = joint(m, tip);
      ASSERT_GE(j, 0);
      // the tip joint's displacement in the mesh vs the skeleton's fingertip displacement
      const Eigen::Vector4d bind = m.bind_global[static_cast<std::size_t>(j)].col(3);
      const Vec3 moved_mesh = (k[static_cast<std::size_t>(j)] * bind).head<3>() - bind.head<3>();
      const Vec3 moved_skeleton = m.palm_to_mesh.linear() * (fingertip(model, f, model.mean_rad) -
                                                             fingertip(model, f, JointVector::Zero()));
      std::printf("%s %s: mesh tip moved %.1f mm, skeleton tip %.1f mm, direction cosine %.3f\n",
                  std::string(side_name(side)).c_str(), tip.c_str(), moved_mesh.norm() * 1e3, moved_skeleton.norm() * 1e3,
                  moved_mesh.normalized().dot(moved_skeleton.normalized()));
      EXPECT_GT(moved_mesh.normalized().dot(moved_skeleton.normalized()), 0.9) << side_name(side) << " " << tip;
      EXPECT_NEAR(moved_mesh.norm() / moved_skeleton.norm(), 1.0, 0.35) << side_name(side) << " " << tip;
    }
    // the wrist does not move
    const int w = joint(m, "wrist");
    EXPECT_LT((k[static_cast<std::size_t>(w)] - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-5);
  }
}

TEST(AvatarHandMesh, BadFileIsRejected) {
  EXPECT_THROW(load_hand_mesh("/nonexistent/hand.glb", Side::kRight), std::invalid_argument);
  EXPECT_THROW(load_hand_mesh(GRASPSIM_DATA_DIR "/hand/santello_synergies.csv", Side::kRight), std::invalid_argument);
}

}  // namespace
}  // namespace graspsim::avatar
