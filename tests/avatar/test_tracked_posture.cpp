// Tracked hands and the avatar: joints of known postures give those postures back (through the
// CSV text too), the angles are those between the segments, and z is the least-squares fit.
#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <random>

#include "avatar/evaluation.hpp"
#include "avatar/tracked_posture.hpp"
#include "haptics/tracked_hand.hpp"
#include "tests/avatar/test_support.hpp"

namespace graspsim::avatar {
namespace {

using test::eigen;

Pose random_palm(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const glm::dvec3 axis = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
  return {{0.3 * u(rng), 1.0 + 0.3 * u(rng), 0.3 * u(rng)}, glm::angleAxis(3.0 * u(rng), axis)};
}

// The joints through the recording's CSV text with `digits` significant digits, and back.
TrackedJoints through_csv(const TrackedJoints& j, int digits) {
  haptics::TrackedHandRecording r;
  haptics::TrackedHandFrame f;
  for (std::size_t k = 0; k < f.joints.size(); ++k) f.joints[k] = {j.pose[k].position_m, j.pose[k].orientation, j.radius_m[k]};
  r.frames.push_back(f);
  const haptics::TrackedHandRecording back = haptics::parse_tracked_hand_csv(haptics::tracked_hand_csv(r, digits), "rec.csv");
  TrackedJoints out;
  for (std::size_t k = 0; k < out.pose.size(); ++k) {
    out.pose[k] = {back.frames[0].joints[k].position_m, back.frames[0].joints[k].orientation};
    out.radius_m[k] = back.frames[0].joints[k].radius_m;
  }
  return out;
}

TEST(TrackedPosture, JointIndicesFollowOpenXr) {
  EXPECT_EQ(tracked_joint(Finger::thumb, 0), haptics::tracked_hand_joint("thumb_metacarpal"));
  EXPECT_EQ(tracked_tip(Finger::thumb), haptics::tracked_hand_joint("thumb_tip"));
  EXPECT_EQ(tracked_joint(Finger::index, 1), haptics::tracked_hand_joint("index_proximal"));
  EXPECT_EQ(tracked_joint(Finger::ring, 2), haptics::tracked_hand_joint("ring_intermediate"));
  EXPECT_EQ(tracked_tip(Finger::pinky), haptics::tracked_hand_joint("little_tip"));
  EXPECT_EQ(kTrackedJointCount, haptics::kTrackedHandJoints);
}

// The generator's joints of known postures and palms give back q and the palm: exactly (to
// 1e-12 rad) in memory, to 1e-9 rad / cos(the steepest proximal segment's angle to the palm
// plane) through 12 significant digits of text, and the fingertips
// of the recovered posture lie within 1e-9 m of the tracked tips.
TEST(TrackedPosture, KnownPosturesComeBack) {
  std::mt19937_64 rng(2525);
  double worst_q = 0.0, worst_q_text = 0.0, worst_tip = 0.0, worst_palm = 0.0;
  for (Side side : {Side::right, Side::left}) {
    const HandModel m = test::model(side, 2);
    for (int i = 0; i < 50; ++i) {
      const JointVector q = test::random_posture(m, rng);
      const Pose palm = random_palm(rng);
      const TrackedJoints joints = tracked_joints_of_posture(m, palm, q);
      const TrackedPosture exact = posture_of_tracked_joints(m, joints);
      worst_q = std::max(worst_q, (exact.q_rad - q).cwiseAbs().maxCoeff());
      worst_palm = std::max(worst_palm, glm::length(exact.palm.position_m - palm.position_m));
      // the same rotation: q or -q
      worst_palm = std::max(worst_palm, 1.0 - std::abs(glm::dot(exact.palm.orientation, palm.orientation)));
      const TrackedPosture text = posture_of_tracked_joints(m, through_csv(joints, 12));
      // the abduction of a segment nearly normal to the palm plane is ill-conditioned (the
      // thumb's TM flexion range crosses -90 deg): its rounding error grows as 1 / cos
      worst_q_text = std::max(worst_q_text, (text.q_rad - q).cwiseAbs().maxCoeff() * text.min_flexion_cos);
      for (Finger f : kAllFingers)
        worst_tip = std::max(worst_tip, glm::length(fingertip_at(m, text.palm, text.q_rad, f) -
                                                    joints.pose[static_cast<std::size_t>(tracked_tip(f))].position_m));
    }
  }
  EXPECT_LT(worst_q, 1e-12);
  EXPECT_LT(worst_palm, 1e-14);
  EXPECT_LT(worst_q_text, 1e-9);
  std::printf("worst |q - q_true|: %.3g rad exact, %.3g rad x cos through text; tips %.3g m\n", worst_q, worst_q_text, worst_tip);
  EXPECT_LT(worst_tip, 1e-9);
}

// Closed form: the flexion of a joint is the unsigned angle between the segments on either side
// of it (all three long-finger flexions turn about one axis), and the abduction is the angle of
// the proximal segment's shadow on the palm plane from the metacarpal's direction.
TEST(TrackedPosture, AnglesAreThoseBetweenTheSegments) {
  const HandModel m = test::model(Side::right, 1);
  JointVector q = m.mean_rad;
  q.segment<4>(joint_index(Finger::index, 0)) << 0.15, 0.6, 0.45, 0.3;
  const TrackedJoints j = tracked_joints_of_posture(m, Pose{}, q);
  const auto p = [&](int k) { return eigen(j.pose[static_cast<std::size_t>(tracked_joint(Finger::index, k))].position_m); };
  const Eigen::Vector3d pp = (p(2) - p(1)).normalized(), mp = (p(3) - p(2)).normalized(), dp = (p(4) - p(3)).normalized();
  EXPECT_NEAR(std::acos(pp.dot(mp)), 0.45, 1e-12);
  EXPECT_NEAR(std::acos(mp.dot(dp)), 0.3, 1e-12);
  // the metacarpal runs from the carpus (the palm origin) to the MCP; the palm normal is z
  const Eigen::Vector3d mc = p(1).normalized();
  const Eigen::Vector3d shadow = Eigen::Vector3d(pp.x(), pp.y(), 0.0).normalized();
  EXPECT_NEAR(std::atan2(mc.cross(shadow).z(), mc.dot(shadow)), 0.15, 1e-12);
  EXPECT_NEAR(std::asin(-pp.z()), 0.6, 1e-12);  // flexion: the proximal segment's angle out of the palm plane
  EXPECT_NEAR(posture_of_tracked_joints(m, j).q_rad[joint_index(Finger::index, 1)], 0.6, 1e-12);
}

// The angles do not depend on where the tracking space puts the hand.
TEST(TrackedPosture, TurningTheWholeHandChangesNoAngle) {
  const HandModel m = test::model(Side::left, 3);
  std::mt19937_64 rng(7);
  const JointVector q = test::random_posture(m, rng);
  const TrackedJoints a = tracked_joints_of_posture(m, Pose{}, q);
  const Pose turn = random_palm(rng);
  TrackedJoints b = a;
  for (Pose& p : b.pose) p = {turn.position_m + turn.orientation * p.position_m, turn.orientation * p.orientation};
  EXPECT_LT((posture_of_tracked_joints(m, a).q_rad - posture_of_tracked_joints(m, b).q_rad).cwiseAbs().maxCoeff(), 1e-12);
}

// z = S^+ (q - q_m): exact on the synergy subspace, and off it the residual is orthogonal to
// every synergy (the normal equations of the least squares).
TEST(TrackedPosture, ProjectionIsTheLeastSquaresFit) {
  const HandModel m = test::model(Side::right, 5);
  SynergyVector z0(5);
  z0 << 0.4, -0.3, 0.2, 0.1, -0.05;
  EXPECT_LT((project_on_synergies(m, synergy_posture(m, z0)) - z0).cwiseAbs().maxCoeff(), 1e-12);
  std::mt19937_64 rng(11);
  const JointVector q = test::random_posture(m, rng);
  const SynergyVector z = project_on_synergies(m, q);
  const JointVector residual = q - synergy_posture(m, z);
  EXPECT_GT(residual.norm(), 0.1);  // a random posture is off the 5-synergy subspace
  EXPECT_LT((m.synergies.transpose() * residual).cwiseAbs().maxCoeff(), 1e-12);
}

// With all 15 synergies the projection of a posture of the subspace is exact, and the error
// table's measured row is zero for noise-free joints of the model's own hand.
TEST(TrackedPosture, EvaluationOfExactJointsHasNoMeasuredError) {
  const HandModel m15 = test::model(Side::right, 15);
  std::vector<TrackedJoints> frames;
  for (int i = 0; i < 3; ++i) {
    SynergyVector z = SynergyVector::Zero(15);
    z[0] = 0.3 * i;
    z[1] = -0.2 * i;
    frames.push_back(tracked_joints_of_posture(m15, Pose{{0.0, 0.0, 0.1 * i}, {1, 0, 0, 0}}, synergy_posture(m15, z)));
  }
  const TrackedEvaluation e = evaluate_tracked_hand(Side::right, test::santello(), frames, 1);
  ASSERT_EQ(e.rows.size(), 15u);
  for (std::size_t f = 0; f < kFingerCount; ++f) {
    EXPECT_LT(e.measured.max_m[f], 1e-12);
    EXPECT_LT(e.rows[1].projection.max_m[f], 1e-12);  // the postures lie in the first two synergies
    EXPECT_LT(e.rows[14].projection.max_m[f], 1e-12);
    EXPECT_GT(e.rows[0].projection.max_m[f], 1e-4);  // one synergy cannot hold them
  }
}

}  // namespace
}  // namespace graspsim::avatar
