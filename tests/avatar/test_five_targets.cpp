// Five fingertip targets and few synergies: the controller's fixed point is the equal-weight
// least-squares fit of the five tips in synergy space (README "Five fingertip targets").
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>

#include "avatar/controller.hpp"
#include "tests/avatar/test_support.hpp"

namespace graspsim::avatar {
namespace {

using Tips = Eigen::Matrix<double, 3 * kFingerCount, 1>;

// The five tips of q_m + S z stacked (palm frame, the palm at the origin unturned).
Tips tips(const HandModel& m, const SynergyVector& z) {
  const JointVector q = synergy_posture(m, z);
  Tips t;
  for (Finger f : kAllFingers) t.segment<3>(3 * finger_index(f)) = test::eigen(fingertip(m, f, q));
  return t;
}

// Gauss-Newton on sum_f w_f |x_f - tip_f(z)|^2 with central-difference Jacobians, the thumb
// weighted by `thumb_weight` and the other fingers by 1: the fit computed without the controller.
SynergyVector least_squares_fit(const HandModel& m, const Tips& targets, double thumb_weight = 1.0) {
  Tips w = Tips::Ones();
  w.head<3>().setConstant(std::sqrt(thumb_weight));
  const int n = m.synergy_count;
  SynergyVector z = SynergyVector::Zero(n);
  for (int it = 0; it < 50; ++it) {
    Eigen::MatrixXd jac(3 * kFingerCount, n);
    for (int c = 0; c < n; ++c) {
      SynergyVector a = z, b = z;
      a[c] += 1e-6;
      b[c] -= 1e-6;
      jac.col(c) = (tips(m, a) - tips(m, b)) / 2e-6;
    }
    const Eigen::VectorXd step = (w.asDiagonal() * jac).colPivHouseholderQr().solve(w.asDiagonal() * (targets - tips(m, z)));
    z += step;
    if (step.norm() < 1e-13) break;
  }
  return z;
}

class FiveTargets : public testing::TestWithParam<int> {};

// Without ranges, saturation and posture spring, the tick converges to the stationary point of
// the unweighted sum of squared fingertip distances: the same z as Gauss-Newton, each finger's
// spring weighing alike.
TEST_P(FiveTargets, TheFixedPointIsTheEqualWeightLeastSquaresFit) {
  HandModel m = test::model(Side::right, GetParam());
  m.limits.lower_rad.setConstant(-1e3);
  m.limits.upper_rad.setConstant(1e3);
  m.gains.posture_stiffness_n_m_per_rad = 0.0;
  m.gains.max_stretch_m = 1.0;
  FingerTargets targets;
  SynergyVector z_true(m.synergy_count);
  for (int i = 0; i < m.synergy_count; ++i) z_true[i] = 0.4 * (i % 2 == 0 ? 1.0 : -1.0) / (1 + i);
  // the tips of a posture off the subspace: q_m + S z_true plus 0.1 rad on every joint
  const JointVector off = synergy_posture(m, z_true) + JointVector::Constant(0.1);
  Tips x;
  for (Finger f : kAllFingers) {
    const auto i = static_cast<std::size_t>(finger_index(f));
    targets.active[i] = true;
    targets.position_m[i] = fingertip(m, f, off);
    x.segment<3>(3 * finger_index(f)) = test::eigen(targets.position_m[i]);
  }
  HandState s = mean_state(m);
  for (int k = 0; k < 20000; ++k) ASSERT_EQ(update(m, targets, s).status, UpdateStatus::ok);
  const SynergyVector fit = least_squares_fit(m, x);
  EXPECT_LT((s.z - fit).cwiseAbs().maxCoeff(), 1e-6) << "controller " << s.z.transpose() << "\nfit " << fit.transpose();
  const double residual = (x - tips(m, s.z)).norm();
  EXPECT_GT(residual, 1e-3);  // the five tips are out of reach of n_z synergies
  EXPECT_NEAR(residual, (x - tips(m, fit)).norm(), 1e-9);
  // and not another weighting: the thumb counted twice moves the fit by far more than that
  EXPECT_GT((s.z - least_squares_fit(m, x, 2.0)).cwiseAbs().maxCoeff(), 1e-4);
}

INSTANTIATE_TEST_SUITE_P(SynergyCounts, FiveTargets, testing::Values(2, 3, 5));

}  // namespace
}  // namespace graspsim::avatar
