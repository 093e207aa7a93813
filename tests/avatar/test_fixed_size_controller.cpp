// The controller's tick on fixed-size arrays (synergy_algebra.hpp) against the Eigen formulas it
// replaced (reference_controller.hpp, the tick of main 801ce2d kept in the tests): the same
// springs, metric, Cholesky, posture spring and active-set QP, so each tick from the same state
// gives the same step up to rounding (1e-12) and the same working set. Checked tick by tick along
// recorded drives that push the pinch out of reach (the ranges engage, the warm start carries
// over), with five fingers and n_z = 15, a left hand with its wrist translating and turning.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include <glm/geometric.hpp>

#include "tests/avatar/reference_controller.hpp"
#include "tests/avatar/test_support.hpp"

namespace graspsim::avatar {
namespace {

constexpr double kTol = 1e-12;

struct Drive {
  Side side;
  int n_z;
  bool five_fingers;
  bool wrist;  // eq. 5's translation and the turn on
};

// Targets on a circle of 1 cm about the mean tips, pushed 14 cm out of reach every other 300
// ticks, for the thumb and index (or all five fingers).
FingerTargets drive_targets(const HandModel& m, const HandState& start, const Drive& d, int tick) {
  const double phase = 2.0 * M_PI * static_cast<double>(tick % 700) / 700.0;
  const glm::dvec3 wobble(0.01 * std::cos(phase), 0.01 * std::sin(phase), 0.005 * std::sin(2.0 * phase));
  const glm::dvec3 away = (tick / 300) % 2 == 1 ? glm::dvec3(0.08, -0.08, 0.08) : glm::dvec3(0.0);
  FingerTargets t;
  for (Finger f : kAllFingers) {
    const auto i = static_cast<std::size_t>(finger_index(f));
    if (!d.five_fingers && f != Finger::thumb && f != Finger::index) continue;
    const double sign = f == Finger::thumb ? 1.0 : -1.0;
    t.active[i] = true;
    t.position_m[i] = world_tracked_point(m, start, f) + sign * (wobble + away);
  }
  return t;
}

double max_abs_diff(const SynergyVector& a, const SynergyVector& b) { return (a - b).lpNorm<Eigen::Infinity>(); }

TEST(FixedSizeController, EachTickMatchesTheEigenFormulasToRounding) {
  for (const Drive d : {Drive{Side::right, 6, false, false}, Drive{Side::left, 6, false, true},
                        Drive{Side::right, 15, true, false}, Drive{Side::right, 2, false, false},
                        Drive{Side::left, 15, true, true}}) {
    HandModel m = test::model(d.side, d.n_z);
    m.tracked_point_m[0] = tip_in_distal_frame(m.skeleton, Finger::thumb) + glm::dvec3(-0.004, -0.003, 0.001);
    if (d.wrist) {
      m.gains.wrist_gain_m_per_n = 1e-4;
      m.gains.wrist_rotation_gain_rad_per_n_m = 0.3;
      m.gains.wrist_rotation_stiffness_n_m_per_rad = 0.05;
      m.palm_orientation = glm::normalize(glm::dquat(0.9, 0.2, -0.1, 0.3));
    }
    HandState s = mean_state(m, glm::dvec3(0.01, -0.02, 0.2));
    const HandState start = s;
    int with_ranges = 0, most_ranges = 0;
    double worst_z = 0.0, worst_q = 0.0, worst_wrist = 0.0;
    for (int tick = 0; tick < 1800; ++tick) {
      const FingerTargets t = drive_targets(m, start, d, tick);
      HandState ref = s;
      const UpdateResult r_new = update(m, t, s);
      const UpdateResult r_ref = reference::update(m, t, ref);
      ASSERT_EQ(r_new.status, UpdateStatus::ok);
      ASSERT_EQ(r_ref.status, UpdateStatus::ok);
      ASSERT_EQ(r_new.ranges_met, r_ref.ranges_met) << "tick " << tick;
      ASSERT_EQ(s.active_ranges, ref.active_ranges) << "tick " << tick;
      worst_z = std::max(worst_z, max_abs_diff(s.z, ref.z));
      worst_q = std::max(worst_q, (s.q - ref.q).lpNorm<Eigen::Infinity>());
      worst_wrist = std::max({worst_wrist, glm::length(s.wrist_m - ref.wrist_m),
                              std::abs(s.wrist_turn.w - ref.wrist_turn.w), std::abs(s.wrist_turn.x - ref.wrist_turn.x),
                              std::abs(s.wrist_turn.y - ref.wrist_turn.y), std::abs(s.wrist_turn.z - ref.wrist_turn.z)});
      ASSERT_LT(worst_z, kTol) << "tick " << tick;
      ASSERT_LT(worst_q, kTol) << "tick " << tick;
      ASSERT_LT(worst_wrist, kTol) << "tick " << tick;
      if (r_new.ranges_met > 0) ++with_ranges;
      most_ranges = std::max(most_ranges, r_new.ranges_met);
    }
    // the drive must exercise the QP's working set, not only the free step
    EXPECT_GT(with_ranges, 300) << "n_z " << d.n_z;
    std::printf("n_z=%d %s%s%s: 1800 ticks, %d with ranges met (up to %d); largest difference z %.2g, q %.2g rad, wrist %.2g\n",
                d.n_z, d.side == Side::left ? "left" : "right", d.five_fingers ? ", five fingers" : "",
                d.wrist ? ", wrist on" : "", with_ranges, most_ranges, worst_z, worst_q, worst_wrist);
  }
}

// The QP alone on random problems (as test_range_qp.cpp draws them, up to a dozen bounds met at
// n_z = 15): the same minimiser and working set as the Eigen formulation, cold and warm.
TEST(FixedSizeController, TheRangeStepMatchesTheEigenFormulasToRounding) {
  for (int n_z : {1, 2, 6, 15}) {
    const HandModel m = test::model(Side::right, n_z);
    std::mt19937_64 rng(900 + static_cast<unsigned>(n_z));
    std::normal_distribution<double> normal(0.0, 1.0);
    int with_active = 0;
    for (int trial = 0; trial < 200; ++trial) {
      SynergySquare b(n_z, 6);
      for (int i = 0; i < n_z; ++i)
        for (int k = 0; k < 6; ++k) b(i, k) = 10.0 * normal(rng);
      SynergySquare metric = b * b.transpose();
      metric.diagonal().array() += 1.0;
      SynergyVector c(n_z), z(n_z);
      for (int i = 0; i < n_z; ++i) c[i] = 200.0 * normal(rng);
      for (int i = 0; i < n_z; ++i) z[i] = 0.3 * normal(rng);
      JointVector q = synergy_posture(m, z);
      for (int j = 0; j < kJointCount; ++j) q[j] = std::clamp(q[j], m.limits.lower_rad[j], m.limits.upper_rad[j]);

      SynergyMetric fixed;
      fixed.n = n_z;
      for (int i = 0; i < n_z; ++i)
        for (int k = 0; k < n_z; ++k) fixed.m[static_cast<std::size_t>(i * kSynergyStride + k)] = metric(i, k);
      ASSERT_TRUE(fixed.llt.factor(fixed.m, n_z));
      const Eigen::LLT<SynergySquare> llt(metric);
      for (const RangeSet start : {RangeSet{0}, ~RangeSet{0}}) {
        RangeSet w_new = start, w_ref = start;
        SynergyVector dz_new(n_z), dz_ref(n_z);
        const RangeStepResult r_new = range_constrained_step(m, q, fixed, c, w_new, dz_new);
        const RangeStepResult r_ref = reference::range_step(m, q, metric, llt, c, w_ref, dz_ref);
        ASSERT_TRUE(r_new.ok && r_ref.ok);
        EXPECT_EQ(w_new, w_ref) << "n_z " << n_z << " trial " << trial;
        EXPECT_EQ(r_new.iterations, r_ref.iterations) << "n_z " << n_z << " trial " << trial;
        EXPECT_LT(max_abs_diff(dz_new, dz_ref), kTol * (1.0 + dz_ref.norm())) << "n_z " << n_z << " trial " << trial;
        if (start == 0 && r_new.active > 0) ++with_active;
      }
    }
    EXPECT_GT(with_active, 50) << "n_z " << n_z;
  }
}

// The Cholesky factor's solve against Eigen's LLT on the metric's conditioning (up to ~1e4), and
// its refusal of a matrix that is not positive definite.
TEST(FixedSizeController, TheCholeskySolveIsEigensToRounding) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int n : {1, 3, 6, 15}) {
    SynergySquare b(n, n);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k) b(i, k) = 10.0 * normal(rng);
    SynergySquare a = b * b.transpose();
    a.diagonal().array() += 1.0;
    SynergySquareArray fixed;
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k) fixed[static_cast<std::size_t>(i * kSynergyStride + k)] = a(i, k);
    SynergyCholesky llt;
    ASSERT_TRUE(llt.factor(fixed, n));
    SynergyVector x(n);
    for (int i = 0; i < n; ++i) x[i] = normal(rng);
    const SynergyVector expected = a.llt().solve(x);
    llt.solve(x.data());
    EXPECT_LT(max_abs_diff(x, expected), 1e-12 * expected.lpNorm<Eigen::Infinity>()) << "n " << n;
    fixed[static_cast<std::size_t>((n - 1) * kSynergyStride + n - 1)] = -1.0;  // no longer positive definite
    EXPECT_FALSE(llt.factor(fixed, n)) << "n " << n;
  }
}

