// Contacts of a shape outside the world (a hand segment) with its bodies: the exact gaps and
// normals of a capsule over the ground and beside a sphere, a polytope's face on a box, and
// nothing found beyond the margin; the world is left as it was.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include <glm/gtc/quaternion.hpp>

#include "sim/query.hpp"
#include "sim/sim.hpp"

namespace graspsim::sim {
namespace {

struct World {
  Model model;
  State state;
  BodyId ground = 0, ball = 0, box = 0;
};

World world() {
  ModelBuilder builder;
  BodySettings g;
  g.shape = HalfSpaceSettings{};
  g.motion = MotionType::static_body;
  World w;
  w.ground = builder.add_body(g);
  BodySettings ball;
  ball.shape = SphereSettings{0.02};
  ball.pose.position_m = {0.5, 0.0, 0.02};
  w.ball = builder.add_body(ball);
  BodySettings box;
  box.shape = BoxSettings{glm::dvec3(0.05)};
  box.pose.position_m = {-0.5, 0.0, 0.05};
  w.box = builder.add_body(box);
  w.model = builder.build();
  w.state = make_state(w.model);
  return w;
}

// A model of one 2 cm cube, whose polytope stands for a hand segment's hull part.
Model cube_hull_model() {
  ModelBuilder builder;
  BodySettings cube;
  cube.shape = BoxSettings{glm::dvec3(0.01)};
  cube.motion = MotionType::static_body;
  builder.add_body(cube);
  return builder.build();
}

// The cube hull as a bounded query shape (made in place: the shape points into the model).
struct CubeHull {
  Model model = cube_hull_model();
  const ConvexPolytope* hull = &model.body(0).polytope;
  QueryShape shape = bounded(QueryShape{ShapeKind::convex_hull, hull, 0.0, 0.0});
  static QueryShape bounded(QueryShape s) {
    bound_query_shape(s);
    return s;
  }
};

// A capsule of radius 1 cm, lying along x (its z axis turned onto x), its axis 8 mm over the
// ground: 2 mm into it at both ends, the normal straight up; the ball and the box are far.
TEST(QueryContacts, ACapsuleLyingOnTheGroundIsInByItsRadiusLessItsHeight) {
  World w = world();
  const QueryShape capsule{ShapeKind::capsule, nullptr, 0.01, 0.03};
  const Pose pose{{0.0, 0.0, 0.008}, glm::angleAxis(0.5 * 3.14159265358979323846, glm::dvec3(0, 1, 0))};
  QueryScratch scratch(w.model, {});
  std::array<QueryContact, 16> out{};
  const std::size_t n = query_contacts(w.model, w.state, capsule, pose, 0.001, scratch, out);
  ASSERT_EQ(n, 2u);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(out[i].body, w.ground);
    EXPECT_NEAR(out[i].separation_m, -0.002, 1e-12);
    EXPECT_NEAR(out[i].normal.z, 1.0, 1e-12);
    EXPECT_NEAR(std::abs(out[i].position_m.x), 0.03, 1e-9);  // under the two ends of the axis
  }
}

// Upright beside the ball (axis 35 mm from its centre, both radii 2 cm and 1 cm): 5 mm apart,
// found within a 1 cm margin with the normal from the ball to the capsule; not within 4 mm.
TEST(QueryContacts, ACapsuleBesideASphereIsApartByTheCentresLessTheRadii) {
  World w = world();
  const QueryShape capsule{ShapeKind::capsule, nullptr, 0.01, 0.03};
  const Pose pose{{0.535, 0.0, 0.06}, glm::dquat(1, 0, 0, 0)};  // axis z from 3 to 9 cm; ball centre at 2 cm
  QueryScratch scratch(w.model, {});
  std::array<QueryContact, 16> out{};
  // the capsule's lowest point is 3 cm up, level with the ball's centre plus 1 cm: its closest
  // point on the axis is its end (0.535, 0, 0.03), 0.035 across and 0.01 up from the centre
  const double centres = std::hypot(0.035, 0.01);
  std::size_t n = query_contacts(w.model, w.state, capsule, pose, 0.01, scratch, out);
  ASSERT_EQ(n, 1u);
  EXPECT_EQ(out[0].body, w.ball);
  EXPECT_NEAR(out[0].separation_m, centres - 0.03, 1e-12);
  EXPECT_NEAR(out[0].normal.x, 0.035 / centres, 1e-12);
  EXPECT_NEAR(out[0].normal.z, 0.01 / centres, 1e-12);
  n = query_contacts(w.model, w.state, capsule, pose, 0.004, scratch, out);
  EXPECT_EQ(n, 0u);
}

// A 2 cm cube's hull (as a hand segment's hull part) sunk 3 mm into the 10 cm box's top: four
// corner contacts 3 mm deep, the normal up out of the box; the state is unchanged.
TEST(QueryContacts, AHullSunkIntoABoxTouchesWithItsFace) {
  World w = world();
  const Model cube_model = cube_hull_model();
  const ConvexPolytope* hull = &cube_model.body(0).polytope;
  const QueryShape shape{ShapeKind::convex_hull, hull, 0.0, 0.0};
  const Pose pose{{-0.5, 0.0, 0.1 + 0.01 - 0.003}, glm::dquat(1, 0, 0, 0)};
  QueryScratch scratch(w.model, std::span<const ConvexPolytope* const>(&hull, 1));
  std::array<QueryContact, 16> out{};
  const State before = w.state;
  const std::size_t n = query_contacts(w.model, w.state, shape, pose, 0.001, scratch, out);
  ASSERT_EQ(n, 4u);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(out[i].body, w.box);
    EXPECT_NEAR(out[i].separation_m, -0.003, 1e-12);
    EXPECT_NEAR(out[i].normal.z, 1.0, 1e-12);
  }
  EXPECT_EQ(hash_state(w.state), hash_state(before));
}

