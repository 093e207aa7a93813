// Bodies at rest: a box, a sphere, a capsule and a 200-point hull on the ground for 10 s, and
// a stack of 5 boxes. Closed form: no motion, normal force = m g.
#include <gtest/gtest.h>

#include <string>

#include "tests/sim/measured.hpp"
#include "tests/sim/sim_scenes.hpp"

namespace graspsim::sim {
namespace {

double rotation_angle(const glm::dquat& a, const glm::dquat& b) {
  const glm::dquat d = glm::conjugate(a) * b;
  return 2.0 * std::atan2(glm::length(glm::dvec3(d.x, d.y, d.z)), std::abs(d.w));
}

// 150 points on a sphere above z = -r/2 and 50 on the cut circle: a hull with a flat
// 50-gon base to rest on.
std::vector<glm::dvec3> truncated_sphere_points(double r) {
  std::vector<glm::dvec3> p;
  scenes::Random rng(3);
  while (p.size() < 150) {
    const double z = 2.0 * rng.next() - 1.0, a = 2.0 * std::numbers::pi * rng.next();
    if (z <= -0.45) continue;
    const double rho = std::sqrt(1.0 - z * z);
    p.emplace_back(r * rho * std::cos(a), r * rho * std::sin(a), r * z);
  }
  const double rho = r * std::sqrt(0.75);
  for (int i = 0; i < 50; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 50;
    p.emplace_back(rho * std::cos(a), rho * std::sin(a), -0.5 * r);
  }
  return p;
}

TEST(Resting, FourShapesStayPutWithNormalForceMg) {
  ModelBuilder builder;
  builder.add_body(scenes::ground());
  BodySettings box;
  box.shape = BoxSettings{glm::dvec3(0.05, 0.07, 0.04)};
  box.pose.position_m = glm::dvec3(0.0, 0.0, 0.04);
  box.name = "box";
  BodySettings sphere;
  sphere.shape = SphereSettings{0.05};
  sphere.pose.position_m = glm::dvec3(1.0, 0.0, 0.05);
  sphere.name = "sphere";
  BodySettings capsule;
  capsule.shape = CapsuleSettings{0.03, 0.08};
  capsule.pose.position_m = glm::dvec3(2.0, 0.0, 0.03);
  capsule.pose.orientation = glm::angleAxis(std::numbers::pi / 2, glm::dvec3(1.0, 0.0, 0.0));  // lying down
  capsule.name = "capsule";
  BodySettings hull;
  hull.shape = ConvexHullSettings{truncated_sphere_points(0.06)};
  hull.pose.position_m = glm::dvec3(3.0, 0.0, 0.03);  // the base plane z = -r/2 on the ground
  hull.name = "hull";
  for (BodySettings* s : {&box, &sphere, &capsule, &hull}) builder.add_body(*s);
  const Model model = builder.build();
  ASSERT_EQ(model.bodies[4].polytope.vertices_m.size(), 200u);
  State state = make_state(model);
  const State start = state;
  scenes::run(model, state, 10000);  // 10 s
  for (BodyId id = 1; id <= 4; ++id) {
    SCOPED_TRACE(model.bodies[id].name);
    const double mg = model.bodies[id].mass_kg * 9.81;
    const std::string name = "resting " + model.bodies[id].name;
    print_measured(name + " drift m", glm::length(state.position_m[id] - start.position_m[id]));
    print_measured(name + " rotation rad", rotation_angle(state.orientation[id], start.orientation[id]));
    print_measured(name + " normal force / mg - 1", state.contact_force_n[id].z / mg - 1.0);
    EXPECT_LT(glm::length(state.position_m[id] - start.position_m[id]), 1e-5);
    EXPECT_LT(rotation_angle(state.orientation[id], start.orientation[id]), 1e-4);
    EXPECT_NEAR(state.contact_force_n[id].z, mg, 1e-3 * mg);
    EXPECT_NEAR(glm::length(glm::dvec3(state.contact_force_n[id].x, state.contact_force_n[id].y, 0.0)), 0.0, 1e-6 * mg);
    // the per-contact impulses add up to the same force
    double impulse = 0.0;
    for (const ContactManifold& m : state.contacts())
      if (m.body_b == id)
        for (std::uint32_t k = 0; k < m.point_count; ++k) impulse += m.points[k].normal_impulse_n_s;
    EXPECT_NEAR(impulse / model.settings.dt_s, mg, 1e-3 * mg);
  }
}

TEST(Resting, ShapesOnAStaticBoxTable) {
  // a static box (not a half-space) as the table: the box-box, box-sphere, box-capsule and
  // box-hull paths carry the weight
  ModelBuilder builder;
  BodySettings table;
  table.shape = BoxSettings{glm::dvec3(1.0, 0.5, 0.05)};
  table.motion = MotionType::static_body;
  table.name = "table";
  builder.add_body(table);
  const ShapeSettings shapes[] = {BoxSettings{glm::dvec3(0.05, 0.07, 0.04)}, SphereSettings{0.05},
                                  CapsuleSettings{0.03, 0.08}, ConvexHullSettings{truncated_sphere_points(0.06)}};
  const double lift[] = {0.04, 0.05, 0.03, 0.03};
  for (int i = 0; i < 4; ++i) {
    BodySettings b;
    b.shape = shapes[i];
    b.pose.position_m = glm::dvec3(-0.6 + 0.4 * i, 0.0, 0.05 + lift[i]);
    if (i == 2) b.pose.orientation = glm::angleAxis(std::numbers::pi / 2, glm::dvec3(1.0, 0.0, 0.0));
    builder.add_body(b);
  }
  const Model model = builder.build();
  State state = make_state(model);
  const State start = state;
  scenes::run(model, state, 3000);
  for (BodyId id = 1; id <= 4; ++id) {
    SCOPED_TRACE(id);
    const double mg = model.bodies[id].mass_kg * 9.81;
    print_measured("on static box " + std::to_string(id) + " normal force / mg - 1", state.contact_force_n[id].z / mg - 1.0);
    EXPECT_LT(glm::length(state.position_m[id] - start.position_m[id]), 1e-5);
    EXPECT_NEAR(state.contact_force_n[id].z, mg, 1e-3 * mg);
  }
}

TEST(Resting, TumblingBoxSettlesFlatOnAFace) {
  ModelBuilder builder;
  builder.add_body(scenes::ground());
  BodySettings box;
  const glm::dvec3 h(0.04, 0.06, 0.08);
  box.shape = BoxSettings{h};
  box.material.restitution = 0.3;
  box.pose.position_m = glm::dvec3(0.0, 0.0, 0.3);
  box.pose.orientation = glm::normalize(glm::dquat(0.9, 0.3, -0.4, 0.2));
  box.angular_velocity_rad_per_s = glm::dvec3(3.0, -2.0, 5.0);
  const BodyId id = builder.add_body(box);
  const Model model = builder.build();
  State state = make_state(model);
  scenes::run(model, state, 4000);
  // at rest, one axis vertical, the centre one half extent up
  EXPECT_LT(glm::length(state.linear_velocity_m_per_s[id]), 1e-4);
  EXPECT_LT(glm::length(state.angular_velocity_rad_per_s[id]), 1e-3);
  double best = 0.0;
  int axis = 0;
  for (int k = 0; k < 3; ++k) {
    glm::dvec3 e(0.0);
    e[k] = 1.0;
    const double up = std::abs((state.orientation[id] * e).z);
    if (up > best) best = up, axis = k;
  }
  print_measured("tumbled box: 1 - |cos| of its most vertical axis", 1.0 - best);
  EXPECT_GT(best, 1.0 - 1e-6);
  EXPECT_NEAR(state.position_m[id].z, h[axis] - model.settings.penetration_slop_m, 2e-4);
}

TEST(Resting, StackOfFiveBoxesStaysUp) {
  ModelBuilder builder;
  builder.add_body(scenes::ground());
  const double h = 0.05;
  for (int i = 0; i < 5; ++i) {
    BodySettings b;
    b.shape = BoxSettings{glm::dvec3(h)};
    b.pose.position_m = glm::dvec3(0.0, 0.0, h + 2.0 * h * i);
    builder.add_body(b);
  }
  const Model model = builder.build();
  State state = make_state(model);
  const State start = state;
  scenes::run(model, state, 10000);
  double mass_above = 0.0;
  for (BodyId id = 5; id >= 1; --id) {
    SCOPED_TRACE("box " + std::to_string(id));
    print_measured("stack box " + std::to_string(id) + " drift m", glm::length(state.position_m[id] - start.position_m[id]));
    EXPECT_LT(glm::length(state.position_m[id] - start.position_m[id]), 1e-3);
    mass_above += model.bodies[id].mass_kg;
  }
  // the ground carries the whole stack
  EXPECT_NEAR(-state.contact_force_n[0].z, mass_above * 9.81, 1e-3 * mass_above * 9.81);
}

TEST(Resting, TheBenchmarksHundredMixedObjectsAreAtRest) {
  // bench/sim's 100-objects-on-the-table scene is a resting one: nothing moves, each object
  // has one manifold with the table and feels m g
  const Model model = scenes::resting_mixed(100);
  State state = make_state(model);
  const State start = state;
  scenes::run(model, state, 2000);
  EXPECT_EQ(state.manifold_count, 100u);
  double drift = 0.0, speed = 0.0, force = 0.0;
  for (BodyId id = 1; id < model.body_count(); ++id) {
    drift = std::max(drift, glm::length(state.position_m[id] - start.position_m[id]));
    speed = std::max(speed, glm::length(state.linear_velocity_m_per_s[id]));
    const double mg = model.bodies[id].mass_kg * 9.81;
    force = std::max(force, std::abs(state.contact_force_n[id].z / mg - 1.0));
  }
  print_measured("100 resting objects: largest drift over 2 s m", drift);
  print_measured("100 resting objects: largest |normal force / mg - 1|", force);
  EXPECT_LT(drift, 1e-5);
  EXPECT_LT(speed, 1e-6);
  EXPECT_LT(force, 1e-6);
}

TEST(Resting, FallingPileSettlesWithoutTunnelling) {
  const Model model = scenes::falling_pile(40);
  State state = make_state(model);
  double lowest = INFINITY;
  for (int i = 0; i < 4000; ++i) {
    const StepReport report = step(model, state);
    ASSERT_EQ(report.dropped_pairs, 0u);
    ASSERT_EQ(report.non_finite_bodies_reset, 0u);
    if (i % 50 == 0)
      for (BodyId id = 1; id < model.body_count(); ++id)
        for (const glm::dvec3& v : model.bodies[id].mesh.vertices_m)
          lowest = std::min(lowest, (state.position_m[id] + state.orientation[id] * v).z);
  }
  print_measured("pile lowest vertex below ground m", -lowest);
  EXPECT_GT(lowest, -5e-3);  // speculative contacts stop falling bodies on the surface
  // boxes and hulls come to rest (round shapes may roll: there is no rolling resistance)
  double fastest = 0.0;
  for (BodyId id = 1; id < model.body_count(); ++id)
    if (model.bodies[id].kind == ShapeKind::box || model.bodies[id].kind == ShapeKind::convex_hull)
      fastest = std::max(fastest, glm::length(state.linear_velocity_m_per_s[id]));
  print_measured("pile fastest box or hull after 4 s m/s", fastest);
  EXPECT_LT(fastest, 1e-2);
}

}  // namespace
}  // namespace graspsim::sim
