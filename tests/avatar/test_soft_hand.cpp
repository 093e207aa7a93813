// The soft-synergy hand: the bone-point Jacobian against finite differences of the bone poses
// (every bone, both hands); one contact's force and posture against the closed form of the
// linearised problem; the force bound; other fingers untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "avatar/hand_mesh.hpp"
#include "avatar/soft_hand.hpp"
#include "tests/avatar/test_support.hpp"

namespace graspsim::avatar {
namespace {

glm::dvec3 on_bone(const Skeleton& s, const JointVector& q, int slot, const glm::dvec3& local) {
  BonePoses poses;
  bone_poses(s, q, poses);
  const Pose& p = poses[static_cast<std::size_t>(slot)];
  return p.position_m + p.orientation * local;
}

TEST(SoftHand, TheBonePointJacobianIsTheDerivativeOfTheBonesPoint) {
  std::mt19937_64 rng(11);
  for (const Side side : {Side::right, Side::left}) {
    const HandModel m = test::model(side, 6);
    for (int trial = 0; trial < 4; ++trial) {
      const JointVector q = test::random_posture(m, rng);
      for (const Finger f : kAllFingers)
        for (int b = 0; b < kBonesPerFinger; ++b) {
          if (!bone_exists(f, static_cast<Bone>(b))) continue;
          const int slot = bone_slot(f, static_cast<Bone>(b));
          const glm::dvec3 local(0.01, 0.004, -0.003);
          const FingerJacobian j = bone_point_jacobian(m.skeleton, f, static_cast<Bone>(b), finger_joints(q, f), on_bone(m.skeleton, q, slot, local));
          for (int k = 0; k < kJointsPerFinger; ++k) {
            const double h = 1e-6;
            JointVector qp = q, qm = q;
            qp[finger_index(f) * kJointsPerFinger + k] += h;
            qm[finger_index(f) * kJointsPerFinger + k] -= h;
            const glm::dvec3 d = (on_bone(m.skeleton, qp, slot, local) - on_bone(m.skeleton, qm, slot, local)) / (2.0 * h);
            for (int r = 0; r < 3; ++r) EXPECT_NEAR(j(r, k), d[r], 1e-8) << finger_name(f) << " bone " << b << " joint " << k;
          }
        }
    }
  }
}

// One contact on the index's middle phalanx, 1 mm into an object, the reference where the
// contacts were found: f = 1 mm / W with W = n^T J K^-1 J^T n, the linearised gap closed
// exactly, K (q - q_r) = J^T n f, and no other finger moved.
TEST(SoftHand, OneContactTakesTheForceThatClosesItsGap) {
  const HandModel m = test::model(Side::right, 6);
  const JointVector q_r = m.mean_rad;
  const Pose wrist{{0.1, 0.0, 0.2}, glm::angleAxis(0.4, glm::normalize(glm::dvec3(1, 1, 0)))};
  const int slot = bone_slot(Finger::index, Bone::mp);
  BonePoses poses;
  bone_poses(m.skeleton, q_r, poses);
  const glm::dvec3 palm_point = poses[static_cast<std::size_t>(slot)].position_m + poses[static_cast<std::size_t>(slot)].orientation * glm::dvec3(0.01, -0.006, 0.0);
  const glm::dvec3 palm_normal = glm::normalize(glm::dvec3(0.2, 0.9, 0.1));
  const SegmentContact c{slot, wrist.position_m + wrist.orientation * palm_point, wrist.orientation * palm_normal, -0.001};
  SoftHandSettings settings;
  SoftHandResult r;
  soft_posture(m, wrist, q_r, q_r, std::span<const SegmentContact>(&c, 1), settings, r);
  const FingerJacobian j = bone_point_jacobian(m.skeleton, Finger::index, Bone::mp, finger_joints(q_r, Finger::index), palm_point);
  const Eigen::Vector4d a = j.transpose() * test::eigen(palm_normal);
  const double w = a.squaredNorm() / settings.joint_stiffness_n_m_per_rad;
  EXPECT_NEAR(r.force_n[0], 0.001 / w, 1e-9);
  const JointVector dq = r.q - q_r;
  EXPECT_NEAR(-0.001 + a.dot(dq.segment<4>(4)), 0.0, 1e-15);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(settings.joint_stiffness_n_m_per_rad * dq[4 + k], a[k] * r.force_n[0], 1e-12);
  for (int jdx = 0; jdx < kJointCount; ++jdx)
    if (jdx < 4 || jdx >= 8) {
      EXPECT_EQ(dq[jdx], 0.0) << "joint " << jdx;
    }
  // the bound: a reference 5 cm into the object would ask 13 N (the finger's stiffness at the
  // contact is 0.26 N/mm); bounded at 5 N, it gets 5 N and stays in
  SegmentContact deep = c;
  deep.separation_m = -0.05;
  settings.max_force_n = 5.0;
  soft_posture(m, wrist, q_r, q_r, std::span<const SegmentContact>(&deep, 1), settings, r);
  EXPECT_GT(0.05 / w, settings.max_force_n);
  EXPECT_EQ(r.force_n[0], settings.max_force_n);
  // apart, no force
  SegmentContact apart = c;
  apart.separation_m = 0.001;
  soft_posture(m, wrist, q_r, q_r, std::span<const SegmentContact>(&apart, 1), settings, r);
  EXPECT_EQ(r.force_n[0], 0.0);
  EXPECT_EQ(r.q, q_r);
}


// Three contacts on one finger (proximal, middle, distal) and one on another, some in, some
// out: the forces solve the complementarity problem of the linearised gaps (every gap >= 0
// to 1e-12 m, every force >= 0, and a gap open only where its force is zero).
TEST(SoftHand, ContactsOnOneFingerShareItsJointsByComplementarity) {
  const HandModel m = test::model(Side::left, 6);
  const JointVector q_r = m.mean_rad;
  const Pose wrist{};
  BonePoses poses;
  bone_poses(m.skeleton, q_r, poses);
  std::vector<SegmentContact> cs;
  const std::array<std::pair<int, double>, 4> which = {{{bone_slot(Finger::middle, Bone::pp), -0.002},
                                                         {bone_slot(Finger::middle, Bone::mp), -0.001},
                                                         {bone_slot(Finger::middle, Bone::dp), 0.0005},
                                                         {bone_slot(Finger::ring, Bone::dp), -0.003}}};
  for (const auto& [slot, sep] : which) {
    const Pose& p = poses[static_cast<std::size_t>(slot)];
    cs.push_back({slot, p.position_m + p.orientation * glm::dvec3(-0.008, -0.005, 0.0), p.orientation * glm::dvec3(0, -1, 0), sep});
  }
  SoftHandSettings settings;
  settings.sweeps = 400;  // converged far past the default, so the conditions hold to rounding
  SoftHandResult r;
  soft_posture(m, wrist, q_r, q_r, cs, settings, r);
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const auto f = static_cast<Finger>(cs[i].slot / kBonesPerFinger);
    const FingerJacobian j = bone_point_jacobian(m.skeleton, f, static_cast<Bone>(cs[i].slot % kBonesPerFinger),
                                                 finger_joints(q_r, f), cs[i].point_m);
    const double gap = cs[i].separation_m + (test::eigen(cs[i].normal).transpose() * j).dot((r.q - q_r).segment<4>(finger_index(f) * 4));
    EXPECT_GE(gap, -1e-12) << i;
    EXPECT_GE(r.force_n[i], 0.0) << i;
    EXPECT_LT(r.force_n[i] * gap, 1e-12) << i;
  }
  EXPECT_GT(r.force_n[0] + r.force_n[1], 0.0);
  EXPECT_GT(r.force_n[3], 0.0);
}


// The palm follows no joint: its contacts share one displacement on the palm's spring k_p.
// Two contacts 1 mm in with the same normal (two hull parts touching one flat surface) carry
// k_p x 1 mm together, not each; with the depth growing at 10 mm/s the damper adds c_p x 10 mm/s;
// two contacts with normals 60 deg apart solve the 2 x 2 system (W = N^T N / k_p) exactly.
// Before the palm had a stiffness each took the full bound (20 N) while in.
TEST(SoftHand, ThePalmYieldsOnItsSpringAndDamper) {
  const HandModel m = test::model(Side::right, 6);
  const JointVector q_r = m.mean_rad;
  const Pose wrist{};
  SoftHandSettings settings;
  settings.sweeps = 400;
  const glm::dvec3 up(0.0, 0.0, 1.0);
  std::array<SegmentContact, 2> two{SegmentContact{kPalmSlot, {0.0, 0.01, 0.0}, up, -0.001},
                                    SegmentContact{kPalmSlot, {0.0, 0.05, 0.0}, up, -0.001}};
  SoftHandResult r;
  soft_posture(m, wrist, q_r, q_r, two, settings, r);
  EXPECT_NEAR(r.force_n[0] + r.force_n[1], settings.palm_stiffness_n_per_m * 0.001, 1e-9);
  EXPECT_NEAR(r.palm_displacement_m.z, 0.001, 1e-12);
  EXPECT_NEAR(r.gap_m[0], 0.0, 1e-12);
  EXPECT_EQ(r.q, q_r);  // the fingers keep their posture
  for (SegmentContact& c : two) c.separation_rate_m_per_s = -0.01;
  soft_posture(m, wrist, q_r, q_r, two, settings, r);
  EXPECT_NEAR(r.force_n[0] + r.force_n[1], settings.palm_stiffness_n_per_m * 0.001 + settings.palm_damping_n_s_per_m * 0.01, 1e-9);
  // normals 60 deg apart, 1 and 1.5 mm in: f = -W^-1 b with W = [[1, 1/2], [1/2, 1]] / k_p
  const glm::dvec3 tilted(std::sin(M_PI / 3.0), 0.0, std::cos(M_PI / 3.0));
  two = {{SegmentContact{kPalmSlot, {0.0, 0.01, 0.0}, up, -0.001}, SegmentContact{kPalmSlot, {0.02, 0.01, 0.0}, tilted, -0.0015}}};
  soft_posture(m, wrist, q_r, q_r, two, settings, r);
  const double k = settings.palm_stiffness_n_per_m, det = 1.0 - 0.25;
  EXPECT_NEAR(r.force_n[0], k * (0.001 - 0.5 * 0.0015) / det, 1e-9);
  EXPECT_NEAR(r.force_n[1], k * (0.0015 - 0.5 * 0.001) / det, 1e-9);
}

}  // namespace
}  // namespace graspsim::avatar
