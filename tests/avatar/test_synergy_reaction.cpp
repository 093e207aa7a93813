// The contact reactions fed into z: one segment against a fixed plane, the reference closing
// into it or not, against the closed form of the loop (the linearised gap is exact here: the
// contact's point, normal and the posture it was found at are held); no contact, no change.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <Eigen/Cholesky>
#include <glm/gtc/quaternion.hpp>

#include "avatar/soft_hand.hpp"
#include "avatar/synergy_reaction.hpp"
#include "tests/avatar/test_support.hpp"

namespace graspsim::avatar {
namespace {

struct PlaneCase {
  HandModel m;
  Pose wrist{{0.1, 0.0, 0.2}, glm::angleAxis(0.4, glm::normalize(glm::dvec3(1, 1, 0)))};
  HandState state;
  JointVector q0;
  SegmentContact c;
  JointVector a = JointVector::Zero();  // the contact's row n^T J on the whole posture
  SoftHandSettings soft;
  explicit PlaneCase(int synergies = 6, Finger finger = Finger::index) : m(test::model(Side::right, synergies)), state(mean_state(m)) {
    q0 = state.q;
    const int slot = bone_slot(finger, Bone::mp);
    BonePoses poses;
    bone_poses(m.skeleton, q0, poses);
    const Pose& p = poses[static_cast<std::size_t>(slot)];
    const glm::dvec3 x = p.position_m + p.orientation * glm::dvec3(0.01, -0.006, 0.0);
    const glm::dvec3 n = glm::normalize(glm::dvec3(0.2, 0.9, 0.1));
    c = {slot, wrist.position_m + wrist.orientation * x, wrist.orientation * n, -0.001};
    const FingerJacobian j = bone_point_jacobian(m.skeleton, finger, Bone::mp, finger_joints(q0, finger), x);
    a.segment<4>(4 * finger_index(finger)) = j.transpose() * test::eigen(n);
    soft.synergy_reaction_gain_per_n_m = 0.5;
  }
  double reference_gap() const { return c.separation_m + a.dot(state.q - q0); }
  void tick() {
    SoftHandResult r;
    soft_posture(m, wrist, state.q, q0, std::span<const SegmentContact>(&c, 1), soft, r);
    const SynergyReactionResult s = feed_reactions(m, r.q, soft.joint_stiffness_n_m_per_rad, soft.synergy_reaction_gain_per_n_m, state);
    ASSERT_EQ(s.step_fraction, 1.0);  // well inside the ranges
  }
};

// The reference's gap b = s + a (q_r - q0) is closed by the contact's force f = -b / W,
// W = |a|^2 / K; the joints hold q - q_r = a f / K, and the step k_c S^T K (q - q_r) moves b by
// -r b, r = k_c K |S^T a|^2 / |a|^2: b_k = b_0 (1 - r)^k, and z settles where the reference just
// touches the plane, z_inf = z_0 - b_0 S^T a / |S^T a|^2.
TEST(SynergyReaction, TheReferenceSettlesOnAFixedPlane) {
  PlaneCase p;
  const Eigen::VectorXd sa = p.m.synergies.transpose() * p.a;
  const double r = p.soft.synergy_reaction_gain_per_n_m * p.soft.joint_stiffness_n_m_per_rad * sa.squaredNorm() / p.a.squaredNorm();
  ASSERT_GT(r, 0.01);
  ASSERT_LT(r, 1.0);
  const double b0 = p.reference_gap();
  const SynergyVector z0 = p.state.z;
  for (int k = 1; k <= 2000; ++k) {
    p.tick();
    if (k <= 20) {
      EXPECT_NEAR(p.reference_gap(), b0 * std::pow(1.0 - r, k), 1e-15) << "tick " << k;
    }
  }
  EXPECT_NEAR(p.reference_gap(), 0.0, 1e-15);
  const SynergyVector z_inf = z0 - (b0 / sa.squaredNorm()) * sa;
  for (int k = 0; k < p.m.synergy_count; ++k) EXPECT_NEAR(p.state.z[k], z_inf[k], 1e-12) << k;
  EXPECT_EQ(p.state.q, synergy_posture(p.m, p.state.z));
}

// A constant drive d = c S^T a into the plane (the controller's pull, c < 0) against the
// reaction k_c S^T K (q - q_r) = k_c S^T a f: they balance at f = -c / k_c, the reference
// resting b = -f |a|^2 / K inside the plane.
TEST(SynergyReaction, AConstantDriveBalancesTheContactForce) {
  PlaneCase p;
  const Eigen::VectorXd sa = p.m.synergies.transpose() * p.a;
  const double c = -1e-4;
  const double f_expected = -c / p.soft.synergy_reaction_gain_per_n_m;
  for (int k = 0; k < 3000; ++k) {
    p.state.z += c * sa;
    p.state.q = synergy_posture(p.m, p.state.z);
    p.tick();
  }
  p.state.z += c * sa;  // the force is read where the tick solves it: after the drive, before the reaction's step
  p.state.q = synergy_posture(p.m, p.state.z);
  SoftHandResult r;
  soft_posture(p.m, p.wrist, p.state.q, p.q0, std::span<const SegmentContact>(&p.c, 1), p.soft, r);
  EXPECT_NEAR(r.force_n[0], f_expected, 1e-9);
  EXPECT_NEAR(p.reference_gap(), -f_expected * p.a.squaredNorm() / p.soft.joint_stiffness_n_m_per_rad, 1e-12);
}

// Without contacts the soft posture is the reference and the step is exactly zero: z and q
// keep their bits. A posture outside what the joints take (here pushed past the ranges) is
// cut along the step so that q_m + S z stays inside them.
TEST(SynergyReaction, NoContactNoChangeAndTheRangesHold) {
  PlaneCase p;
  const HandState before = p.state;
  const SynergyReactionResult s = feed_reactions(p.m, p.state.q, 0.5, 0.5, p.state);
  EXPECT_EQ(s.step_fraction, 1.0);
  EXPECT_EQ(p.state.z, before.z);
  EXPECT_EQ(p.state.q, before.q);
  // a soft posture 3 rad from the reference along S's first column: the whole step would leave
  // the ranges; the step taken ends on them
  const JointVector far = p.state.q + 3.0 * p.m.synergies.col(0);
  const SynergyReactionResult cut = feed_reactions(p.m, far, 0.5, 50.0, p.state);
  EXPECT_LT(cut.step_fraction, 1.0);
  const JointVector q = p.state.q;
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_GE(q[j], p.m.limits.lower_rad[j] - 1e-12) << j;
    EXPECT_LE(q[j], p.m.limits.upper_rad[j] + 1e-12) << j;
  }
  EXPECT_LT(((q - p.m.limits.lower_rad).cwiseMin(p.m.limits.upper_rad - q)).minCoeff(), 1e-12);  // on a range
}

// A contact on the middle finger's middle phalanx with the thumb and index haptic (the controller
// drives their tracked points): the step is
// k_c M^-2 S^T tau, M = I + G / mu, G = sum_f (J_f S_f)^T (J_f S_f) (here from central finite
// differences of the tracked points over z, not the analytic Jacobian the code uses): it keeps
// out of what the tips constrain. Along an eigendirection of G with g the step keeps
// (mu / (g + mu))^2 of itself and moves the tips sqrt(g) times that, at most
// max_x sqrt(x) / (1 + x)^2 = (3 / 16) sqrt(3) (at x = g / mu = 1 / 3) times sqrt(mu) |k_c S^T tau|.
// The plain step (no haptic fingers) moved them 60 times further than that bound.
TEST(SynergyReaction, TheStepKeepsOutOfWhatTheHapticFingertipsConstrain) {
  PlaneCase p(10, Finger::middle);  // 10 synergies: the two tips' 6 constraints leave z 4 free directions
  std::array<bool, kFingerCount> haptic{};
  haptic[static_cast<std::size_t>(finger_index(Finger::thumb))] = true;
  haptic[static_cast<std::size_t>(finger_index(Finger::index))] = true;
  SoftHandResult r;
  soft_posture(p.m, p.wrist, p.state.q, p.q0, std::span<const SegmentContact>(&p.c, 1), p.soft, r);
  const double k = p.soft.joint_stiffness_n_m_per_rad, kc = p.soft.synergy_reaction_gain_per_n_m;
  const Eigen::VectorXd c = kc * (p.m.synergies.transpose() * (k * (r.q - p.state.q)));
  ASSERT_GT(c.norm(), 0.0);
  const int n = p.m.synergy_count;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, n);
  const double h = 1e-6;
  for (const Finger f : {Finger::thumb, Finger::index}) {
    Eigen::MatrixXd jz(3, n);
    for (int i = 0; i < n; ++i) {
      SynergyVector up = p.state.z, down = p.state.z;
      up[i] += h;
      down[i] -= h;
      jz.col(i) = test::eigen((tracked_point(p.m, f, synergy_posture(p.m, up)) - tracked_point(p.m, f, synergy_posture(p.m, down))) / (2.0 * h));
    }
    g += jz.transpose() * jz;
  }
  const double mu = p.m.gains.damping_m2_per_rad2;
  const Eigen::MatrixXd metric = Eigen::MatrixXd::Identity(n, n) + g / mu;
  const Eigen::VectorXd expected = metric.ldlt().solve(metric.ldlt().solve(c));
  const HandState before = p.state;
  HandState plain = p.state;
  feed_reactions(p.m, r.q, k, kc, plain);
  const SynergyReactionResult s = feed_reactions(p.m, r.q, k, kc, p.state, haptic);
  ASSERT_EQ(s.step_fraction, 1.0);
  EXPECT_LT((Eigen::VectorXd(s.dz) - expected).norm(), 1e-6 * c.norm());
  EXPECT_GT(expected.norm(), 0.1 * c.norm());  // a free direction takes some of it
  const auto tips_moved = [&](const HandState& after) {
    double worst = 0.0;
    for (const Finger f : {Finger::thumb, Finger::index})
      worst = std::max(worst, glm::length(tracked_point(p.m, f, after.q) - tracked_point(p.m, f, before.q)));
    return worst;
  };
  const double bound = 3.0 / 16.0 * std::sqrt(3.0) * std::sqrt(mu) * c.norm();
  std::printf("[ measured ] step %.3e of %.3e kept; haptic tips moved %.3e m by it, %.3e m by the plain step; bound %.3e m\n",
              s.dz.norm(), c.norm(), tips_moved(p.state), tips_moved(plain), bound);
  EXPECT_LE(tips_moved(p.state), bound);
  EXPECT_GT(tips_moved(plain), 10.0 * bound);
}

}  // namespace
}  // namespace graspsim::avatar