HandState without_kept_kinematics(HandState s) {
  for (auto& k : s.kinematics) k.valid = false;
  return s;
}

::testing::AssertionResult same_bits(const glm::dvec3& a, const glm::dvec3& b) {
  if (std::memcmp(&a[0], &b[0], 3 * sizeof(double)) == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "(" << a.x << ", " << a.y << ", " << a.z << ") against (" << b.x << ", " << b.y << ", "
                                       << b.z << ")";
}

// update() keeps the driven fingers' chains at the posture it leaves (HandState::kinematics), for
// world_tracked_point and the next tick: they are the chains computed afresh, bit for bit, and a
// posture or tracked point changed by anything else is computed afresh, not read stale.
TEST(FixedSizeController, KeptKinematicsAreTheChainsComputedAfresh) {
  for (const Side side : {Side::right, Side::left}) {
    HandModel m = test::model(side, 6);
    m.tracked_point_m[1] = tip_in_distal_frame(m.skeleton, Finger::index) + glm::dvec3(-0.003, -0.004, 0.0);
    HandState s = mean_state(m, glm::dvec3(0.0, 0.0, 0.1));
    const HandState start = s;
    const Drive d{side, 6, false, false};
    for (int tick = 0; tick < 700; ++tick) {
      const FingerTargets t = drive_targets(m, start, d, tick);
      HandState fresh = without_kept_kinematics(s);
      update(m, t, s);
      update(m, t, fresh);
      ASSERT_EQ(std::memcmp(s.z.data(), fresh.z.data(), sizeof(double) * 6), 0) << "tick " << tick;
      for (Finger f : {Finger::thumb, Finger::index}) {
        ASSERT_TRUE(s.kinematics[static_cast<std::size_t>(finger_index(f))].valid);
        ASSERT_TRUE(same_bits(world_tracked_point(m, s, f), world_tracked_point(m, without_kept_kinematics(s), f)))
            << finger_name(f) << " tick " << tick;
      }
    }
    // q changed from outside (as the soft hand's stages may): the kept chains no longer answer
    HandState moved = s;
    moved.q[joint_index(Finger::index, 1)] += 0.01;
    EXPECT_TRUE(same_bits(world_tracked_point(m, moved, Finger::index),
                          world_tracked_point(m, without_kept_kinematics(moved), Finger::index)));
    EXPECT_GT(glm::length(world_tracked_point(m, moved, Finger::index) - world_tracked_point(m, s, Finger::index)), 1e-4);
    // nor do they for another tracked point
    HandModel other = m;
    other.tracked_point_m[1] = tip_in_distal_frame(m.skeleton, Finger::index);
    EXPECT_TRUE(same_bits(world_tracked_point(other, s, Finger::index),
                          world_tracked_point(other, without_kept_kinematics(s), Finger::index)));
    EXPECT_GT(glm::length(world_tracked_point(other, s, Finger::index) - world_tracked_point(m, s, Finger::index)), 1e-3);
  }
}

}  // namespace
}  // namespace graspsim::avatar