// The ground is tested only where the shape's bounding ball dips within the margin of it: an
// upright capsule (radius 1 cm, core 6 cm, ball radius 4 cm about its centre) 0.9 mm over the
// ground is found; 1.1 mm over, or 10 cm, it costs no pair test. A cube hull turned 45 degrees
// about x (lowest edge 1.414 cm below its centre, ball radius 1.732 cm) is tested while its ball
// is within reach, though its edge is not, and found 0.4 mm over.
TEST(QueryContacts, TheGroundIsTestedOnlyWhereTheShapesBallReachesIt) {
  World w = world();
  const QueryShape capsule{ShapeKind::capsule, nullptr, 0.01, 0.03};
  QueryScratch scratch(w.model, {});
  std::array<QueryContact, 16> out{};
  auto at = [&](const QueryShape& s, double z, const glm::dquat& turn) {
    return query_contacts(w.model, w.state, s, {{0.0, 0.0, z}, turn}, 0.001, scratch, out);
  };
  const glm::dquat upright(1, 0, 0, 0);
  ASSERT_EQ(at(capsule, 0.04 + 0.0009, upright), 1u);
  EXPECT_NEAR(out[0].separation_m, 0.0009, 1e-12);
  EXPECT_EQ(scratch.pair_tests(), 1u);
  EXPECT_EQ(at(capsule, 0.04 + 0.0011, upright), 0u);
  EXPECT_EQ(at(capsule, 0.14, upright), 0u);
  EXPECT_EQ(scratch.pair_tests(), 1u);

  const Model cube_model = cube_hull_model();
  const ConvexPolytope* hull = &cube_model.body(0).polytope;
  QueryShape shape{ShapeKind::convex_hull, hull, 0.0, 0.0};
  bound_query_shape(shape);
  ASSERT_NEAR(shape.bound_radius_m, std::sqrt(3.0) * 0.01, 1e-15);
  QueryScratch hull_scratch(w.model, std::span<const ConvexPolytope* const>(&hull, 1));
  const glm::dquat turn = glm::angleAxis(0.25 * 3.14159265358979323846, glm::dvec3(1, 0, 0));
  const double edge = std::sqrt(2.0) * 0.01;
  const auto query = [&](double z) { return query_contacts(w.model, w.state, shape, {{0.0, 0.0, z}, turn}, 0.001, hull_scratch, out); };
  ASSERT_EQ(query(edge + 0.0004), 2u);  // the lowest edge's two ends
  EXPECT_NEAR(out[0].separation_m, 0.0004, 1e-12);
  EXPECT_EQ(hull_scratch.pair_tests(), 1u);
  EXPECT_EQ(query(0.018), 0u);  // the ball's bottom 0.68 mm over the ground: tested, the edge 3.9 mm over
  EXPECT_EQ(hull_scratch.pair_tests(), 2u);
  EXPECT_EQ(query(0.0185), 0u);  // the ball 1.18 mm over: not tested
  EXPECT_EQ(hull_scratch.pair_tests(), 2u);
}

