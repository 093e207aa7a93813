// The wrist taking what the joints' ranges cannot: a contact whose finger is at its ranges in
// every direction the contact pushes keeps its whole depth in the soft posture, and the wrist
// moves by eq. 5's gain times the force that would close it; a contact the joints can relieve
// moves nothing.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "avatar/soft_hand.hpp"
#include "avatar/wrist_yield.hpp"
#include "tests/avatar/test_support.hpp"

namespace graspsim::avatar {
namespace {

TEST(WristYield, TheWristTakesTheDepthTheRangesLeave) {
  HandModel m = test::model(Side::right, 6);
  m.palm_orientation = glm::angleAxis(0.7, glm::normalize(glm::dvec3(0.3, -1, 0.5)));
  m.gains.wrist_gain_m_per_n = 0.004;
  HandState state = mean_state(m, {0.1, 0.0, 0.2});
  const Pose wrist = wrist_pose(m, state);
  const int slot = bone_slot(Finger::index, Bone::mp);
  const glm::dvec3 local(0.01, -0.006, 0.0);
  // the index's abduction at its upper range, its MCP and PIP flexion at their lower (the DIP
  // does not move the middle phalanx), and the normal n = J3^-T d for d = (+1, -1, -1), so that
  // the contact's row a = J^T n pushes every joint it moves out of its range
  JointVector q_r = state.q;
  q_r[4] = m.limits.upper_rad[4];
  q_r[5] = m.limits.lower_rad[5];
  q_r[6] = m.limits.lower_rad[6];
  BonePoses poses;
  bone_poses(m.skeleton, q_r, poses);
  const glm::dvec3 x = poses[static_cast<std::size_t>(slot)].position_m + poses[static_cast<std::size_t>(slot)].orientation * local;
  const FingerJacobian j = bone_point_jacobian(m.skeleton, Finger::index, Bone::mp, finger_joints(q_r, Finger::index), x);
  const Eigen::Matrix3d j3 = j.leftCols<3>();
  const Eigen::Vector3d n_e = (j3.transpose().inverse() * Eigen::Vector3d(1.0, -1.0, -1.0)).normalized();
  const glm::dvec3 n_palm(n_e.x(), n_e.y(), n_e.z());
  const Eigen::Vector4d a = j.transpose() * n_e;
  ASSERT_GT(a[0], 0.0);
  ASSERT_LT(a[1], 0.0);
  ASSERT_LT(a[2], 0.0);
  ASSERT_EQ(a[3], 0.0);
  const SegmentContact c{slot, wrist.position_m + wrist.orientation * x, wrist.orientation * n_palm, -0.002};
  SoftHandSettings settings;
  SoftHandResult r;
  soft_posture(m, wrist, q_r, q_r, std::span<const SegmentContact>(&c, 1), settings, r);
  EXPECT_EQ(r.q, q_r);                      // the ranges hold every joint
  EXPECT_EQ(r.gap_m[0], -0.002);            // so the whole depth remains
  const double w = a.squaredNorm() / settings.joint_stiffness_n_m_per_rad;
  EXPECT_NEAR(r.unheld_n[0], 0.002 / w, 1e-12);
  const glm::dvec3 before = state.wrist_m;
  // 37 mm asked: the bound (AStepStopsAtTheContactsMargin) kept out of the way
  const glm::dvec3 f = yield_wrist(m, std::span<const SegmentContact>(&c, 1), r, 1.0, state);
  const glm::dvec3 expected = 0.004 * (0.002 / w) * n_palm;  // the normal on the palm's axes
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(f[i], (0.002 / w) * c.normal[i], 1e-12);
    EXPECT_NEAR(state.wrist_m[i] - before[i], expected[i], 1e-15) << i;
  }
  // moved along the contact's normal in the world: the segment comes out by k_w r (n . n = 1)
  const glm::dvec3 moved = wrist_pose(m, state).position_m - wrist.position_m;
  EXPECT_NEAR(glm::dot(moved, c.normal), 0.004 * 0.002 / w, 1e-15);
  // inside the ranges the joints relieve the same contact: nothing left for the wrist
  HandState free_state = mean_state(m, {0.1, 0.0, 0.2});
  BonePoses poses_free;
  bone_poses(m.skeleton, free_state.q, poses_free);
  const glm::dvec3 x0 = poses_free[static_cast<std::size_t>(slot)].position_m + poses_free[static_cast<std::size_t>(slot)].orientation * local;
  const SegmentContact c0{slot, wrist.position_m + wrist.orientation * x0, wrist.orientation * n_palm, -0.001};
  soft_posture(m, wrist, free_state.q, free_state.q, std::span<const SegmentContact>(&c0, 1), settings, r);
  const glm::dvec3 still = free_state.wrist_m;
  EXPECT_LT(glm::length(yield_wrist(m, std::span<const SegmentContact>(&c0, 1), r, 0.005, free_state)), 1e-12);  // rounding of the closed gap
  EXPECT_LT(glm::length(free_state.wrist_m - still), 1e-14);
}

// r_i = depth_i / W_ii grows without bound as a contact nears its joint: a start posture 2 mm
// into an object at W_ii = 2e-6 m/N asks k_w r = 4 m of the wrist. The step stops at the bound
// (the contacts' margin), along the same direction; below it, it is eq. 5's k_w sum_i n_i r_i.
TEST(WristYield, AStepStopsAtTheContactsMargin) {
  HandModel m = test::model(Side::right, 6);
  m.palm_orientation = glm::angleAxis(0.4, glm::normalize(glm::dvec3(1.0, 0.2, -0.3)));
  m.gains.wrist_gain_m_per_n = 0.004;
  HandState state = mean_state(m, {0.1, 0.0, 0.2});
  const glm::dvec3 n1 = glm::normalize(glm::dvec3(0.2, -0.3, 1.0));
  const glm::dvec3 n2 = glm::normalize(glm::dvec3(-0.5, 0.1, 1.0));
  const SegmentContact c[2] = {{bone_slot(Finger::index, Bone::pp), glm::dvec3(0.0), n1, -0.002},
                               {bone_slot(Finger::middle, Bone::pp), glm::dvec3(0.0), n2, -0.001}};
  SoftHandResult r;
  r.contacts = 2;
  r.gap_m[0] = -0.002;
  r.gap_m[1] = -0.001;
  r.unheld_n[0] = 0.002 / 2e-6;
  r.unheld_n[1] = 0.001 / 1e-3;
  const glm::dvec3 f_expected = r.unheld_n[0] * n1 + r.unheld_n[1] * n2;
  const glm::dvec3 before = wrist_pose(m, state).position_m;
  const glm::dvec3 f = yield_wrist(m, std::span<const SegmentContact>(c, 2), r, 0.005, state);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(f[i], f_expected[i], 1e-9);  // the force is reported whole
  const glm::dvec3 moved = wrist_pose(m, state).position_m - before;
  EXPECT_NEAR(glm::length(moved), 0.005, 1e-15);  // unbounded: 0.004 |f| = 4.0 m
  EXPECT_NEAR(glm::length(glm::cross(moved, f_expected)) / glm::length(f_expected), 0.0, 1e-15);  // along the force
  EXPECT_GT(glm::dot(moved, f_expected), 0.0);
  // below the bound the step is k_w f itself: the second contact alone asks 4 mm
  r.unheld_n[0] = 0.0;
  const glm::dvec3 before2 = wrist_pose(m, state).position_m;
  yield_wrist(m, std::span<const SegmentContact>(c, 2), r, 0.005, state);
  const glm::dvec3 moved2 = wrist_pose(m, state).position_m - before2;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(moved2[i], 0.004 * r.unheld_n[1] * n2[i], 1e-15);
}

}  // namespace
}  // namespace graspsim::avatar
