// The range-constrained step (range_qp.hpp) against the optimality (KKT) conditions of its QP:
// feasible, M dz - c = sum of the working set's normals times nonnegative multipliers, and the
// same minimiser from a cold and a warm start; with n_z = 15 up to a dozen bounds meet.
#include <gtest/gtest.h>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "avatar/range_qp.hpp"
#include "tests/avatar/test_support.hpp"

namespace graspsim::avatar {
namespace {

struct Problem {
  SynergySquare metric;
  SynergyVector c;
  JointVector q;
};

// M = I + B B^T / mu-like (condition up to ~1e4, like I + G/mu), c large enough that the
// unconstrained step leaves the ranges, q inside the ranges with some joints exactly on a bound.
Problem random_problem(const HandModel& m, std::mt19937_64& rng) {
  const int n = m.synergy_count;
  std::normal_distribution<double> normal(0.0, 1.0);
  Problem p;
  SynergySquare b(n, 6);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 6; ++k) b(i, k) = 10.0 * normal(rng);
  p.metric = b * b.transpose();
  p.metric.diagonal().array() += 1.0;
  p.c = SynergyVector(n);
  for (int i = 0; i < n; ++i) p.c[i] = 200.0 * normal(rng);
  SynergyVector z(n);
  for (int i = 0; i < n; ++i) z[i] = 0.3 * normal(rng);
  p.q = synergy_posture(m, z);
  for (int j = 0; j < kJointCount; ++j) p.q[j] = std::clamp(p.q[j], m.limits.lower_rad[j], m.limits.upper_rad[j]);
  return p;
}

double violation(const HandModel& m, const JointVector& q) {
  double v = 0.0;
  for (int j = 0; j < kJointCount; ++j) v = std::max({v, m.limits.lower_rad[j] - q[j], q[j] - m.limits.upper_rad[j]});
  return v;
}

TEST(AvatarRangeQp, SolutionSatisfiesTheKktConditionsFromColdAndWarmStarts) {
  for (int n_z : {1, 2, 6, 15}) {
    const HandModel m = test::model(Side::right, n_z);
    const int n = n_z;
    std::mt19937_64 rng(300 + static_cast<unsigned>(n_z));
    int with_active = 0, max_active = 0;
    for (int trial = 0; trial < 200; ++trial) {
      Problem p = random_problem(m, rng);
      SynergyMetric metric;
      metric.n = n;
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < n; ++k) metric.m[static_cast<std::size_t>(i * kSynergyStride + k)] = p.metric(i, k);
      ASSERT_TRUE(metric.llt.factor(metric.m, n));
      RangeSet cold = 0;
      SynergyVector dz(n);
      const RangeStepResult r = range_constrained_step(m, p.q, metric, p.c, cold, dz);
      ASSERT_TRUE(r.ok);
      const JointVector q1 = p.q + m.synergies * dz;
      EXPECT_LE(violation(m, q1), 1e-12) << "n_z " << n_z << " trial " << trial;

      // KKT certificate (sufficient for this convex QP): every bound of the returned working set
      // is met, and M dz - c = sum over it of lambda_k a_k with every lambda_k >= 0 (the other
      // bounds take lambda = 0 and are feasible, checked above)
      Eigen::MatrixXd normals(n, 0);
      for (int k = 0; k < 2 * kJointCount; ++k) {
        if ((cold & (RangeSet{1} << k)) == 0) continue;
        const int j = k / 2;
        const double gap = (k & 1) ? m.limits.upper_rad[j] - q1[j] : q1[j] - m.limits.lower_rad[j];
        EXPECT_LT(std::abs(gap), 1e-12) << "n_z " << n_z << " trial " << trial << " bound " << k;
        normals.conservativeResize(n, normals.cols() + 1);
        normals.col(normals.cols() - 1) = ((k & 1) ? -1.0 : 1.0) * m.synergies.row(j).transpose();
      }
      EXPECT_EQ(normals.cols(), r.active);
      const Eigen::VectorXd gradient = p.metric * dz - p.c;
      const double scale = p.c.norm();
      if (normals.cols() == 0) {
        EXPECT_LT(gradient.norm(), 1e-9 * scale) << "n_z " << n_z << " trial " << trial;
      } else {
        ++with_active;
        max_active = std::max(max_active, static_cast<int>(normals.cols()));
        const Eigen::VectorXd lambda = normals.colPivHouseholderQr().solve(gradient);
        EXPECT_LT((normals * lambda - gradient).norm(), 1e-9 * scale) << "n_z " << n_z << " trial " << trial;
        EXPECT_GE(lambda.minCoeff(), -1e-9 * scale) << "n_z " << n_z << " trial " << trial;
      }

      // warm start from the solution's own working set, at the same q: same minimiser
      RangeSet warm = cold;
      SynergyVector dz_warm(n);
      ASSERT_TRUE(range_constrained_step(m, p.q, metric, p.c, warm, dz_warm).ok);
      EXPECT_LT((dz_warm - dz).norm(), 1e-9 * (1.0 + dz.norm())) << "n_z " << n_z << " trial " << trial;
    }
    EXPECT_GT(with_active, 50) << "n_z " << n_z << ": the test must exercise the ranges";
    std::printf("n_z=%d: 200 QPs, %d with bounds met at the solution (up to %d)\n", n_z, with_active, max_active);
  }
}

}  // namespace
}  // namespace graspsim::avatar