// The face that held a hull part apart from a body is kept and tested first: the cube hull
// 2 mm beside the 10 cm box (margin 1 mm) costs one pair test, then none while it stays apart
// or comes to 1.5 mm; at 0.5 mm and sunk 1 mm it is tested again and found as a fresh scratch
// finds it, bit for bit; a sphere (the ball) the same.
TEST(QueryContacts, AKeptSeparatingFaceSparesThePairTestAndChangesNothing) {
  World w = world();
  const CubeHull cube;
  const QueryShape& shape = cube.shape;
  const std::span<const ConvexPolytope* const> hulls(&cube.hull, 1);
  QueryScratch kept(w.model, hulls);
  std::array<QueryContact, 16> out{}, fresh_out{};
  const glm::dquat tilt = glm::angleAxis(0.1, glm::normalize(glm::dvec3(1, 2, 3)));
  // beside the box's +x face (x = -0.45), the hull's half width 1 cm (tilted: a little more)
  auto gap_pose = [&](double gap) { return Pose{{-0.45 + 0.01 + gap, 0.01, 0.06}, glm::dquat(1, 0, 0, 0)}; };
  auto same_as_fresh = [&](const Pose& pose) {
    QueryScratch fresh(w.model, hulls);
    const std::size_t n = query_contacts(w.model, w.state, shape, pose, 0.001, kept, out);
    const std::size_t n_fresh = query_contacts(w.model, w.state, shape, pose, 0.001, fresh, fresh_out);
    EXPECT_EQ(n, n_fresh);
    for (std::size_t i = 0; i < std::min(n, out.size()); ++i) {
      EXPECT_EQ(out[i].body, fresh_out[i].body);
      EXPECT_EQ(out[i].separation_m, fresh_out[i].separation_m);
      EXPECT_EQ(out[i].position_m, fresh_out[i].position_m);
      EXPECT_EQ(out[i].normal, fresh_out[i].normal);
    }
    return n;
  };
  EXPECT_EQ(same_as_fresh(gap_pose(0.002)), 0u);
  EXPECT_EQ(kept.pair_tests(), 1u);
  EXPECT_EQ(same_as_fresh(gap_pose(0.002)), 0u);
  EXPECT_EQ(same_as_fresh(gap_pose(0.0015)), 0u);
  EXPECT_EQ(kept.pair_tests(), 1u);
  EXPECT_EQ(same_as_fresh(gap_pose(0.0005)), 4u);
  EXPECT_NEAR(out[0].separation_m, 0.0005, 1e-12);
  EXPECT_EQ(kept.pair_tests(), 2u);
  EXPECT_GT(same_as_fresh({gap_pose(-0.001).position_m, tilt}), 0u);
  EXPECT_EQ(kept.pair_tests(), 3u);
  EXPECT_EQ(same_as_fresh(gap_pose(0.002)), 0u);
  EXPECT_EQ(same_as_fresh(gap_pose(0.003)), 0u);
  EXPECT_EQ(kept.pair_tests(), 4u);
  // the ball (centre (0.5, 0, 0.02), radius 2 cm) from above, 3 mm over it, then touching
  auto over_ball = [&](double gap) { return Pose{{0.5, 0.0, 0.04 + 0.01 + gap}, glm::dquat(1, 0, 0, 0)}; };
  const std::uint64_t before = kept.pair_tests();
  EXPECT_EQ(same_as_fresh(over_ball(0.003)), 0u);
  EXPECT_EQ(same_as_fresh(over_ball(0.0025)), 0u);
  EXPECT_EQ(kept.pair_tests(), before + 1);
  EXPECT_EQ(same_as_fresh(over_ball(0.0002)), 1u);
  EXPECT_EQ(out[0].body, w.ball);
  EXPECT_EQ(kept.pair_tests(), before + 2);
}


// Each body's world box is kept with the pose it was made at (speed only): a box that moves
// between two queries on one scratch is bounded afresh. The cube hull sunk 1 mm into the top of
// the 10 cm box is found on it (4 points); the box moved 12 cm aside, the hull, now beside it,
// no longer reaches its box and costs no pair test (a kept box would still say it reaches);
// moved up over the hull, the hull 1 mm into its bottom face is found as a fresh scratch finds it.
TEST(QueryContacts, ABodysKeptBoxFollowsTheBodysPose) {
  World w = world();
  const CubeHull cube;
  const QueryShape& shape = cube.shape;
  const std::span<const ConvexPolytope* const> hulls(&cube.hull, 1);
  QueryScratch kept(w.model, hulls);
  std::array<QueryContact, 16> out{}, fresh_out{};
  const Pose pose{{-0.5, 0.0, 0.1 + 0.01 - 0.001}, glm::dquat(1, 0, 0, 0)};
  ASSERT_EQ(query_contacts(w.model, w.state, shape, pose, 0.001, kept, out), 4u);
  EXPECT_EQ(out[0].body, w.box);
  const std::uint64_t tests = kept.pair_tests();
  w.state.position_m[w.box] = {-0.5 - 0.12, 0.0, 0.05};  // its +x face 6 cm short of the hull
  EXPECT_EQ(query_contacts(w.model, w.state, shape, pose, 0.001, kept, out), 0u);
  EXPECT_EQ(kept.pair_tests(), tests);
  w.state.position_m[w.box] = {-0.5, 0.0, 0.05 + 0.118};  // its bottom face 1 mm below the hull's top
  QueryScratch fresh(w.model, hulls);
  const std::size_t n = query_contacts(w.model, w.state, shape, pose, 0.001, kept, out);
  ASSERT_EQ(n, query_contacts(w.model, w.state, shape, pose, 0.001, fresh, fresh_out));
  ASSERT_EQ(n, 4u);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(out[i].body, w.box);
    EXPECT_NEAR(out[i].separation_m, -0.001, 1e-12);
    EXPECT_NEAR(out[i].normal.z, -1.0, 1e-12);
    EXPECT_EQ(out[i].position_m, fresh_out[i].position_m);
    EXPECT_EQ(out[i].separation_m, fresh_out[i].separation_m);
  }
}

}  // namespace
}  // namespace graspsim::sim
