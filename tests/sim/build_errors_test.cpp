// Bad input gives a clear error at build time, never a crash or a NaN later.
#include <gtest/gtest.h>

#include <string>

#include "tests/sim/sim_scenes.hpp"

namespace graspsim::sim {
namespace {

// add_body throws std::invalid_argument whose message contains every fragment
void expect_error(const BodySettings& s, std::initializer_list<const char*> fragments) {
  ModelBuilder builder;
  try {
    builder.add_body(s);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    for (const char* f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
}

BodySettings named(const ShapeSettings& shape) {
  BodySettings s;
  s.shape = shape;
  s.name = "cup";
  return s;
}

TEST(BuildErrors, MassAndDensityMustBePositive) {
  for (double bad : {0.0, -1.0, double(NAN), double(INFINITY)}) {
    BodySettings s = named(SphereSettings{0.1});
    s.mass_kg = bad;
    expect_error(s, {"'cup'", "mass_kg"});
    s.mass_kg.reset();
    s.density_kg_per_m3 = bad;
    expect_error(s, {"'cup'", "density_kg_per_m3"});
  }
}

TEST(BuildErrors, ShapeSizesMustBePositive) {
  expect_error(named(SphereSettings{0.0}), {"sphere radius_m"});
  expect_error(named(BoxSettings{glm::dvec3(0.1, -0.1, 0.1)}), {"box half_extents_m"});
  expect_error(named(CapsuleSettings{0.1, NAN}), {"capsule half_height_m"});
}

TEST(BuildErrors, NaNPoseAndVelocity) {
  BodySettings s = named(BoxSettings{});
  s.pose.position_m.y = NAN;
  expect_error(s, {"'cup'", "position_m"});
  s = named(BoxSettings{});
  s.pose.orientation = glm::dquat(NAN, 0.0, 0.0, 0.0);
  expect_error(s, {"orientation"});
  s = named(BoxSettings{});
  s.pose.orientation = glm::dquat(0.0, 0.0, 0.0, 0.0);
  expect_error(s, {"orientation"});
  s = named(BoxSettings{});
  s.angular_velocity_rad_per_s.z = INFINITY;
  expect_error(s, {"velocity"});
}

TEST(BuildErrors, DegenerateHulls) {
  expect_error(named(ConvexHullSettings{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}), {"'cup'", "at least 4 points"});
  // coplanar, collinear, coincident
  expect_error(named(ConvexHullSettings{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.2, 0}}}), {"coplanar"});
  expect_error(named(ConvexHullSettings{{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}}), {"degenerate"});
  expect_error(named(ConvexHullSettings{{{1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}}}), {"degenerate"});
  expect_error(named(ConvexHullSettings{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, NAN}}}), {"point 3", "not finite"});
}

TEST(BuildErrors, MaterialAndStaticRules) {
  BodySettings s = named(SphereSettings{0.1});
  s.material.static_friction = -0.1;
  expect_error(s, {"static_friction"});
  s = named(SphereSettings{0.1});
  s.material.restitution = 1.5;
  expect_error(s, {"restitution"});
  s = named(HalfSpaceSettings{});
  expect_error(s, {"half-space must be static"});
}

TEST(BuildErrors, WorldSettings) {
  WorldSettings w;
  w.dt_s = 0.0;
  EXPECT_THROW(ModelBuilder{w}, std::invalid_argument);
  w = {};
  w.gravity_m_per_s2.x = NAN;
  EXPECT_THROW(ModelBuilder{w}, std::invalid_argument);
  w = {};
  w.velocity_iterations = 0;
  EXPECT_THROW(ModelBuilder{w}, std::invalid_argument);
}

TEST(BuildErrors, NonFiniteVelocityAtTickTimeStopsTheBodyInsteadOfSpreadingNaN) {
  ModelBuilder builder;
  builder.add_body(scenes::ground());
  BodySettings s = named(SphereSettings{0.1});
  s.pose.position_m.z = 0.1;
  const BodyId id = builder.add_body(s);
  const Model model = builder.build();
  State state = make_state(model);
  state.linear_velocity_m_per_s[id].x = NAN;  // e.g. a bad write from a layer above
  const StepReport report = step(model, state);
  EXPECT_EQ(report.non_finite_bodies_reset, 1u);
  step(model, state);
  EXPECT_TRUE(std::isfinite(state.position_m[id].x));
  EXPECT_TRUE(std::isfinite(state.linear_velocity_m_per_s[id].x));
}

}  // namespace
}  // namespace graspsim::sim
