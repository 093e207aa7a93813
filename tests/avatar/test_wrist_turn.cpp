// Wrist rotation (the seed paper's future work, avatar/wrist_turn.hpp): off is the paper's path bit
// for bit; the couplings' moment turns the wrist about (p - p_w) x F at the rate k_r |M|; the
// spring brings it back at the closed-form rate; the range holds; the state saves and restores.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "avatar/wrist_turn.hpp"
#include "sim/hash.hpp"
#include "tests/avatar/reference_controller.hpp"
#include "tests/avatar/test_support.hpp"
#include "tests/avatar/wrist_reference_drive.hpp"
#include "tests/support/alloc_counter.hpp"

namespace graspsim::avatar {
namespace {

std::uint64_t state_hash(const HandState& s) {
  std::vector<std::uint8_t> b;
  save_state(s, b);
  sim::Fnv1a h;
  h.bytes(b.data(), b.size());
  return h.value;
}

Vec3 world_rotation_vector(const HandModel& m, const HandState& s) {
  // the world turn since the start: R T R^-1, whose rotation vector is R log T
  return to_eigen(m.palm_orientation * to_glm(rotation_log(s.wrist_turn)));
}

// The state after 400 ticks of the reference drive, recorded from the controller before wrist
// rotation existed (commit e1a9ce7, a program linking that avatar library): 248 bytes with this
// FNV-1a hash; the Eigen tick kept in the tests (reference_controller.hpp) still gives those bits.
// The fixed-size tick differs from it by rounding only (test_fixed_size_controller.cpp), so its
// state after the drive has its own hash, recorded from it (commit "avatar: the controller's
// tick on fixed-size arrays"). Rotation off, with or without the rotation's other settings,
// gives those bits.
TEST(WristTurn, RotationOffIsThePaperPathBitForBit) {
  constexpr std::uint64_t kPaperHash = 0x110fb7e563decf28ull;
  constexpr std::uint64_t kFixedSizeHash = 0x48fd189102ba8deeull;
  HandModel eigen_tick = test::model(Side::left, 6);
  EXPECT_EQ(state_hash(reference_drive(eigen_tick, &reference::update)), kPaperHash);
  HandModel plain = test::model(Side::left, 6);
  const HandState a = reference_drive(plain);
  EXPECT_EQ(state_hash(a), kFixedSizeHash);
  EXPECT_NEAR(a.wrist_m.x, -0.044634677424789861, 1e-12);
  EXPECT_TRUE(is_identity(a.wrist_turn));
  std::vector<std::uint8_t> bytes;
  save_state(a, bytes);
  EXPECT_EQ(bytes.size(), 248u);
  HandModel off = test::model(Side::left, 6);
  off.gains.wrist_rotation_gain_rad_per_n_m = 0.0;
  off.gains.wrist_rotation_stiffness_n_m_per_rad = 0.3;
  off.gains.wrist_range.twist_max_rad = 0.1;
  EXPECT_EQ(state_hash(reference_drive(off)), kFixedSizeHash);
}

TEST(WristTurn, ExpAndLogAreInverse) {
  for (const Vec3& w : {Vec3(0.3, -1.2, 0.7), Vec3(1e-5, 2e-6, -3e-6), Vec3(0.0, 0.0, 3.0), Vec3(9e-5, 0.0, 0.0),
                       Vec3(1.1e-4, 0.0, 0.0)}) {
    const glm::dquat q = rotation_exp(w);
    EXPECT_NEAR(glm::length(q), 1.0, 1e-15);
    EXPECT_LT((rotation_log(q) - w).norm(), 1e-15 * std::max(1.0, w.norm())) << w.transpose();
    // against GLM's axis-angle form
    const glm::dquat g = glm::angleAxis(w.norm(), to_glm(w.normalized()));
    EXPECT_NEAR(std::abs(glm::dot(q, g)), 1.0, 1e-15);
  }
}

TEST(WristTurn, SwingTimesTwistIsTheTurn) {
  const glm::dquat twist = glm::angleAxis(0.7, glm::dvec3(0, 1, 0));
  const glm::dquat swing = glm::angleAxis(0.4, glm::normalize(glm::dvec3(0.6, 0, -0.8)));
  const SwingTwist st = swing_twist(swing * twist);
  EXPECT_NEAR(st.twist_rad, 0.7, 1e-14);
  EXPECT_LT((st.swing - 0.4 * Vec3(0.6, 0, -0.8)).norm(), 1e-14);
}

// One finger's spring at a lever arm: after the first tick the wrist has turned about
// (p - p_w) x F by k_r |M| (world frame; F = k_vc (x - p) under the stretch cap).
TEST(WristTurn, TheMomentTurnsTheWristAboutLeverCrossForce) {
  for (Side side : {Side::right, Side::left}) {
    HandModel m = test::model(side, 3);
    m.palm_orientation = glm::angleAxis(0.8, glm::normalize(glm::dvec3(0.2, -0.4, 0.9)));
    m.gains.wrist_rotation_gain_rad_per_n_m = 0.2;
    m.gains.wrist_rotation_stiffness_n_m_per_rad = 0.05;  // no pull at the start orientation
    HandState s = mean_state(m, glm::dvec3(0.05, -0.02, 0.1));
    const glm::dvec3 p = world_tracked_point(m, s, Finger::index);
    const glm::dvec3 pw = wrist_pose(m, s).position_m;
    FingerTargets t;
    t.active[finger_index(Finger::index)] = true;
    t.position_m[finger_index(Finger::index)] = p + glm::dvec3(0.004, 0.007, -0.003);
    const Vec3 f = m.gains.spring_n_per_m * to_eigen(t.position_m[finger_index(Finger::index)] - p);
    const Vec3 moment = to_eigen(p - pw).cross(f);
    ASSERT_EQ(update(m, t, s).status, UpdateStatus::ok);
    const Vec3 turned = world_rotation_vector(m, s);
    EXPECT_NEAR(turned.norm(), 0.2 * moment.norm(), 1e-12) << side_name(side);
    EXPECT_LT((turned.normalized() - moment.normalized()).norm(), 1e-12) << side_name(side);
    EXPECT_GT(turned.norm(), 1e-4);  // the test turns the wrist visibly
  }
}

// The spring alone (no coupling force: k_vc = 0) brings the turn back along its own axis:
// log T_k = (1 - k_r k_r0)^k log T_0.
TEST(WristTurn, TheStiffnessReturnsTheWristToItsStart) {
  HandModel m = test::model(Side::right, 2);
  m.gains.spring_n_per_m = 0.0;
  m.gains.wrist_rotation_gain_rad_per_n_m = 0.5;
  m.gains.wrist_rotation_stiffness_n_m_per_rad = 0.02;
  HandState s = mean_state(m);
  const Vec3 start(0.2, 0.5, -0.1);
  s.wrist_turn = rotation_exp(start);
  const FingerTargets t = FingerTargets::pinch(glm::dvec3(0.0, 0.1, 0.0), glm::dvec3(0.02, 0.1, 0.0));
  for (int k = 1; k <= 300; ++k) {
    ASSERT_EQ(update(m, t, s).status, UpdateStatus::ok);
    const Vec3 expected = std::pow(1.0 - 0.5 * 0.02, k) * start;
    ASSERT_LT((rotation_log(s.wrist_turn) - expected).norm(), 1e-13) << "tick " << k;
  }
  EXPECT_LT(rotation_log(s.wrist_turn).norm(), 0.05 * start.norm());
}

// Targets that keep pulling the hand round its long axis and sideways: the turn reaches the
// range's edge and stays on it (to round-off), never past.
TEST(WristTurn, TheRangeHolds) {
  for (Side side : {Side::right, Side::left}) {
    HandModel m = test::model(side, 3);
    m.gains.wrist_rotation_gain_rad_per_n_m = 0.5;
    HandState s = mean_state(m);
    const glm::dvec3 thumb = world_tracked_point(m, s, Finger::thumb), index = world_tracked_point(m, s, Finger::index);
    const glm::dvec3 mid = 0.5 * (thumb + index);
    const glm::dvec3 across = glm::normalize(glm::cross(index - thumb, glm::dvec3(1.0, 0.0, 0.0)));
    double worst = 0.0, twist_max = 0.0, swing_max = 0.0;
    for (int k = 0; k < 3000; ++k) {
      // the targets orbit their midpoint about an axis across the line between them, 3 turns
      const glm::dquat orbit = glm::angleAxis(6.0 * std::numbers::pi * k / 3000.0, across);
      const FingerTargets t = FingerTargets::pinch(mid + orbit * (thumb - mid), mid + orbit * (index - mid));
      ASSERT_EQ(update(m, t, s).status, UpdateStatus::ok);
      worst = std::max(worst, range_excess(m.gains.wrist_range, s.wrist_turn));
      const SwingTwist st = swing_twist(s.wrist_turn);
      twist_max = std::max(twist_max, std::abs(st.twist_rad));
      swing_max = std::max(swing_max, std::hypot(st.swing.x() / m.gains.wrist_range.flexion_rad,
                                                 st.swing.z() / m.gains.wrist_range.deviation_rad));
    }
    EXPECT_LE(worst, 1e-12) << side_name(side);
    // the limits were met, not only respected from afar
    EXPECT_GT(std::max(twist_max / m.gains.wrist_range.twist_max_rad, swing_max), 1.0 - 1e-9) << side_name(side);
  }
}

TEST(WristTurn, ClampPutsATurnOnTheRangesEdge) {
  const WristRange r;
  const glm::dquat far = glm::angleAxis(0.9, glm::normalize(glm::dvec3(1, 0, 1))) * glm::angleAxis(2.0, glm::dvec3(0, 1, 0));
  const glm::dquat held = clamp_to_range(r, far);
  const SwingTwist st = swing_twist(held);
  EXPECT_NEAR(st.twist_rad, r.twist_max_rad, 1e-15);
  EXPECT_NEAR(std::hypot(st.swing.x() / r.flexion_rad, st.swing.z() / r.deviation_rad), 1.0, 1e-15);
  EXPECT_LE(range_excess(r, held), 1e-15);
  // inside the range: the same bits
  const glm::dquat inside = glm::angleAxis(0.3, glm::dvec3(0, 1, 0));
  EXPECT_EQ(clamp_to_range(r, inside), inside);
}

// A wrist turned by T tracks as a palm whose start orientation is R T: world_fingertip,
// world_tracked_point, wrist_pose and update agree with the turned palm to rounding.
TEST(WristTurn, ATurnedWristIsAPalmTurnedByIt) {
  HandModel a = test::model(Side::left, 3);
  a.palm_orientation = glm::angleAxis(0.6, glm::normalize(glm::dvec3(1, 2, 3)));
  a.gains.wrist_gain_m_per_n = 2e-4;
  HandModel b = a;
  const glm::dquat turn = glm::angleAxis(0.5, glm::normalize(glm::dvec3(-0.3, 1, 0.4)));
  b.palm_orientation = a.palm_orientation * turn;
  HandState sa = mean_state(a, glm::dvec3(0.01, 0.02, 0.03));
  sa.wrist_turn = turn;
  HandState sb = mean_state(b, glm::dvec3(0.01, 0.02, 0.03));
  const glm::dvec3 pull(0.006, -0.004, 0.01);
  const FingerTargets t = FingerTargets::pinch(world_fingertip(a, sa, Finger::thumb) + pull,
                                               world_fingertip(a, sa, Finger::index) - pull);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    ASSERT_EQ(update(a, t, sa).status, UpdateStatus::ok);
    ASSERT_EQ(update(b, t, sb).status, UpdateStatus::ok);
    for (Finger f : kAllFingers) {
      worst = std::max(worst, glm::length(world_fingertip(a, sa, f) - world_fingertip(b, sb, f)));
      worst = std::max(worst, glm::length(world_tracked_point(a, sa, f) - world_tracked_point(b, sb, f)));
    }
    worst = std::max(worst, glm::length(wrist_pose(a, sa).position_m - wrist_pose(b, sb).position_m));
  }
  EXPECT_LT(worst, 1e-14);
  EXPECT_NEAR(std::abs(glm::dot(wrist_pose(a, sa).orientation, wrist_pose(b, sb).orientation)), 1.0, 1e-15);
}

TEST(WristTurn, ATickAllocatesNothing) {
  HandModel m = test::model(Side::right, 6);
  m.gains.wrist_rotation_gain_rad_per_n_m = 0.3;
  m.gains.wrist_rotation_stiffness_n_m_per_rad = 0.01;
  HandState s = mean_state(m);
  const glm::dvec3 thumb = world_tracked_point(m, s, Finger::thumb), index = world_tracked_point(m, s, Finger::index);
  const glm::dquat orbit = glm::angleAxis(0.4, glm::dvec3(0, 1, 0));
  const FingerTargets t = FingerTargets::pinch(orbit * thumb, orbit * index);
  update(m, t, s);  // warm
  const graspsim::test::AllocationScope scope;
  for (int k = 0; k < 200; ++k) update(m, t, s);
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_FALSE(is_identity(s.wrist_turn));
}

TEST(WristTurn, ATurnedStateSavesAndRestores) {
  const HandModel m = test::model(Side::left, 4);
  HandState s = mean_state(m, glm::dvec3(0.1, 0.2, 0.3));
  s.wrist_turn = rotation_exp(Vec3(0.1, -0.2, 0.3));
  std::vector<std::uint8_t> bytes;
  save_state(s, bytes);
  HandState back = mean_state(m);
  restore_state(m, bytes, back);
  EXPECT_EQ(back.wrist_turn, s.wrist_turn);
  EXPECT_EQ(back.wrist_m, s.wrist_m);
  std::vector<std::uint8_t> again;
  save_state(back, again);
  EXPECT_EQ(again, bytes);
  // the turned state is the unturned one's bytes plus T
  HandState unturned = s;
  unturned.wrist_turn = glm::dquat(1, 0, 0, 0);
  std::vector<std::uint8_t> plain;
  save_state(unturned, plain);
  EXPECT_EQ(bytes.size(), plain.size() + 4 * sizeof(double));
  EXPECT_NE(state_hash(s), state_hash(unturned));
  // a saved turn that is not a unit quaternion is refused, the target left as it was
  std::vector<std::uint8_t> bad = bytes;
  const double two = 2.0;
  std::memcpy(bad.data() + bad.size() - 4 * sizeof(double), &two, sizeof two);
  HandState kept = mean_state(m);
  EXPECT_THROW(restore_state(m, bad, kept), std::invalid_argument);
  EXPECT_TRUE(is_identity(kept.wrist_turn));
  // a state whose turn is not unit is refused by the tick
  HandState broken = s;
  broken.wrist_turn = glm::dquat(2, 0, 0, 0);
  EXPECT_EQ(update(m, FingerTargets::pinch(glm::dvec3(0.0), glm::dvec3(0.01, 0, 0)), broken).status, UpdateStatus::invalid_state);
}

}  // namespace
}  // namespace graspsim::avatar
