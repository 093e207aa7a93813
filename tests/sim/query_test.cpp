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
  ModelBuilder cube_builder;
  BodySettings cube;
  cube.shape = BoxSettings{glm::dvec3(0.01)};
  cube.motion = MotionType::static_body;
  cube_builder.add_body(cube);
  const Model cube_model = cube_builder.build();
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

}  // namespace
}  // namespace graspsim::sim
