// The felt shape is the simulated shape: contact_settings_from_sim gives sim's spheres and
// capsules their exact round surfaces, so a device pressed a depth d below the true surface feels
// k d within k * 1 nm (the skin is 0.1 nm), at the poles, the equator, and where the tessellation
// it also builds (within 0.01 mm, for bounds and drawing) strays most either way: its outermost
// vertex and its innermost facet point, where it was felt 10 um off. sim's own drawing mesh (a
// 320-triangle icosphere for a sphere) lies far inside: the test tells them apart.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "contact/contact.hpp"
#include "contact/triangle_queries.hpp"
#include "sim/sim.hpp"

namespace graspsim::contact {
namespace {

constexpr double kStiffness = 1000.0, kDepth = 1e-3, kTolerance = 1e-9;

// One sim body at the origin (its shape frame is the world's), felt by a point proxy and a 4 mm
// finger, frictionless: a proxy settles where the felt surface is nearest to its device point.
struct Felt {
  sim::Model sim_model;
  std::unique_ptr<ContactModel> model;
  BodyPose pose;
  explicit Felt(const sim::ShapeSettings& shape) {
    sim::ModelBuilder builder;
    sim::BodySettings body;
    body.shape = shape;
    body.pose.orientation = glm::angleAxis(0.3, glm::normalize(glm::dvec3(1.0, 2.0, 0.5)));  // a turned frame
    builder.add_body(body);
    sim_model = builder.build();
    FingerSettings point, finger;
    point.stiffness_n_per_m = finger.stiffness_n_per_m = kStiffness;
    point.soft.torsional_stiffness_n_m_per_rad = finger.soft.torsional_stiffness_n_m_per_rad = 0.0;
    finger.radius_m = 0.004;
    model = std::make_unique<ContactModel>(contact_settings_from_sim(sim_model, {point, finger}, {Material{0.0, 0.0}}));
    pose = sim::make_state(sim_model).pose(0);
  }
  // The shape frame (where the test's points are written) in the world.
  glm::dvec3 world(const glm::dvec3& p_shape) const {
    return sim::shape_pose(sim_model.body(0), pose).orientation * p_shape + sim::shape_pose(sim_model.body(0), pose).position_m;
  }
  glm::dvec3 world_direction(const glm::dvec3& n_shape) const {
    return sim::shape_pose(sim_model.body(0), pose).orientation * n_shape;
  }
  // The force felt with the device pressed kDepth below the true surface point p (shape frame,
  // outward unit normal n), for finger f.
  double force_at(std::size_t f, const glm::dvec3& p, const glm::dvec3& n) const {
    ContactState state(*model);
    const double r = model->finger(f).radius_m;
    const glm::dvec3 surface = world(p), out = world_direction(n);
    std::vector<glm::dvec3> devices(2);
    for (std::size_t i = 0; i < 2; ++i) devices[i] = surface + out * (model->finger(i).radius_m + 0.002);
    for (std::size_t i = 0; i < 2; ++i) state.place_proxy(i, devices[i]);
    std::vector<BodyWrench> wrenches(1);
    for (int t = 0; t <= 30; ++t) {  // in from 2 mm outside, then held
      devices[f] = surface + out * (r + 0.002 - (0.002 + kDepth) * std::min(1.0, t / 20.0));
      EXPECT_EQ(update(*model, std::span(&pose, 1), devices, 1e-3, state, wrenches), ContactStatus::ok);
    }
    EXPECT_TRUE(state.proxies[f].record.in_contact);
    return glm::length(state.proxies[f].record.force_n);
  }
};

// The directions (shape frame) of the mesh's outermost vertex and of its innermost point, the
// middle of the facet nearest to the core: where the tessellation strays most either way.
struct Extremes {
  glm::dvec3 vertex, facet;
};
Extremes extremes(const Felt& felt, double half_height) {
  const TriangleMesh& mesh = *felt.model->proximity().body_mesh(0);
  const sim::Body& body = felt.sim_model.body(0);
  Extremes e{};
  double outer = -1.0, inner = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.triangles) {
    glm::dvec3 v[3];
    for (int k = 0; k < 3; ++k) v[k] = glm::conjugate(body.shape_in_body.orientation) * (mesh.vertices_m[t[k]] - body.shape_in_body.position_m);
    for (const glm::dvec3& p : v) {
      const glm::dvec3 core(0.0, 0.0, std::clamp(p.z, -half_height, half_height));
      if (glm::length(p - core) > outer) {
        outer = glm::length(p - core);
        e.vertex = p;
      }
    }
    // for a capsule, a cylinder facet's nearest point to the axis is at the height of its centroid
    const glm::dvec3 centroid = (v[0] + v[1] + v[2]) / 3.0;
    const glm::dvec3 core(0.0, 0.0, std::clamp(centroid.z, -half_height, half_height));
    const glm::dvec3 q = closest_point_on_triangle(core, v[0], v[1], v[2]).point;
    if (glm::length(q - core) < inner) {
      inner = glm::length(q - core);
      e.facet = q;
    }
  }
  return e;
}

// The true surface point and normal of the round shape in direction d from the core point c.
void expect_felt_at(const Felt& felt, const std::string& where, const glm::dvec3& core, const glm::dvec3& direction,
                    double radius) {
  const glm::dvec3 n = glm::normalize(direction);
  for (std::size_t f = 0; f < 2; ++f) {
    const double force = felt.force_at(f, core + n * radius, n);
    EXPECT_NEAR(force, kStiffness * kDepth, kStiffness * kTolerance) << where << ", finger " << f;
    std::printf("%s, %s: %.9f N for k d = %.9f N\n", where.c_str(), f == 0 ? "point" : "4 mm finger", force,
                kStiffness * kDepth);
  }
}

TEST(FeltShape, ASphereOfTwoCentimetresIsFeltAtTwoCentimetres) {
  const double R = 0.02;
  const Felt felt(sim::SphereSettings{R});
  const TriangleMesh& mesh = *felt.model->proximity().body_mesh(0);
  std::printf("2 cm sphere: %zu triangles, radial error %.3e m (sim's own mesh: %zu triangles, %.3e m)\n",
              mesh.triangles.size(), radial_error_m(mesh, R, 0.0) , felt.sim_model.body(0).mesh.triangles.size(),
              radial_error_m(felt.sim_model.body(0).mesh, R, 0.0));
  EXPECT_LE(radial_error_m(mesh, R, 0.0), 1e-5 * (1 + 1e-9));
  EXPECT_TRUE(felt.model->proximity().closed(0));
  // sim's drawing mesh strays by far more than the test allows (and than k d itself at 1 mm)
  EXPECT_GT(radial_error_m(felt.sim_model.body(0).mesh, R, 0.0), 2e-4);
  const Extremes e = extremes(felt, 0.0);
  const glm::dvec3 c(0.0);
  expect_felt_at(felt, "north pole", c, {0, 0, 1}, R);
  expect_felt_at(felt, "south pole", c, {0, 0, -1}, R);
  expect_felt_at(felt, "equator", c, {1, 0, 0}, R);
  expect_felt_at(felt, "equator at 45 degrees", c, {1, 1, 0}, R);
  expect_felt_at(felt, "outermost vertex", c, e.vertex, R);
  expect_felt_at(felt, "innermost facet point", c, e.facet, R);
  expect_felt_at(felt, "between", c, {0.3, -0.7, 0.2}, R);
}

TEST(FeltShape, ACapsuleIsFeltAtItsRadius) {
  const double R = 0.015, h = 0.03;
  const Felt felt(sim::CapsuleSettings{R, h});
  const TriangleMesh& mesh = *felt.model->proximity().body_mesh(0);
  std::printf("capsule r 1.5 cm, half height 3 cm: %zu triangles, radial error %.3e m (sim's own: %.3e m)\n",
              mesh.triangles.size(), radial_error_m(mesh, R, h), radial_error_m(felt.sim_model.body(0).mesh, R, h));
  EXPECT_LE(radial_error_m(mesh, R, h), 1e-5 * (1 + 1e-9));
  EXPECT_GT(radial_error_m(felt.sim_model.body(0).mesh, R, h), 2e-4);
  EXPECT_TRUE(felt.model->proximity().closed(0));
  const Extremes e = extremes(felt, h);
  const auto core_of = [h](const glm::dvec3& p) { return glm::dvec3(0.0, 0.0, std::clamp(p.z, -h, h)); };
  expect_felt_at(felt, "top pole", {0, 0, h}, {0, 0, 1}, R);
  expect_felt_at(felt, "bottom pole", {0, 0, -h}, {0, 0, -1}, R);
  expect_felt_at(felt, "top cap at 45 degrees", {0, 0, h}, {1, 1, 1.4}, R);
  expect_felt_at(felt, "cylinder middle", {0, 0, 0}, {1, 0, 0}, R);
  expect_felt_at(felt, "cylinder at 0.02 m, 100 degrees", {0, 0, 0.02}, {std::cos(1.745), std::sin(1.745), 0}, R);
  expect_felt_at(felt, "outermost vertex", core_of(e.vertex), e.vertex - core_of(e.vertex), R);
  expect_felt_at(felt, "innermost facet point", core_of(e.facet), e.facet - core_of(e.facet), R);
}

TEST(FeltShape, TheErrorBoundIsAParameterAndIsChecked) {
  sim::ModelBuilder builder;
  sim::BodySettings ball;
  ball.shape = sim::SphereSettings{0.02};
  builder.add_body(ball);
  const sim::Model m = builder.build();
  const ContactModelSettings coarse = contact_settings_from_sim(m, {}, {}, 1e-4);
  const ContactModelSettings fine = contact_settings_from_sim(m, {}, {});
  EXPECT_LE(radial_error_m(coarse.meshes[0], 0.02, 0.0), 1e-4 * (1 + 1e-9));
  EXPECT_GT(radial_error_m(coarse.meshes[0], 0.02, 0.0), 1e-5);  // no finer than it was asked to be
  EXPECT_LT(coarse.meshes[0].triangles.size(), fine.meshes[0].triangles.size());
  EXPECT_THROW(contact_settings_from_sim(m, {}, {}, 0.0), std::invalid_argument);
  EXPECT_THROW(contact_settings_from_sim(m, {}, {}, std::nan("")), std::invalid_argument);
  EXPECT_THROW(sphere_surface_mesh(0.02, 1e-12), std::invalid_argument);  // millions of triangles
}

// Past 2 cm the bound is relative (kMaxRelativeRadialError): a 1 m ball gets the triangles of a
// 2 cm one, felt within 0.5 mm; with the fixed 0.01 mm it needed 2500 times as many.
TEST(FeltShape, ALargeBallIsFeltWithinAShareOfItsRadius) {
  const auto felt_ball = [](double radius_m) {
    sim::ModelBuilder builder;
    sim::BodySettings ball;
    ball.shape = sim::SphereSettings{radius_m};
    builder.add_body(ball);
    return contact_settings_from_sim(builder.build(), {}, {}).meshes[0];
  };
  const TriangleMesh small = felt_ball(0.02), large = felt_ball(1.0);
  EXPECT_EQ(large.triangles.size(), small.triangles.size());
  EXPECT_LE(radial_error_m(small, 0.02, 0.0), 1e-5 * (1 + 1e-9));
  EXPECT_LE(radial_error_m(large, 1.0, 0.0), 5e-4 * (1 + 1e-9));
  EXPECT_GT(radial_error_m(large, 1.0, 0.0), 1e-5);
}

}  // namespace
}  // namespace graspsim::contact
