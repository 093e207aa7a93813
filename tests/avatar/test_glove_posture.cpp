// The glove's posture map (avatar/glove_posture.hpp): curls put each flexion joint linearly
// in its range, splay the abduction joint, and the synergy fit is the least-squares one.
#include <gtest/gtest.h>

#include <random>

#include "avatar/glove_posture.hpp"
#include "tests/avatar/test_support.hpp"

namespace graspsim::avatar {
namespace {

TEST(GlovePosture, CurlsAreLinearBetweenTheBounds) {
  const HandModel m = test::model(Side::right, 6);
  GloveCurls c{};
  for (std::size_t f = 0; f < 5; ++f) c[f] = {{0.0, 0.5, 1.0}, -1.0};
  c[2].splay = 0.5;
  c[3].flexion = {2.0, -1.0, 0.25};  // out of 0..1: clamped
  const JointVector q = glove_joint_angles(m.limits, c);
  const JointLimits& l = m.limits;
  for (int f = 0; f < 5; ++f) {
    const int j = f * 4;
    EXPECT_EQ(q[j + 1], f == 3 ? l.upper_rad[j + 1] : l.lower_rad[j + 1]);
    EXPECT_EQ(q[j + 2], f == 3 ? l.lower_rad[j + 2] : l.lower_rad[j + 2] + 0.5 * (l.upper_rad[j + 2] - l.lower_rad[j + 2]));
    EXPECT_EQ(q[j + 3], f == 3 ? l.lower_rad[j + 3] + 0.25 * (l.upper_rad[j + 3] - l.lower_rad[j + 3]) : l.upper_rad[j + 3]);
    if (f != 2) {
      EXPECT_DOUBLE_EQ(q[j], l.lower_rad[j]);
    }
  }
  EXPECT_DOUBLE_EQ(q[8], l.lower_rad[8] + 0.75 * (l.upper_rad[8] - l.lower_rad[8]));
}

TEST(GlovePosture, TheFitRecoversAPostureInTheSynergySpace) {
  for (const int n_z : {1, 2, 6, 15}) {
    const HandModel m = test::model(Side::right, n_z);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> g(0.0, 0.3);
    SynergyVector z0(n_z);
    for (int i = 0; i < n_z; ++i) z0[i] = g(rng);
    const SynergyVector z = fit_synergies(m, synergy_posture(m, z0));
    EXPECT_LT((z - z0).norm(), 1e-12) << n_z;
  }
}

TEST(GlovePosture, TheFitIsTheLeastSquaresOne) {
  const HandModel m = test::model(Side::right, 3);
  std::mt19937_64 rng(11);
  const JointVector q = test::random_posture(m, rng);
  const SynergyVector z = fit_synergies(m, q);
  // the residual is orthogonal to every synergy: no step along one makes it smaller
  const JointVector residual = synergy_posture(m, z) - q;
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(m.synergies.col(i).dot(residual)), 1e-12) << i;
  EXPECT_GT(residual.norm(), 0.1);  // a random posture is not in a 3-synergy space
}

TEST(GlovePosture, GloveLimitsAreTheModelsLessTheThumbSlide) {
  const HandModel m = test::model(Side::right, 2);
  const JointLimits g = glove_limits(m.skeleton);
  for (int j = 4; j < kJointCount; ++j) {
    EXPECT_EQ(g.lower_rad[j], m.limits.lower_rad[j]) << joint_name(j);
    EXPECT_EQ(g.upper_rad[j], m.limits.upper_rad[j]) << joint_name(j);
  }
  for (int j = 0; j < 4; ++j)  // the slide keeps each thumb range's width
    EXPECT_NEAR(g.upper_rad[j] - g.lower_rad[j], m.limits.upper_rad[j] - m.limits.lower_rad[j], 1e-12) << joint_name(j);
}

}  // namespace
}  // namespace graspsim::avatar
