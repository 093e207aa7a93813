// The whole hand on a table: segments that the reference posture pushes into the table top stop
// on it (their contacts' gaps close to rounding of the linearisation), each force within the
// bound, equal and opposite on a dynamic object, nothing felt where nothing is touched.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <limits>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "avatar/kinematics.hpp"
#include "haptics/file_io.hpp"
#include "scenes/hand/whole_hand.hpp"
#include "sim/sim.hpp"

namespace graspsim::scenes {
namespace {

const avatar::SynergyData& santello() {
  static const avatar::SynergyData data = avatar::parse_synergy_csv(
      haptics::read_regular_file(std::string(GRASPSIM_DATA_DIR) + "/hand/santello_synergies.csv", avatar::kMaxSynergyCsvBytes, "test data"),
      "santello_synergies.csv");
  return data;
}

avatar::HandMesh load(const avatar::HandModel& model) {
  const std::string name = "hand/webxr-generic-hand/right.glb";
  return avatar::load_hand_mesh(haptics::read_regular_file(std::string(GRASPSIM_DATA_DIR) + "/" + name, avatar::kMaxHandMeshBytes, "test data"),
                                name, model);
}

// The lowest point of the hand's parts (their hull vertices, their capsules' ends less the
// radius) at posture q with the palm frame at the origin, unturned; and which segment has it.
double lowest_point(const WholeHandModel& m, const avatar::HandModel& hand, const avatar::JointVector& q, int& slot) {
  avatar::BoneTransforms bones;
  avatar::bone_transforms(hand.skeleton, q, bones);
  double low = std::numeric_limits<double>::infinity();
  for (const WholeHandModel::Part& p : m.parts) {
    const auto to_palm = [&](const glm::dvec3& x) {
      const glm::dvec3 in_bone = p.in_bone.position_m + p.in_bone.orientation * x;
      if (p.slot == avatar::kPalmSlot) return in_bone;
      const Eigen::Vector3d e = bones[static_cast<std::size_t>(p.slot)] * Eigen::Vector3d(in_bone.x, in_bone.y, in_bone.z);
      return glm::dvec3(e.x(), e.y(), e.z());
    };
    if (p.shape.kind == sim::ShapeKind::capsule) {
      for (const double s : {-1.0, 1.0}) {
        const double z = to_palm({0.0, 0.0, s * p.shape.half_height_m}).z - p.shape.radius_m;
        if (z < low) low = z, slot = p.slot;
      }
    } else {
      for (const glm::dvec3& v : m.shape_of(p).polytope->vertices_m) {
        const double z = to_palm(v).z;
        if (z < low) low = z, slot = p.slot;
      }
    }
  }
  return low;
}

// A world of one static table top (a half-space) at height z.
sim::Model table_at(double z) {
  sim::ModelBuilder builder;
  sim::BodySettings table;
  table.shape = sim::HalfSpaceSettings{};
  table.motion = sim::MotionType::static_body;
  table.pose.position_m = {0.0, 0.0, z};
  builder.add_body(table);
  return builder.build();
}

TEST(WholeHand, SegmentsPushedIntoTheTableStopOnIt) {
  const avatar::HandModel hand = avatar::build_hand_model(avatar::Side::right, 6, santello());
  const avatar::HandMesh mesh = load(hand);
  const WholeHandModel whole = compile_whole_hand(mesh, {}, avatar::SoftHandSettings{});
  const avatar::JointVector q_r = hand.mean_rad;
  int lowest_slot = -1;
  const double low = lowest_point(whole, hand, q_r, lowest_slot);
  std::printf("[ measured ] lowest segment %s at z = %.4f m\n", avatar::segment_name(lowest_slot).c_str(), low);
  // the table top 4 mm above the lowest point: that segment is 4 mm in at the reference
  const sim::Model world = table_at(low + 0.004);
  sim::State sim = sim::make_state(world);
  WholeHandState state(whole, world, q_r);
  for (int tick = 0; tick < 50; ++tick) touch_with_hand(whole, hand, world, sim, avatar::Pose{}, q_r, state);
  const avatar::JointVector q50 = state.q;
  touch_with_hand(whole, hand, world, sim, avatar::Pose{}, q_r, state);
  // settled, not alternating between the reference and the surface
  EXPECT_LT((state.q - q50).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT((state.q - q_r).cwiseAbs().maxCoeff(), 1e-3) << "the touching finger did not yield";
  ASSERT_GT(state.contact_count, 0);
  double deepest = 0.0, largest = 0.0;
  for (int i = 0; i < state.contact_count; ++i) {
    if (state.contacts[static_cast<std::size_t>(i)].slot == avatar::kPalmSlot) continue;
    deepest = std::min(deepest, state.contacts[static_cast<std::size_t>(i)].separation_m);
    largest = std::max(largest, state.result.force_n[static_cast<std::size_t>(i)]);
  }
  int slot = -1;
  const double now_low = lowest_point(whole, hand, state.q, slot);
  std::printf("[ measured ] after 51 ticks: %d contacts, deepest %.3g m, largest force %.3g N, lowest point %.7f (table %.7f)\n",
              state.contact_count, deepest, largest, now_low, low + 0.004);
  EXPECT_GT(deepest, -1e-6);
  EXPECT_GT(largest, 0.0);
  EXPECT_LE(largest, whole.soft.max_force_n);
  EXPECT_NEAR(now_low, low + 0.004, 1e-6);
}


// Nothing within reach: the posture is the reference, bit for bit, and no force is applied.
TEST(WholeHand, TouchingNothingLeavesTheReference) {
  const avatar::HandModel hand = avatar::build_hand_model(avatar::Side::right, 6, santello());
  const WholeHandModel whole = compile_whole_hand(load(hand), {}, avatar::SoftHandSettings{});
  sim::ModelBuilder builder;
  sim::BodySettings ball;
  ball.shape = sim::SphereSettings{0.02};
  ball.pose.position_m = {1.0, 0.0, 0.0};
  builder.add_body(ball);
  const sim::Model world = builder.build();
  sim::State sim = sim::make_state(world);
  const sim::State before = sim;
  avatar::JointVector q_r = hand.mean_rad;
  q_r[5] += 0.1;
  WholeHandState state(whole, world, hand.mean_rad);
  touch_with_hand(whole, hand, world, sim, avatar::Pose{}, q_r, state);
  EXPECT_EQ(state.contact_count, 0);
  EXPECT_EQ(state.q, q_r);
  EXPECT_EQ(sim::hash_state(sim), sim::hash_state(before));
}

// A 100 g ball the middle finger's reference closes into: the forces on it are the hand's,
// reversed, at the contact points, with their friction (its momentum after one step is dt times
// their sum), each within the bound and its friction within the cone.
TEST(WholeHand, AnObjectIsPushedByTheReactionsOfTheSegments) {
  const avatar::HandModel hand = avatar::build_hand_model(avatar::Side::right, 6, santello());
  const WholeHandModel whole = compile_whole_hand(load(hand), {}, avatar::SoftHandSettings{});
  avatar::BoneTransforms bones;
  avatar::bone_transforms(hand.skeleton, hand.mean_rad, bones);
  const int slot = avatar::bone_slot(avatar::Finger::middle, avatar::Bone::mp);
  const Eigen::Vector3d mid = bones[static_cast<std::size_t>(slot)] * Eigen::Vector3d(0.012, 0.0, 0.0);
  sim::WorldSettings no_gravity;
  no_gravity.gravity_m_per_s2 = glm::dvec3(0.0);
  sim::ModelBuilder builder(no_gravity);
  sim::BodySettings ball;
  ball.shape = sim::SphereSettings{0.015};
  ball.mass_kg = 0.1;
  ball.pose.position_m = {mid.x(), mid.y(), mid.z()};  // its centre on the phalanx: deep in
  builder.add_body(ball);
  const sim::Model world = builder.build();
  sim::State sim = sim::make_state(world);
  WholeHandState state(whole, world, hand.mean_rad);
  touch_with_hand(whole, hand, world, sim, avatar::Pose{}, hand.mean_rad, state);
  ASSERT_GT(state.contact_count, 0);
  glm::dvec3 pushed(0.0);
  for (int i = 0; i < state.contact_count; ++i) {
    const double f = state.result.force_n[static_cast<std::size_t>(i)];
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, whole.soft.max_force_n);
    const glm::dvec3 t = state.friction_n[static_cast<std::size_t>(i)];
    EXPECT_LE(glm::length(t), whole.segment_friction * f * (1.0 + 1e-12));
    EXPECT_NEAR(glm::dot(t, state.contacts[static_cast<std::size_t>(i)].normal), 0.0, 1e-12);
    pushed += t - f * state.contacts[static_cast<std::size_t>(i)].normal;
  }
  ASSERT_GT(glm::length(pushed), 0.0);
  sim::step(world, sim);
  const glm::dvec3 momentum = 0.1 * sim.linear_velocity_m_per_s[0];
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(momentum[k], world.settings.dt_s * pushed[k], 1e-12);
}


// The hull parts of a segment share its world pose, made once (speed only): the contacts
// touch_with_hand records are, bit for bit and in order, those of each part posed on its own
// (wrist * bone * in_bone) and queried with a fresh scratch. The table top 3 mm above the
// lowest vertex of the hand's hull parts that are not the first of their segment (the palm
// frame 3 cm up, turned 0.2 rad about x), so that a part whose pose is shared touches it.
TEST(WholeHand, TheContactsAreThoseOfEachPartPosedOnItsOwn) {
  const avatar::HandModel hand = avatar::build_hand_model(avatar::Side::right, 6, santello());
  const WholeHandModel whole = compile_whole_hand(load(hand), {}, avatar::SoftHandSettings{});
  const avatar::JointVector q = hand.mean_rad;
  const avatar::Pose wrist{{0.01, -0.02, 0.03}, glm::angleAxis(0.2, glm::dvec3(1.0, 0.0, 0.0))};
  avatar::BoneTransforms bones;
  avatar::bone_transforms(hand.skeleton, q, bones);
  std::vector<sim::Pose> poses;
  double low = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < whole.parts.size(); ++i) {
    const WholeHandModel::Part& p = whole.parts[i];
    sim::Pose in_palm = p.in_bone;
    if (p.slot < avatar::kPalmSlot) {
      const avatar::Transform& t = bones[static_cast<std::size_t>(p.slot)];
      const Eigen::Quaterniond r(t.linear());
      const Eigen::Vector3d o = t * Eigen::Vector3d(p.in_bone.position_m.x, p.in_bone.position_m.y, p.in_bone.position_m.z);
      in_palm = {{o.x(), o.y(), o.z()}, glm::dquat(r.w(), r.x(), r.y(), r.z()) * p.in_bone.orientation};
    }
    poses.push_back({wrist.position_m + wrist.orientation * in_palm.position_m, wrist.orientation * in_palm.orientation});
    if (p.hull < 1) continue;  // a segment's second hull part or later: the one that shares a pose
    for (const glm::dvec3& v : whole.shape_of(p).polytope->vertices_m)
      low = std::min(low, (poses.back().position_m + poses.back().orientation * v).z);
  }
  const sim::Model world = table_at(low + 0.003);
  sim::State sim = sim::make_state(world);
  WholeHandState state(whole, world, q);
  touch_with_hand(whole, hand, world, sim, wrist, q, state);
  ASSERT_EQ(state.contacts_left_out, 0u);
  int k = 0, hull_contacts = 0;
  std::array<sim::QueryContact, 32> found{};
  std::vector<const sim::ConvexPolytope*> hulls;  // a scratch is sized for the shapes it queries
  for (const WholeHandModel::Part& p : whole.parts)
    if (p.hull >= 0) hulls.push_back(whole.shape_of(p).polytope);
  for (std::size_t i = 0; i < whole.parts.size(); ++i) {
    sim::QueryScratch fresh(world, hulls);
    const std::size_t n = sim::query_contacts(world, sim, whole.shape_of(whole.parts[i]), poses[i], whole.margin_m, fresh, found);
    for (std::size_t j = 0; j < n; ++j, ++k) {
      ASSERT_LT(k, state.contact_count);
      const avatar::SegmentContact& c = state.contacts[static_cast<std::size_t>(k)];
      EXPECT_EQ(c.slot, whole.parts[i].slot);
      EXPECT_EQ(c.point_m, found[j].position_m);
      EXPECT_EQ(c.normal, found[j].normal);
      EXPECT_EQ(c.separation_m, found[j].separation_m);
      if (whole.parts[i].hull >= 1) ++hull_contacts;
    }
  }
  EXPECT_EQ(k, state.contact_count);
  EXPECT_GT(hull_contacts, 0);
}

}  // namespace
}  // namespace graspsim::scenes
