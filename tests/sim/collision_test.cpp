// Collisions: momentum conserved; restitution 1 keeps the energy, restitution 0 gives no bounce.
#include <gtest/gtest.h>

#include "tests/sim/measured.hpp"
#include "tests/sim/sim_scenes.hpp"

namespace graspsim::sim {
namespace {

Model two_bodies(const ShapeSettings& a, const ShapeSettings& b, const Material& material, glm::dvec3 offset,
                 glm::dvec3 va, glm::dvec3 vb) {
  WorldSettings world;
  world.gravity_m_per_s2 = glm::dvec3(0.0);
  ModelBuilder builder(world);
  BodySettings sa, sb;
  sa.shape = a, sb.shape = b;
  sa.material = sb.material = material;
  sa.pose.position_m = -0.5 * offset, sb.pose.position_m = 0.5 * offset;
  sa.linear_velocity_m_per_s = va, sb.linear_velocity_m_per_s = vb;
  sb.density_kg_per_m3 = 2500.0;  // unequal masses
  sa.pose.orientation = glm::angleAxis(0.3, glm::normalize(glm::dvec3(1.0, 1.0, 0.0)));
  builder.add_body(sa);
  builder.add_body(sb);
  return builder.build();
}

glm::dvec3 momentum(const Model& m, const State& s) {
  glm::dvec3 p(0.0);
  for (BodyId i = 0; i < m.body_count(); ++i) p += m.bodies[i].mass_kg * s.linear_velocity_m_per_s[i];
  return p;
}

double kinetic_energy(const Model& m, const State& s) {
  double e = 0.0;
  for (BodyId i = 0; i < m.body_count(); ++i) {
    const glm::dvec3 w_body = glm::conjugate(s.orientation[i]) * s.angular_velocity_rad_per_s[i];
    e += 0.5 * m.bodies[i].mass_kg * glm::dot(s.linear_velocity_m_per_s[i], s.linear_velocity_m_per_s[i]) +
         0.5 * glm::dot(w_body, m.bodies[i].principal_inertia_kg_m2 * w_body);
  }
  return e;
}

TEST(Collision, MomentumIsConservedForEveryPairKind) {
  const ShapeSettings shapes[] = {SphereSettings{0.05}, BoxSettings{glm::dvec3(0.04, 0.05, 0.06)},
                                  CapsuleSettings{0.03, 0.04},
                                  ConvexHullSettings{scenes::sphere_points(20, 0.06, 11)}};
  for (const ShapeSettings& a : shapes)
    for (const ShapeSettings& b : shapes) {
      SCOPED_TRACE(testing::Message() << "kinds " << a.index() << " " << b.index());
      // oblique hit with friction and some bounce
      const Model model = two_bodies(a, b, Material{0.6, 0.5, 0.5}, glm::dvec3(0.3, 0.03, 0.02),
                                     glm::dvec3(1.0, 0.1, 0.0), glm::dvec3(-1.5, 0.0, 0.05));
      State state = make_state(model);
      const glm::dvec3 p0 = momentum(model, state);
      bool touched = false;
      for (int i = 0; i < 400; ++i) {
        step(model, state);
        touched = touched || glm::length(state.contact_force_n[1]) > 0.0;
      }
      EXPECT_TRUE(touched);
      print_measured("collision momentum error kg m/s", glm::length(momentum(model, state) - p0));
      EXPECT_LT(glm::length(momentum(model, state) - p0), 1e-9);
    }
}

TEST(Collision, RestitutionOneKeepsTheKineticEnergy) {
  for (const ShapeSettings& shape : {ShapeSettings{SphereSettings{0.05}}, ShapeSettings{BoxSettings{glm::dvec3(0.05)}}}) {
    SCOPED_TRACE(shape.index());
    const Model model = two_bodies(SphereSettings{0.05}, shape, Material{0.0, 0.0, 1.0}, glm::dvec3(0.3, 0.0, 0.0),
                                   glm::dvec3(1.0, 0.0, 0.0), glm::dvec3(-0.5, 0.0, 0.0));
    State state = make_state(model);
    const double e0 = kinetic_energy(model, state);
    const double closing = 1.5;
    scenes::run(model, state, 400);
    print_measured("restitution 1 energy after / before - 1", kinetic_energy(model, state) / e0 - 1.0);
    EXPECT_NEAR(kinetic_energy(model, state), e0, 0.01 * e0);
    // head on: the separating speed equals the closing speed
    EXPECT_NEAR(state.linear_velocity_m_per_s[1].x - state.linear_velocity_m_per_s[0].x, closing, 0.01 * closing);
  }
}

TEST(Collision, BallDroppedWithRestitutionOneReturnsToItsHeight) {
  ModelBuilder builder;
  builder.add_body(scenes::ground(Material{0.0, 0.0, 1.0}));
  BodySettings ball;
  ball.shape = SphereSettings{0.05};
  ball.material = Material{0.0, 0.0, 1.0};
  ball.pose.position_m = glm::dvec3(0.0, 0.0, 0.55);
  const BodyId id = builder.add_body(ball);
  const Model model = builder.build();
  State state = make_state(model);
  const double drop = 0.5;
  bool bounced = false;
  double apex = 0.0;
  for (int i = 0; i < 700; ++i) {
    step(model, state);
    bounced = bounced || state.linear_velocity_m_per_s[id].z > 0.0;
    if (bounced) apex = std::max(apex, state.position_m[id].z - 0.05);
  }
  ASSERT_TRUE(bounced);
  print_measured("restitution 1 bounce apex / drop height - 1", apex / drop - 1.0);
  EXPECT_NEAR(apex, drop, 0.01 * drop);  // potential energy at the apex: within 1 %
}

TEST(Collision, RestitutionZeroGivesNoBounce) {
  ModelBuilder builder;
  builder.add_body(scenes::ground(Material{0.5, 0.5, 0.0}));
  for (int k = 0; k < 2; ++k) {
    BodySettings body;
    body.shape = k == 0 ? ShapeSettings{SphereSettings{0.05}} : ShapeSettings{BoxSettings{glm::dvec3(0.05)}};
    body.material = Material{0.5, 0.5, 0.0};
    body.pose.position_m = glm::dvec3(k * 1.0, 0.0, 0.55);
    builder.add_body(body);
  }
  const Model model = builder.build();
  State state = make_state(model);
  scenes::run(model, state, 330);  // it lands at about 0.32 s
  double highest = 0.0, fastest_up = 0.0;
  for (int i = 0; i < 500; ++i) {
    step(model, state);
    for (BodyId id = 1; id <= 2; ++id) {
      highest = std::max(highest, state.position_m[id].z - 0.05);
      fastest_up = std::max(fastest_up, state.linear_velocity_m_per_s[id].z);
    }
  }
  print_measured("restitution 0 highest rebound m", highest);
  print_measured("restitution 0 fastest upward speed m/s", fastest_up);
  EXPECT_LT(highest, 1e-3);
  EXPECT_LT(fastest_up, 0.05);
}

TEST(Collision, PositionCorrectionAddsNoEnergy) {
  // a box started 5 mm deep in the ground is pushed out by pseudo velocities only: it ends on
  // the surface (within the slop) without ever gaining upward speed
  WorldSettings world;
  ModelBuilder builder(world);
  builder.add_body(scenes::ground());
  BodySettings box;
  box.shape = BoxSettings{glm::dvec3(0.05)};
  box.pose.position_m = glm::dvec3(0.0, 0.0, 0.045);
  const BodyId id = builder.add_body(box);
  const Model model = builder.build();
  State state = make_state(model);
  double fastest_up = 0.0, highest = -INFINITY;
  for (int i = 0; i < 1000; ++i) {
    step(model, state);
    fastest_up = std::max(fastest_up, state.linear_velocity_m_per_s[id].z);
    highest = std::max(highest, state.position_m[id].z);
  }
  print_measured("split impulse: fastest upward speed while pushed out m/s", fastest_up);
  // Baumgarte feedback on the velocity would launch it at rate * depth / dt, about 1 m/s;
  // what is left is the solver's residual
  EXPECT_LT(fastest_up, 1e-5);
  EXPECT_LT(highest, 0.05 + 1e-9);  // never thrown above the surface
  EXPECT_NEAR(state.position_m[id].z, 0.05 - world.penetration_slop_m, 1e-5);
}

TEST(Collision, FullContactCacheDropsPairsAndSaysSo) {
  WorldSettings world;
  world.max_contact_pairs = 3;
  ModelBuilder builder(world);
  builder.add_body(scenes::ground());
  for (int i = 0; i < 6; ++i) {
    BodySettings b;
    b.shape = SphereSettings{0.05};
    b.pose.position_m = glm::dvec3(0.2 * i, 0.0, 0.05);
    builder.add_body(b);
  }
  const Model model = builder.build();
  State state = make_state(model);
  const StepReport report = step(model, state);
  EXPECT_EQ(report.manifold_count, 3u);
  EXPECT_EQ(report.dropped_pairs, 3u);
}

}  // namespace
}  // namespace graspsim::sim
