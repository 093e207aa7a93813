// Controller acceptance (issue 2): reachable targets tracked to 0.5 mm within 200 ticks without
// overshoot, unreachable targets kept finite and within the ranges, no wind-up, no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "tests/avatar/test_support.hpp"
#include "tests/support/alloc_counter.hpp"

namespace graspsim::avatar {
namespace {

constexpr double kTolM = 0.5e-3;

double max_error(const HandModel& m, const HandState& s, const FingerTargets& t) {
  double e = 0.0;
  for (Finger f : kAllFingers)
    if (t.active[static_cast<std::size_t>(finger_index(f))])
      e = std::max(e, glm::length(world_fingertip(m, s, f) - t.position_m[static_cast<std::size_t>(finger_index(f))]));
  return e;
}

double worst_range_violation(const HandModel& m, const JointVector& q) {
  double v = 0.0;
  for (int j = 0; j < kJointCount; ++j)
    v = std::max({v, m.limits.lower_rad[j] - q[j], q[j] - m.limits.upper_rad[j]});
  return v;
}

// The largest t with q_m + S (t d) inside every range: the distance along d from the mean to the
// boundary of the polytope P = {z : lo <= q_m + S z <= hi}.
double distance_to_boundary(const HandModel& m, const SynergyVector& d) {
  const JointVector rate = m.synergies * d;
  double t = INFINITY;
  for (int j = 0; j < kJointCount; ++j) {
    if (rate[j] > 0.0) t = std::min(t, (m.limits.upper_rad[j] - m.mean_rad[j]) / rate[j]);
    if (rate[j] < 0.0) t = std::min(t, (m.limits.lower_rad[j] - m.mean_rad[j]) / rate[j]);
  }
  return t;
}

// A reachable target: the tips of q_m + S z*, z* anywhere in P (ranges' edges included): a
// random direction from the mean, scaled to a random fraction of the distance to the boundary,
// uniform in [lowest_fraction, 1].
bool reachable_posture(const HandModel& m, std::mt19937_64& rng, JointVector& q, double lowest_fraction = 0.0) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> fraction(lowest_fraction, 1.0);
  SynergyVector d(m.synergy_count);
  for (int i = 0; i < m.synergy_count; ++i) d[i] = normal(rng);
  if (d.norm() == 0.0) return false;
  d.normalize();
  const SynergyVector z = fraction(rng) * distance_to_boundary(m, d) * d;
  q = synergy_posture(m, z);
  return worst_range_violation(m, q) <= 1e-12;
}

bool reachable_target(const HandModel& m, std::mt19937_64& rng, FingerTargets& out, double lowest_fraction = 0.0) {
  JointVector q;
  if (!reachable_posture(m, rng, q, lowest_fraction)) return false;
  out = FingerTargets::pinch(fingertip(m, Finger::thumb, q), fingertip(m, Finger::index, q));
  return true;
}

struct Track {
  int converged_tick = -1;  // first tick after which the error stays under 0.5 mm
  double overshoot_m = 0.0;  // furthest any tip went past its target along its approach
  double start_error_m = 0.0;
};

Track track(const HandModel& m, const FingerTargets& t, HandState& s, int ticks) {
  Track r;
  r.start_error_m = max_error(m, s, t);
  std::array<glm::dvec3, kFingerCount> approach{};
  for (Finger f : kAllFingers) {
    const auto i = static_cast<std::size_t>(finger_index(f));
    approach[i] = glm::normalize(t.position_m[i] - world_fingertip(m, s, f));
  }
  for (int k = 1; k <= ticks; ++k) {
    EXPECT_EQ(update(m, t, s).status, UpdateStatus::ok);
    for (Finger f : kAllFingers) {
      const auto i = static_cast<std::size_t>(finger_index(f));
      if (t.active[i]) r.overshoot_m = std::max(r.overshoot_m, glm::dot(world_fingertip(m, s, f) - t.position_m[i], approach[i]));
    }
    if (max_error(m, s, t) < kTolM) {
      if (r.converged_tick < 0) r.converged_tick = k;
    } else {
      r.converged_tick = -1;
    }
  }
  return r;
}

class AvatarReachable : public ::testing::TestWithParam<int> {};

TEST_P(AvatarReachable, TrackedUnderHalfMillimetreWithin200TicksWithoutOvershoot) {
  const int n_z = GetParam();
  for (Side side : {Side::right, Side::left}) {
    const HandModel m = test::model(side, n_z);
    std::mt19937_64 rng(1000 + static_cast<unsigned>(n_z));
    int tried = 0, worst_tick = 0;
    double worst_overshoot = 0.0, mean_start = 0.0;
    // half anywhere in P, half near its boundary (where the ranges and the tracking interact)
    constexpr int kTargets = 200;
    while (tried < kTargets) {
      FingerTargets t;
      if (!reachable_target(m, rng, t, tried % 2 == 0 ? 0.0 : 0.9)) continue;
      ++tried;
      HandState s = mean_state(m);
      const Track r = track(m, t, s, 300);
      ASSERT_GT(r.converged_tick, 0) << "n_z " << n_z << " target " << tried << " never converged";
      EXPECT_LE(r.converged_tick, 200) << "n_z " << n_z << " target " << tried;
      EXPECT_LE(r.overshoot_m, kTolM) << "n_z " << n_z << " target " << tried;
      worst_tick = std::max(worst_tick, r.converged_tick);
      worst_overshoot = std::max(worst_overshoot, r.overshoot_m);
      mean_start += r.start_error_m / kTargets;
    }
    std::printf("%s n_z=%d: %d targets, mean start error %.1f mm, worst converged tick %d, worst overshoot %.3f mm\n",
                std::string(side_name(side)).c_str(), n_z, kTargets, mean_start * 1e3, worst_tick, worst_overshoot * 1e3);
  }
}

INSTANTIATE_TEST_SUITE_P(Synergies, AvatarReachable, ::testing::Values(2, 3, 6));

TEST(AvatarController, UnreachableTargetsStayFiniteInRangeAndRecover) {
  for (int n_z : {2, 3, 6, 15}) {
    const HandModel m = test::model(Side::right, n_z);
    std::mt19937_64 rng(77);
    FingerTargets reach;
    while (!reachable_target(m, rng, reach)) {
    }
    HandState s = mean_state(m);
    FingerTargets far = reach;
    far.position_m[0] += glm::dvec3(0.3, -0.3, -0.3);   // ~0.52 m away
    far.position_m[1] += glm::dvec3(-0.3, 0.3, 0.3);
    double worst = 0.0;
    int ranges_met = 0;
    for (int k = 0; k < 1000; ++k) {
      const UpdateResult r = update(m, far, s);
      ASSERT_EQ(r.status, UpdateStatus::ok);
      ranges_met = std::max(ranges_met, r.ranges_met);
      ASSERT_TRUE(s.q.allFinite() && s.z.allFinite());
      worst = std::max(worst, worst_range_violation(m, s.q));
    }
    EXPECT_LE(worst, 0.0) << "n_z " << n_z;
    EXPECT_GT(ranges_met, 0) << "the far pull must have driven the hand into its ranges";
    // no wind-up: z still describes exactly the posture shown
    EXPECT_LT((synergy_posture(m, s.z) - s.q).cwiseAbs().maxCoeff(), 1e-12);
    const Track back = track(m, reach, s, 400);
    std::printf("n_z=%d unreachable: max range violation %.3g rad; back in reach: converged at tick %d\n", n_z, worst,
                back.converged_tick);
    EXPECT_GT(back.converged_tick, 0) << "n_z " << n_z << " final error " << max_error(m, s, reach);
    EXPECT_LE(back.converged_tick, 200) << "n_z " << n_z;
  }
}

TEST(AvatarController, AnySubsetOfFingersCanBeHaptic) {
  const HandModel m = test::model(Side::right, 6);
  std::mt19937_64 rng(5);
  JointVector q;
  while (!reachable_posture(m, rng, q)) {
  }
  FingerTargets t;
  for (Finger f : {Finger::index, Finger::middle}) {  // two fingers, no thumb
    t.active[static_cast<std::size_t>(finger_index(f))] = true;
    t.position_m[static_cast<std::size_t>(finger_index(f))] = fingertip(m, f, q);
  }
  HandState s = mean_state(m);
  const Track r = track(m, t, s, 300);
  EXPECT_GT(r.converged_tick, 0) << max_error(m, s, t) << " " << worst_range_violation(m, q);
  EXPECT_LE(r.converged_tick, 200);
  FingerTargets one;
  one.active[finger_index(Finger::ring)] = true;
  one.position_m[finger_index(Finger::ring)] = fingertip(m, Finger::ring, q);
  HandState s1 = mean_state(m);
  EXPECT_GT(track(m, one, s1, 300).converged_tick, 0);
}

// The session tracks the finger pad less the proxy radius instead of the tip: targets made from
// such points of reachable postures are tracked like the tips are.
TEST(AvatarController, TracksAnyPointOfTheDistalPhalanx) {
  for (Side side : {Side::right, Side::left}) {
    HandModel m = test::model(side, 3);
    for (Finger f : kAllFingers) {
      const glm::dvec3 tip = tip_in_distal_frame(m.skeleton, f);
      m.tracked_point_m[static_cast<std::size_t>(finger_index(f))] = glm::dvec3(0.6 * tip.x, 0.008, 0.001);
    }
    std::mt19937_64 rng(side == Side::right ? 41 : 42);
    int worst_tick = 0;
    for (int trial = 0; trial < 20; ++trial) {
      JointVector q;
      if (!reachable_posture(m, rng, q)) continue;
      const FingerTargets t = FingerTargets::pinch(tracked_point(m, Finger::thumb, q), tracked_point(m, Finger::index, q));
      HandState s = mean_state(m);
      for (int k = 1; k <= 300; ++k) {
        ASSERT_EQ(update(m, t, s).status, UpdateStatus::ok);
        const double e = std::max(glm::length(world_tracked_point(m, s, Finger::thumb) - t.position_m[0]),
                                  glm::length(world_tracked_point(m, s, Finger::index) - t.position_m[1]));
        if (e >= kTolM) worst_tick = std::max(worst_tick, k + 1);
      }
      // the tips themselves are elsewhere: the controller is not tracking them
      EXPECT_GT(glm::length(world_fingertip(m, s, Finger::index) - t.position_m[1]), 0.005);
    }
    EXPECT_LE(worst_tick, 200) << side_name(side);
  }
}

TEST(AvatarController, WristFollowsTheMeanSpringForce) {
  HandModel m = test::model(Side::right, 2);
  m.gains.wrist_gain_m_per_n = 2e-4;
  HandState s = mean_state(m, glm::dvec3(0.1, 0.2, 0.3));
  const glm::dvec3 offset(0.004, -0.002, 0.001);  // both targets displaced alike
  const FingerTargets t = FingerTargets::pinch(world_fingertip(m, s, Finger::thumb) + offset,
                                               world_fingertip(m, s, Finger::index) + offset);
  update(m, t, s);
  // eq. 5: P_w += k_w * mean(k_vc * stretch) = k_w k_vc offset
  EXPECT_LT(glm::length(s.wrist_m - (glm::dvec3(0.1, 0.2, 0.3) + 2e-4 * 50.0 * offset)), 1e-15);
  const Track r = track(m, t, s, 1000);
  EXPECT_GT(r.converged_tick, 0) << max_error(m, s, t);
  EXPECT_LE(r.overshoot_m, kTolM);
}

// The avatar owns its palm's orientation: a hand turned by R, given the targets and the start
// turned by R, tracks exactly the turned copy of the unturned hand's motion (its world points and
// wrist are R times the unturned ones, to rounding). Before, the caller turned the targets onto
// the palm's axes, and a turned model given world targets tracked them 6.3 cm off.
TEST(AvatarController, ATurnedPalmTracksTheTurnedTargets) {
  HandModel plain = test::model(Side::left, 3);
  plain.gains.wrist_gain_m_per_n = 2e-4;  // the wrist moves too, along R times its plain motion
  HandModel turned = plain;
  const glm::dquat r = glm::angleAxis(1.1, glm::normalize(glm::dvec3(0.3, -0.5, 0.8)));
  turned.palm_orientation = r;
  const glm::dvec3 wrist(0.02, -0.1, 0.15);
  HandState a = mean_state(plain, wrist), b = mean_state(turned, r * wrist);
  const glm::dvec3 pull(0.006, -0.004, 0.01);
  const FingerTargets ta = FingerTargets::pinch(world_fingertip(plain, a, Finger::thumb) + pull,
                                                world_fingertip(plain, a, Finger::index) - pull);
  FingerTargets tb = ta;
  for (glm::dvec3& p : tb.position_m) p = r * p;
  double worst_m = 0.0;
  for (int k = 0; k < 300; ++k) {
    ASSERT_EQ(update(plain, ta, a).status, UpdateStatus::ok);
    ASSERT_EQ(update(turned, tb, b).status, UpdateStatus::ok);
    for (Finger f : kAllFingers)
      worst_m = std::max(worst_m, glm::length(world_tracked_point(turned, b, f) - r * world_tracked_point(plain, a, f)));
    worst_m = std::max(worst_m, glm::length(wrist_pose(turned, b).position_m - r * wrist_pose(plain, a).position_m));
  }
  EXPECT_LT(worst_m, 1e-14);
  EXPECT_NEAR(max_error(turned, b, tb), max_error(plain, a, ta), 1e-14);
  EXPECT_EQ(wrist_pose(turned, b).orientation, r);
  // the wrist moved: the comparison covers eq. 5 as well
  EXPECT_GT(glm::length(wrist_pose(plain, a).position_m - wrist), 1e-4);
}

TEST(AvatarController, BadTargetsLeaveTheStateUntouched) {
  const HandModel m = test::model(Side::right, 3);
  HandState s = mean_state(m);
  const HandState before = s;
  FingerTargets t = FingerTargets::pinch(glm::dvec3(0, 0.1, -0.05), glm::dvec3(std::nan(""), 0.1, 0));
  EXPECT_EQ(update(m, t, s).status, UpdateStatus::invalid_target);
  t.position_m[1] = glm::dvec3(INFINITY, 0, 0);
  EXPECT_EQ(update(m, t, s).status, UpdateStatus::invalid_target);
  EXPECT_EQ(update(m, FingerTargets{}, s).status, UpdateStatus::no_active_finger);
  EXPECT_EQ(s.q, before.q);
  EXPECT_EQ(s.z, before.z);
  EXPECT_EQ(s.wrist_m, before.wrist_m);
}

TEST(AvatarController, UpdateAllocatesNothing) {
  for (int n_z : {1, 2, 15}) {
    const HandModel m = test::model(Side::left, n_z);
    HandState s = mean_state(m);
    FingerTargets t = FingerTargets::pinch(glm::dvec3(0.3, 0.3, -0.3), glm::dvec3(-0.3, 0.3, 0.3));  // far: ranges engage
    t.active[finger_index(Finger::pinky)] = true;
    t.position_m[finger_index(Finger::pinky)] = glm::dvec3(0.02, 0.1, -0.02);
    update(m, t, s);
    const graspsim::test::AllocationScope scope;
    for (int k = 0; k < 200; ++k) update(m, t, s);
    EXPECT_EQ(scope.count(), 0u) << "n_z " << n_z;
  }
}

TEST(AvatarController, IsDeterministic) {
  const HandModel m = test::model(Side::right, 6);
  const FingerTargets t = FingerTargets::pinch(glm::dvec3(-0.03, 0.07, -0.06), glm::dvec3(-0.04, 0.1, -0.05));
  HandState a = mean_state(m), b = mean_state(m);
  for (int k = 0; k < 300; ++k) {
    update(m, t, a);
    update(m, t, b);
  }
  EXPECT_EQ(a.z, b.z);
  EXPECT_EQ(a.q, b.q);
}

// Targets on a 1 Hz circle of 1 cm around the mean tips, pushed out of reach for a while so that
// the ranges engage and the warm start carries over.
FingerTargets moving_pinch(const HandModel& m, int tick) {
  const double phase = 2.0 * M_PI * static_cast<double>(tick % 1000) / 1000.0;
  const glm::dvec3 wobble(0.01 * std::cos(phase), 0.01 * std::sin(phase), 0.0);
  const glm::dvec3 away = (tick / 400) % 2 == 1 ? glm::dvec3(0.1, -0.1, 0.1) : glm::dvec3(0.0);
  return FingerTargets::pinch(fingertip(m, Finger::thumb, m.mean_rad) + wobble + away,
                              fingertip(m, Finger::index, m.mean_rad) - wobble - away);
}

TEST(AvatarController, CopiedAndRestoredStatesRunTheSameBitsFor1000Ticks) {
  HandModel m = test::model(Side::left, 6);
  m.gains.wrist_gain_m_per_n = 1e-4;
  HandState run = mean_state(m, glm::dvec3(0.1, 0.0, 0.2));
  int tick = 0;
  for (; tick < 500; ++tick) ASSERT_EQ(update(m, moving_pinch(m, tick), run).status, UpdateStatus::ok);
  ASSERT_NE(run.active_ranges, 0u) << "the ranges must be engaged at the copy";
  const HandState copy = run;
  std::vector<std::uint8_t> saved;
  save_state(run, saved);
  HandState restored = mean_state(m);
  restore_state(m, saved, restored);
  HandState copied = copy;
  HandState late = copy;  // one tick behind: must end elsewhere, or the comparison proves nothing
  for (int k = 0; k < 1000; ++k, ++tick) {
    update(m, moving_pinch(m, tick), run);
    update(m, moving_pinch(m, tick), copied);
    update(m, moving_pinch(m, tick), restored);
    if (k > 0) update(m, moving_pinch(m, tick), late);
  }
  std::vector<std::uint8_t> a, b, c, d;
  save_state(run, a);
  save_state(copied, b);
  save_state(restored, c);
  save_state(late, d);
  EXPECT_EQ(a.size(), 4u + 4u + 8u * (6u + 20u + 3u + 1u));
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
  EXPECT_NE(a, d);
}

TEST(AvatarController, RestoreRefusesBytesThatDoNotFit) {
  const HandModel m2 = test::model(Side::right, 2), m3 = test::model(Side::right, 3);
  std::vector<std::uint8_t> bytes;
  save_state(mean_state(m2), bytes);
  HandState s = mean_state(m3, glm::dvec3(1.0, 2.0, 3.0));
  const HandState before = s;
  auto message = [&](std::span<const std::uint8_t> b, const HandModel& m) {
    try {
      restore_state(m, b, s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(bytes, m3), "avatar::restore_state: the state was saved with 2 synergies but the model has 3");
  EXPECT_EQ(message(std::span(bytes).first(bytes.size() - 1), m2), "avatar::restore_state: the saved bytes are truncated");
  std::vector<std::uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_EQ(message(longer, m2), "avatar::restore_state: extra bytes after the saved state");
  std::vector<std::uint8_t> other = bytes;
  other[0] ^= 1u;
  EXPECT_EQ(message(other, m2), "avatar::restore_state: the bytes are not a saved hand state");
  EXPECT_EQ(s.z, before.z);
  EXPECT_EQ(s.wrist_m, before.wrist_m);
}

TEST(AvatarController, RefusalsLeaveTheStateAndSayWhyInWords) {
  const HandModel m = test::model(Side::right, 3);
  HandState s = mean_state(m);
  FingerTargets t = FingerTargets::pinch(glm::dvec3(0, 0.1, -0.05), glm::dvec3(0, 0.1, 0));
  t.position_m[finger_index(Finger::index)].y = std::nan("");
  ASSERT_EQ(update(m, t, s).status, UpdateStatus::invalid_target);
  EXPECT_NE(explain(UpdateStatus::invalid_target, m, t, s).find("the index target is not finite"), std::string::npos);
  EXPECT_EQ(to_string(UpdateStatus::invalid_target), "invalid target");
  EXPECT_EQ(to_string(UpdateStatus::ok), "ok");
  EXPECT_EQ(explain(UpdateStatus::ok, m, t, s), "");
  const FingerTargets good = FingerTargets::pinch(glm::dvec3(0, 0.1, -0.05), glm::dvec3(0, 0.1, 0));
  HandState other = mean_state(test::model(Side::right, 2));
  const HandState other_before = other;
  ASSERT_EQ(update(m, good, other).status, UpdateStatus::invalid_state);
  EXPECT_EQ(explain(UpdateStatus::invalid_state, m, good, other),
            "avatar::update: the state has 2 synergies but the model has 3: make the state with mean_state(model)");
  EXPECT_EQ(other.q, other_before.q);
  HandState broken = s;
  broken.q[7] = INFINITY;
  ASSERT_EQ(update(m, good, broken).status, UpdateStatus::invalid_state);
  EXPECT_NE(explain(UpdateStatus::invalid_state, m, good, broken).find("not finite"), std::string::npos);
  EXPECT_NE(explain(UpdateStatus::no_active_finger, m, FingerTargets{}, s).find("FingerTargets::active"),
            std::string::npos);
  HandModel singular = m;
  singular.gains.damping_m2_per_rad2 = 0.0;  // G / 0: M is not finite
  HandState before = s;
  ASSERT_EQ(update(singular, good, s).status, UpdateStatus::numerical_failure);
  EXPECT_EQ(s.z, before.z);
  EXPECT_NE(explain(UpdateStatus::numerical_failure, singular, good, s).find("damping_m2_per_rad2"), std::string::npos);
}

}  // namespace
}  // namespace graspsim::avatar
