// The kinematics keep what no joint moves (each chain's first frame, the metacarpal frames, the
// rows' cos and sin of alpha) and turn the bone frames by the rows' own cos and sin of theta:
// speed only. These tests rebuild every frame as the chains were computed before (each DH row's
// four cosines and sines computed afresh, the bone turns by Eigen's AngleAxis) and ask for the
// same bits, signed zeros included, over seeded postures of both hands.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "avatar/kinematics.hpp"
#include "tests/avatar/test_support.hpp"

namespace graspsim::avatar {
namespace {

Transform dh(const DhRow& row, double q) {
  const double theta = q + row.theta_offset_rad;
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(row.alpha_rad), sa = std::sin(row.alpha_rad);
  Transform t = Transform::Identity();
  t.linear() << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca;
  t.translation() << row.a_m * ct, row.a_m * st, row.d_m;
  return t;
}

Transform turn_z(double angle) {
  Transform t = Transform::Identity();
  t.linear() = Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
  return t;
}

// the right-hand layout's frames, as skeleton.cpp computed them before it kept its constants
std::array<Transform, 5> reference_frames(const FingerChain& c, const FingerJoints& q) {
  std::array<Transform, 5> f;
  f[0] = turn_z(0.5 * std::numbers::pi) * dh(c.fixed, 0.0);
  for (int k = 0; k < 4; ++k) f[k + 1] = f[k] * dh(c.rows[k], q[k]);
  return f;
}

::testing::AssertionResult same_bits(const Transform& a, const Transform& b) {
  for (int i = 0; i < 16; ++i) {
    if (std::bit_cast<std::uint64_t>(a.matrix().data()[i]) != std::bit_cast<std::uint64_t>(b.matrix().data()[i]))
      return ::testing::AssertionFailure() << "entry " << i << ": " << a.matrix().data()[i] << " against " << b.matrix().data()[i];
  }
  return ::testing::AssertionSuccess();
}

TEST(KinematicsBits, FingerAndBoneFramesAreTheBitsOfTheChainComputedAfresh) {
  std::mt19937_64 rng(24);
  for (const Side side : {Side::right, Side::left}) {
    const HandModel m = test::model(side, 6);
    const Skeleton& s = m.skeleton;
    for (int trial = 0; trial < 200; ++trial) {
      const JointVector q = trial == 0 ? JointVector(JointVector::Zero()) : test::random_posture(m, rng);
      BoneTransforms bones;
      bone_transforms(s, q, bones);
      for (const Finger f : kAllFingers) {
        const FingerChain& c = s.chains[static_cast<std::size_t>(finger_index(f))];
        const FingerJoints qf = finger_joints(q, f);
        const std::array<Transform, 5> ref = reference_frames(c, qf);
        auto side_of = [&](const Transform& t) { return side == Side::left ? mirror(t) : t; };
        const auto frames = finger_transforms(s, f, qf);
        for (int k = 0; k < 5; ++k) EXPECT_TRUE(same_bits(frames[k], side_of(ref[k]))) << finger_name(f) << " frame " << k;
        auto bone_ref = [&](int row) {
          if (row == 0) return side_of(Transform(turn_z(0.5 * std::numbers::pi) * turn_z(c.fixed.theta_offset_rad)));
          return side_of(Transform(ref[row - 1] * turn_z(qf[row - 1] + c.rows[row - 1].theta_offset_rad)));
        };
        const Transform* slot = &bones[static_cast<std::size_t>(finger_index(f) * kBonesPerFinger)];
        const std::array<int, 4> rows = f == Finger::thumb ? std::array<int, 4>{2, 3, 4, 4} : std::array<int, 4>{0, 2, 3, 4};
        for (int b = 0; b < 4; ++b) EXPECT_TRUE(same_bits(slot[b], bone_ref(rows[b]))) << finger_name(f) << " bone " << b;
      }
    }
  }
}

}  // namespace
}  // namespace graspsim::avatar
