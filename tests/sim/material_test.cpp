// Two bodies of different materials: friction coefficients combine by the geometric mean
// sqrt(c_a c_b) (mu_s, mu_d, rolling, torsional, each on its own) and restitution by the
// maximum. Every case is chosen so that the maximum, the minimum, the arithmetic mean or the
// product would give a measurably different answer.
#include <gtest/gtest.h>

#include <string>

#include "tests/sim/measured.hpp"
#include "tests/sim/sim_scenes.hpp"

namespace graspsim::sim {
namespace {

constexpr double g = 9.81;

// A box of material `box` on an incline of `angle` of material `plane`: downhill acceleration
// after it has slid 0.3 s, measured over the next 0.5 s.
double incline_acceleration(const Material& box_material, const Material& plane_material, double angle) {
  ModelBuilder builder;
  const glm::dquat tilt = glm::angleAxis(angle, glm::dvec3(1.0, 0.0, 0.0));
  BodySettings plane = scenes::ground(plane_material, tilt);
  builder.add_body(plane);
  BodySettings box;
  box.shape = BoxSettings{glm::dvec3(0.04, 0.05, 0.02)};
  box.material = box_material;
  box.pose.orientation = tilt;
  box.pose.position_m = tilt * glm::dvec3(0.0, 0.0, 0.02);
  const BodyId id = builder.add_body(box);
  const Model model = builder.build();
  const glm::dvec3 downhill = tilt * glm::dvec3(0.0, -1.0, 0.0);
  State state = make_state(model);
  scenes::run(model, state, 300);
  const double v0 = glm::dot(state.linear_velocity_m_per_s[id], downhill);
  scenes::run(model, state, 500);
  return (glm::dot(state.linear_velocity_m_per_s[id], downhill) - v0) / 0.5;
}

TEST(Material, SlidingFrictionIsTheGeometricMeanOfTheTwoBodies) {
  // mu 0.2 against 0.8: sqrt = 0.4; tan(angle) = 0.45 slides against 0.4, would stick with the
  // maximum (0.8) or the mean (0.5), and would slide faster with the minimum or the product
  const double angle = std::atan(0.45);
  const Material low{0.2, 0.2, 0.0}, high{0.8, 0.8, 0.0};
  const double expected = g * (std::sin(angle) - 0.4 * std::cos(angle));
  for (const bool box_is_low : {true, false}) {
    SCOPED_TRACE(box_is_low);
    const double a = box_is_low ? incline_acceleration(low, high, angle) : incline_acceleration(high, low, angle);
    print_measured(std::string("mu 0.2 on 0.8 (") + (box_is_low ? "box 0.2" : "box 0.8") +
                       "): a / g(sin - 0.4 cos) - 1",
                   a / expected - 1.0);
    EXPECT_NEAR(a, expected, 1e-6 * expected);
  }
}

TEST(Material, StaticAndDynamicFrictionCombineEachOnItsOwn) {
  // box mu_s 0.9, mu_d 0.1 on ground mu_s 0.4, mu_d 0.9: mu_s = 0.6, mu_d = 0.3. A push of
  // 0.55 m g holds; 0.65 m g breaks it loose and it slides with a = (F - 0.3 m g) / m
  const Material box_material{0.9, 0.1, 0.0}, ground_material{0.4, 0.9, 0.0};
  for (const double ratio : {0.55, 0.65}) {
    SCOPED_TRACE(ratio);
    ModelBuilder builder;
    builder.add_body(scenes::ground(ground_material));
    BodySettings box;
    box.shape = BoxSettings{glm::dvec3(0.05, 0.05, 0.02)};
    box.material = box_material;
    box.pose.position_m = glm::dvec3(0.0, 0.0, 0.02);
    const BodyId id = builder.add_body(box);
    const Model model = builder.build();
    State state = make_state(model);
    const double m = model.bodies[id].mass_kg, force = ratio * m * g;
    auto push = [&](int steps) {
      for (int i = 0; i < steps; ++i) {
        apply_force(model, state, id, glm::dvec3(force, 0.0, 0.0));
        step(model, state);
      }
    };
    push(100);
    const double x0 = state.position_m[id].x, v0 = state.linear_velocity_m_per_s[id].x;
    push(400);
    if (ratio < 0.6) {
      print_measured("push 0.55 m g against mu_s sqrt(0.9 * 0.4): drift m", state.position_m[id].x - x0);
      EXPECT_LT(std::abs(state.position_m[id].x - x0), 1e-9);
    } else {
      const double a = (state.linear_velocity_m_per_s[id].x - v0) / 0.4;
      const double expected = (force - 0.3 * m * g) / m;
      print_measured("push 0.65 m g against mu_d sqrt(0.1 * 0.9): a / ((F - 0.3 m g) / m) - 1", a / expected - 1.0);
      EXPECT_NEAR(a, expected, 1e-6 * expected);
    }
  }
}

TEST(Material, RestitutionIsTheMaximumOfTheTwoBodies) {
  // head on, no gravity, no friction: the separating speed is e times the closing speed,
  // e = max(0.8, 0.2) = 0.8 (the mean would give 0.5, the product 0.16)
  for (const bool first_bouncy : {true, false}) {
    SCOPED_TRACE(first_bouncy);
    WorldSettings world;
    world.gravity_m_per_s2 = glm::dvec3(0.0);
    ModelBuilder builder(world);
    BodySettings a, b;
    a.shape = SphereSettings{0.05};
    b.shape = SphereSettings{0.04};
    a.material = Material{0.0, 0.0, first_bouncy ? 0.8 : 0.2};
    b.material = Material{0.0, 0.0, first_bouncy ? 0.2 : 0.8};
    a.pose.position_m = glm::dvec3(-0.1, 0.0, 0.0);
    b.pose.position_m = glm::dvec3(0.1, 0.0, 0.0);
    a.linear_velocity_m_per_s = glm::dvec3(1.0, 0.0, 0.0);
    b.linear_velocity_m_per_s = glm::dvec3(-0.5, 0.0, 0.0);
    const BodyId ia = builder.add_body(a), ib = builder.add_body(b);
    const Model model = builder.build();
    State state = make_state(model);
    scenes::run(model, state, 300);
    const double separating = state.linear_velocity_m_per_s[ib].x - state.linear_velocity_m_per_s[ia].x;
    print_measured("restitution 0.8 against 0.2: separating / closing speed", separating / 1.5);
    EXPECT_NEAR(separating, 0.8 * 1.5, 1e-9);
  }
}

TEST(Material, RollingAndTorsionalResistanceCombineByTheGeometricMean) {
  const double r = 0.05;
  {
    // rolling: c = sqrt(1e-3 * 4e-3) = 2e-3; a = -(5/7) c g / r
    ModelBuilder builder;
    builder.add_body(scenes::ground(Material{1.0, 1.0, 0.0, 4e-3, 0.0}));
    BodySettings ball;
    ball.shape = SphereSettings{r};
    ball.material = Material{1.0, 1.0, 0.0, 1e-3, 0.0};
    ball.pose.position_m = glm::dvec3(0.0, 0.0, r);
    ball.linear_velocity_m_per_s = glm::dvec3(1.0, 0.0, 0.0);
    ball.angular_velocity_rad_per_s = glm::dvec3(0.0, 1.0 / r, 0.0);
    const BodyId id = builder.add_body(ball);
    const Model model = builder.build();
    State state = make_state(model);
    scenes::run(model, state, 10);
    const double v0 = state.linear_velocity_m_per_s[id].x;
    scenes::run(model, state, 300);
    const double a = (state.linear_velocity_m_per_s[id].x - v0) / 0.3;
    const double expected = -5.0 / 7.0 * 2e-3 * g / r;
    print_measured("rolling 1e-3 on 4e-3: a / (-(5/7) 2e-3 g / r) - 1", a / expected - 1.0);
    EXPECT_NEAR(a, expected, 1e-6 * std::abs(expected));
  }
  {
    // torsional, on a frictionless patch: c = sqrt(2e-3 * 8e-3) = 4e-3; alpha = -c m g / I_zz
    ModelBuilder builder;
    builder.add_body(scenes::ground(Material{0.0, 0.0, 0.0, 0.0, 8e-3}));
    BodySettings box;
    box.shape = BoxSettings{glm::dvec3(r)};
    box.material = Material{0.0, 0.0, 0.0, 0.0, 2e-3};
    box.pose.position_m = glm::dvec3(0.0, 0.0, r);
    box.angular_velocity_rad_per_s = glm::dvec3(0.0, 0.0, 5.0);
    const BodyId id = builder.add_body(box);
    const Model model = builder.build();
    State state = make_state(model);
    scenes::run(model, state, 10);
    const double w0 = state.angular_velocity_rad_per_s[id].z;
    scenes::run(model, state, 100);
    const double alpha = (state.angular_velocity_rad_per_s[id].z - w0) / 0.1;
    const Body& b = model.bodies[id];
    const double expected = -4e-3 * b.mass_kg * g / b.principal_inertia_kg_m2.z;
    print_measured("torsion 2e-3 on 8e-3: alpha / (-4e-3 m g / I) - 1", alpha / expected - 1.0);
    EXPECT_NEAR(alpha, expected, 1e-6 * std::abs(expected));
  }
}

}  // namespace
}  // namespace graspsim::sim
