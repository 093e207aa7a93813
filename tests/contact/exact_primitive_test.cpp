// Spheres and capsules are felt on their exact surfaces, as sim simulates them: two fingers
// squeezing a dynamic 3 cm sphere (zero gravity, the coupling solved with its response) with each
// device 1 mm inside the surface feel F_n = k d = 1 N within 0.1 % wherever they press, as do
// fingers on a capsule's side and caps. Through the tessellation contact_settings_from_sim also
// builds (vertices up to 15 um outside a 3 cm sphere, facets as far inside) the same squeeze read
// 1.35 % high at its outermost vertex, and 0.5 % and 1.5 % on the capsule. A fast approach does
// not tunnel, a proxy sliding over the sphere stays on it, and the queries against the round
// surface are checked against closed forms and a sampled sweep.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "contact/contact.hpp"
#include "contact/round_surface.hpp"
#include "contact/triangle_queries.hpp"
#include "sim/sim.hpp"

namespace graspsim::contact {
namespace {

constexpr double kStiffness = 1000.0, kSqueeze = 1.0, kFingerRadius = 0.008;

// One dynamic body (50 g) in zero gravity, turned, squeezed by two frictional 8 mm fingers whose
// devices sit kSqueeze / k inside its true surface on either side of a core point.
struct Squeeze {
  sim::Model sim_model;
  sim::State sim_state;
  std::unique_ptr<ContactModel> model;
  std::unique_ptr<ContactState> state;
  std::unique_ptr<SimContact> bridge;
  explicit Squeeze(const sim::ShapeSettings& shape) {
    sim::WorldSettings world;
    world.gravity_m_per_s2 = glm::dvec3(0.0);
    sim::ModelBuilder builder(world);
    sim::BodySettings body;
    body.shape = shape;
    body.mass_kg = 0.05;
    body.material = {0.8, 0.7, 0.0};
    body.pose.orientation = glm::angleAxis(0.3, glm::normalize(glm::dvec3(1.0, 2.0, 0.5)));
    builder.add_body(body);
    sim_model = builder.build();
    sim_state = sim::make_state(sim_model);
    FingerSettings f;
    f.radius_m = kFingerRadius;
    f.stiffness_n_per_m = kStiffness;
    f.damping_ns_per_m = 2.0;
    f.soft.torsional_stiffness_n_m_per_rad = 0.0;
    model = std::make_unique<ContactModel>(contact_settings_from_sim(sim_model, {f, f}, {Material{0.8, 0.7}}));
    state = std::make_unique<ContactState>(*model);
    bridge = std::make_unique<SimContact>(*model);
  }
  // The shape frame in the world, at the start.
  glm::dvec3 world(const glm::dvec3& p_shape) const {
    const sim::Pose shape = sim::shape_pose(sim_model.body(0), sim::make_state(sim_model).pose(0));
    return shape.orientation * p_shape + shape.position_m;
  }
  // Squeezes along the unit direction n (shape frame) through the core point c, from 2 mm outside
  // to kSqueeze / k inside over 0.2 s, then holds 0.3 s; returns the smaller and larger F_n.
  std::pair<double, double> normal_forces(const glm::dvec3& c, const glm::dvec3& n, double radius) {
    const glm::dvec3 centre = world(c), out = world(c + n) - centre;
    std::vector<glm::dvec3> devices(2);
    const auto place = [&](double beyond) {
      devices[0] = centre + out * (radius + kFingerRadius + beyond);
      devices[1] = centre - out * (radius + kFingerRadius + beyond);
    };
    place(0.002);
    for (std::size_t i = 0; i < 2; ++i) state->place_proxy(i, devices[i]);
    for (int t = 0; t <= 500; ++t) {
      place(0.002 - (0.002 + kSqueeze / kStiffness) * std::min(1.0, t / 200.0));
      EXPECT_EQ(bridge->update(sim_model, sim_state, devices, 1e-3, *state), ContactStatus::ok);
      EXPECT_EQ(bridge->apply(sim_model, sim_state), ContactStatus::ok);
      sim::step(sim_model, sim_state);
    }
    const ProxyRecord& a = state->proxies[0].record;
    const ProxyRecord& b = state->proxies[1].record;
    EXPECT_TRUE(a.in_contact && b.in_contact);
    return {std::min(a.normal_force_n, b.normal_force_n), std::max(a.normal_force_n, b.normal_force_n)};
  }
};

// The shape-frame direction of the tessellation's outermost vertex (where it strayed most
// outward) for a core at the origin.
glm::dvec3 outermost_vertex(const Squeeze& s) {
  const TriangleMesh& mesh = *s.model->proximity().body_mesh(0);
  const sim::Pose& in_body = s.sim_model.body(0).shape_in_body;
  glm::dvec3 best(0.0);
  for (const glm::dvec3& v : mesh.vertices_m) {
    const glm::dvec3 p = glm::conjugate(in_body.orientation) * (v - in_body.position_m);
    if (glm::length(p) > glm::length(best)) best = p;
  }
  return glm::normalize(best);
}

void expect_one_newton(Squeeze& s, const std::string& where, const glm::dvec3& core, const glm::dvec3& direction,
                       double radius) {
  const auto [low, high] = s.normal_forces(core, glm::normalize(direction), radius);
  std::printf("%s: F_n %.7f and %.7f N for k d = %.1f N\n", where.c_str(), low, high, kSqueeze);
  EXPECT_NEAR(low, kSqueeze, 1e-3 * kSqueeze) << where;
  EXPECT_NEAR(high, kSqueeze, 1e-3 * kSqueeze) << where;
}

TEST(ExactPrimitives, AThreeCentimetreSphereSqueezedForOneNewtonFeelsOneNewton) {
  const double R = 0.03;
  {
    Squeeze s(sim::SphereSettings{R});
    expect_one_newton(s, "3 cm sphere through the tessellation's outermost vertex", glm::dvec3(0.0),
                      outermost_vertex(s), R);
  }
  Squeeze s(sim::SphereSettings{R});
  expect_one_newton(s, "3 cm sphere, a generic axis", glm::dvec3(0.0), {0.3, -0.7, 0.2}, R);
}

TEST(ExactPrimitives, ACapsuleSqueezedOnItsSideOrItsCapsFeelsOneNewton) {
  const double R = 0.03, h = 0.03;
  {
    Squeeze s(sim::CapsuleSettings{R, h});
    expect_one_newton(s, "capsule side, 1 cm above the middle", {0.0, 0.0, 0.01}, {std::cos(1.745), std::sin(1.745), 0.0}, R);
  }
  Squeeze s(sim::CapsuleSettings{R, h});
  // along the axis: the two caps' poles, the core point the capsule's centre, h beyond it each way
  expect_one_newton(s, "capsule caps, along the axis", glm::dvec3(0.0), {0.0, 0.0, 1.0}, R + h);
}

// A device that jumps in one tick from 5 cm outside a 3 cm sphere to 5 cm beyond its far side
// leaves the proxy on the near surface: the sweep against the exact surface does not tunnel.
TEST(ExactPrimitives, AFastApproachDoesNotTunnel) {
  Squeeze s(sim::SphereSettings{0.03});
  const glm::dvec3 centre = s.world(glm::dvec3(0.0)), x(1.0, 0.0, 0.0);
  std::vector<glm::dvec3> devices{centre + x * 0.08, centre + glm::dvec3(0.0, 0.2, 0.0)};
  for (std::size_t i = 0; i < 2; ++i) s.state->place_proxy(i, devices[i]);
  ASSERT_EQ(s.bridge->update(s.sim_model, s.sim_state, devices, 1e-3, *s.state), ContactStatus::ok);
  devices[0] = centre - x * 0.08;
  ASSERT_EQ(s.bridge->update(s.sim_model, s.sim_state, devices, 1e-3, *s.state), ContactStatus::ok);
  const ProxyRecord& rec = s.state->proxies[0].record;
  ASSERT_TRUE(rec.in_contact);
  EXPECT_GT(glm::dot(rec.proxy_point_m - centre, x), 0.0);  // still on the near side
  EXPECT_NEAR(glm::length(rec.proxy_point_m - centre), 0.03 + kFingerRadius, 1e-9);
}

// Sliding over the exact sphere (frictionless, a static body): a device 1 mm inside a 3 cm sphere
// circling at 0.1 m/s drags the proxy along the surface. Each slide runs along the tangent plane
// and lifts off by s^2 / 2 (R + r) (0.13 um for the 0.1 mm a tick here), under the 1 um the move
// leaves for the next tick to drop back: the proxy never floats more than that, and |F| stays k d
// within k times that. The contact normal is the plane's it slid on, at the slide's start: in
// motion it lags the radial direction at the proxy by the slide's angle, the device's turn in a
// tick (2.7e-3 rad here; on the tessellation it was a facet's, up to its angular size, 1.6e-2 rad), at rest not at
// all.
TEST(ExactPrimitives, AProxySlidingOverTheSphereStaysOnItsSurface) {
  const double R = 0.03;
  sim::ModelBuilder builder;
  sim::BodySettings body;
  body.shape = sim::SphereSettings{R};
  body.motion = sim::MotionType::static_body;
  builder.add_body(body);
  const sim::Model sim_model = builder.build();
  FingerSettings f;
  f.radius_m = kFingerRadius;
  f.stiffness_n_per_m = kStiffness;
  f.soft.torsional_stiffness_n_m_per_rad = 0.0;
  const ContactModel model(contact_settings_from_sim(sim_model, {f}, {Material{0.0, 0.0}}));
  ContactState state(model);
  const BodyPose pose = sim::make_state(sim_model).pose(0);
  std::vector<BodyWrench> wrenches(1);
  const double depth = kSqueeze / kStiffness, omega = 0.1 / (R + kFingerRadius - depth);
  const auto device = [&](double t) {
    const glm::dvec3 d(std::cos(omega * t), std::sin(omega * t) * 0.8, std::sin(omega * t) * 0.6);
    return pose.position_m + d * (R + kFingerRadius - depth);
  };
  state.place_proxy(0, pose.position_m + glm::dvec3(1.0, 0.0, 0.0) * (R + kFingerRadius + 1e-3));
  double worst_gap = 0.0, worst_force = 0.0;
  for (int tick = 0; tick < 1000; ++tick) {
    const glm::dvec3 xd = device(tick * 1e-3);
    ASSERT_EQ(update(model, std::span(&pose, 1), std::span(&xd, 1), 1e-3, state, wrenches), ContactStatus::ok);
    if (tick < 20) continue;  // pressed in over the first ticks
    const ProxyRecord& rec = state.proxies[0].record;
    ASSERT_TRUE(rec.in_contact) << "tick " << tick;
    const double gap = glm::length(rec.proxy_point_m - pose.position_m) - (R + kFingerRadius);
    EXPECT_GE(gap, 0.0) << "tick " << tick;
    worst_gap = std::max(worst_gap, gap);
    worst_force = std::max(worst_force, std::abs(glm::length(rec.force_n) - kSqueeze));
    const double lag = std::asin(glm::length(glm::cross(rec.normal, glm::normalize(rec.proxy_point_m - pose.position_m))));
    EXPECT_LE(lag, 1.01 * omega * 1e-3) << "tick " << tick;  // the device's turn in a tick
  }
  std::printf("sliding at 0.1 m/s over a 3 cm sphere: the proxy floats at most %.3g m, |F| within %.3g N of k d\n",
              worst_gap, worst_force);
  EXPECT_LE(worst_gap, 1e-6);
  EXPECT_LE(worst_force, kStiffness * 1e-6);
  // held still, the proxy settles under the device (the lag shrinks by d / (R + r) a tick) until
  // it is within about 1e-4 d of it sideways, where the frictionless goal's projection falls to
  // the cone's apex (its feasibility test is relative to the sideways step) and it stays: the
  // normal is then x_p - x_d's direction, off the radial by at most that share
  const glm::dvec3 xd = device(0.999);
  for (int tick = 0; tick < 10; ++tick) {
    ASSERT_EQ(update(model, std::span(&pose, 1), std::span(&xd, 1), 1e-3, state, wrenches), ContactStatus::ok);
  }
  const ProxyRecord& rec = state.proxies[0].record;
  EXPECT_LE(glm::length(glm::cross(rec.normal, glm::normalize(rec.proxy_point_m - pose.position_m))), 1e-5);
  EXPECT_NEAR(glm::length(rec.force_n), kSqueeze, 1e-6);
}

// The queries against a capsule (core from a to b, radius R), against closed forms.
TEST(RoundSurface, DistancesNormalsAndCrossingsAreTheClosedForms) {
  const RoundSurface cap{{0.0, 0.0, -0.03}, {0.0, 0.0, 0.03}, 0.015};
  EXPECT_NEAR(round_distance(cap, {0.02, 0.0, 0.01}), 0.005, 1e-17);
  EXPECT_NEAR(round_distance(cap, {0.0, 0.0, 0.05}), 0.005, 1e-17);
  EXPECT_NEAR(round_distance(cap, {0.0, 0.01, 0.0}), -0.005, 1e-17);  // inside: negative
  glm::dvec3 point, n;
  ASSERT_TRUE(closest_on_round(cap, {0.0, 0.04, 0.06}, point, n));  // over the top cap
  EXPECT_NEAR(glm::length(point - glm::dvec3(0.0, 0.015 * 0.8, 0.03 + 0.015 * 0.6)), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(n - glm::dvec3(0.0, 0.8, 0.6)), 0.0, 1e-15);
  EXPECT_FALSE(closest_on_round(cap, {0.0, 0.0, 0.0}, point, n));  // on the core: no direction
  // a segment passing 1 cm from the core's end
  EXPECT_NEAR(segment_round_distance({-1.0, 0.01, 0.03}, {1.0, 0.01, 0.03}, cap), -0.005, 1e-15);
  EXPECT_NEAR(segment_round_distance({-1.0, 0.02, 0.03}, {1.0, 0.02, 0.03}, cap), 0.005, 1e-15);
  // a segment from outside crosses the side at x = 0.015, one from inside leaves by the cap
  EXPECT_NEAR(segment_round_intersection({0.05, 0.0, 0.0}, {-0.1, 0.0, 0.0}, cap), 0.35, 1e-14);
  EXPECT_NEAR(segment_round_intersection({0.0, 0.0, 0.0}, {0.0, 0.0, 0.1}, cap), 0.45, 1e-14);
  EXPECT_LT(segment_round_intersection({0.05, 0.0, 0.0}, {0.0, 0.1, 0.0}, cap), 0.0);
}

// The sweep's first touch against a dense sampling of the distance along the motion (the
// distance to the core is convex, so the first sample within reach brackets the root), from
// random starts outside: spheres and capsules, head-on and oblique.
TEST(RoundSurface, TheSweepFindsTheFirstTouchOfASampledMotion) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.08, 0.08);
  const RoundSurface shapes[2] = {{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, 0.02}, {{-0.01, 0.0, -0.03}, {0.01, 0.0, 0.03}, 0.015}};
  const double r = 0.004;
  int hits = 0;
  for (const RoundSurface& s : shapes) {
    for (int trial = 0; trial < 400; ++trial) {
      const glm::dvec3 start(u(rng), u(rng), u(rng)), end(u(rng), u(rng), u(rng));
      if (round_distance(s, start) <= r) continue;
      const double t = sweep_sphere_round(start, end - start, r, s);
      constexpr int kSamples = 20000;
      int first = -1;
      for (int k = 0; k <= kSamples && first < 0; ++k) {
        if (round_distance(s, start + (end - start) * (k / double(kSamples))) <= r) first = k;
      }
      if (first < 0) {
        EXPECT_LT(t, 0.0) << "trial " << trial;
        continue;
      }
      ++hits;
      ASSERT_GE(t, 0.0) << "trial " << trial;
      EXPECT_LE(t, first / double(kSamples) + 1e-12);
      EXPECT_GE(t, (first - 1) / double(kSamples) - 1e-12);
      EXPECT_NEAR(round_distance(s, start + (end - start) * t), r, 1e-12);
    }
  }
  EXPECT_GT(hits, 100);
  // touching at the start: a hit at 0 only when the motion approaches
  const RoundSurface ball{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, 0.02};
  EXPECT_EQ(sweep_sphere_round({0.024, 0.0, 0.0}, {-0.01, 0.0, 0.0}, r, ball), 0.0);
  EXPECT_LT(sweep_sphere_round({0.024, 0.0, 0.0}, {0.01, 0.0, 0.0}, r, ball), 0.0);
  EXPECT_LT(sweep_sphere_round({0.024, 0.0, 0.0}, {0.0, 0.01, 0.0}, r, ball), 0.0);  // tangential
}

// A mesh put in place of a round body's (its round surface left) is refused with the fix.
TEST(RoundSurface, AReplacedMeshWithTheRoundSurfaceLeftIsRefused) {
  sim::ModelBuilder builder;
  sim::BodySettings ball;
  ball.shape = sim::SphereSettings{0.02};
  builder.add_body(ball);
  ContactModelSettings settings = contact_settings_from_sim(builder.build(), {}, {});
  ASSERT_EQ(settings.round_surfaces.size(), 1u);
  EXPECT_DOUBLE_EQ(settings.round_surfaces[0].radius_m, 0.02);
  settings.meshes[0] = box_mesh({0.05, 0.05, 0.05});
  try {
    const ContactModel refused(settings);
    ADD_FAILURE() << "a box mesh was taken for a 2 cm sphere";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("clear round_surfaces[0]"), std::string::npos) << e.what();
  }
  settings.round_surfaces[0] = RoundSurface{};
  EXPECT_NO_THROW(ContactModel{settings});
}

}  // namespace
}  // namespace graspsim::contact
