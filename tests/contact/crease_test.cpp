// Where a proxy rests on more than one triangle: on the shared edge of coplanar neighbours (the
// diagonal of a flat quad) it feels the face, and in a concave crease every face it rests on
// takes the reaction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "helpers.hpp"
#include "sim_rig.hpp"

namespace graspsim::contact {
namespace {

// A flat 10 cm square at z = 0.05 of its body, as two triangles sharing the diagonal v0 v2.
TriangleMesh flat_quad() {
  TriangleMesh m;
  m.vertices_m = {{-0.05, -0.05, 0.05}, {0.05, -0.05, 0.05}, {0.05, 0.05, 0.05}, {-0.05, 0.05, 0.05}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

// A point proxy pressed 2 mm into a frictionless flat quad on its diagonal feels no sideways
// force: both triangles give the face normal (world z; the body turns about z). From the 1e-10 m
// difference vector to the diagonal the normal was tilted by rounding, up to 9e-6 N sideways.
TEST(CoplanarNeighbours, APointOnTheDiagonalOfAFlatQuadFeelsTheFaceNormal) {
  const double k = 1000.0;
  const ContactModel model(test::settings_for({flat_quad()}, {test::finger(0.0, k)}));
  double worst = 0.0;
  for (int j = 0; j < 16; ++j) {
    test::Driver d(model);
    d.poses[0].position_m = glm::dvec3(0.0312, -0.0207, 0.0113);
    d.poses[0].orientation = glm::angleAxis(0.1 + 0.37 * j, glm::dvec3(0, 0, 1));
    const double s = -0.04 + 0.0053 * j;  // along the diagonal
    const glm::dvec3 on = to_world(d.poses[0], glm::dvec3(s, s, 0.05));
    for (int i = 0; i <= 20; ++i) d.tick(on + glm::dvec3(0, 0, 0.01 - 0.012 * i / 20.0));
    for (int i = 0; i < 5; ++i) {
      ASSERT_EQ(d.tick(on - glm::dvec3(0, 0, 0.002)), ContactStatus::ok);
      const ProxyRecord& rec = d.record();
      ASSERT_TRUE(rec.in_contact);
      EXPECT_NEAR(rec.force_n.z, k * 0.002, 1e-6 * k * 0.002);
      worst = std::max({worst, std::hypot(rec.force_n.x, rec.force_n.y),
                        std::hypot(d.wrenches[0].force_n.x, d.wrenches[0].force_n.y)});
    }
  }
  std::printf("flat quad's diagonal: sideways force at most %.3e N at 2 N\n", worst);
  EXPECT_LT(worst, 1e-12);
}

// A symmetric V: two 4 cm faces rising at 30 degrees on either side of a crease along x at
// y = z = 0 (their normals 60 degrees apart), as a static body.
TriangleMesh v_crease() {
  const double w = 0.04, h = 0.04 * std::tan(std::acos(-1.0) / 6.0);
  TriangleMesh m;
  m.vertices_m = {{-w, 0, 0}, {w, 0, 0}, {w, w, h}, {-w, w, h}, {w, -w, h}, {-w, -w, h}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 4, 1}, {0, 5, 4}};
  return m;
}

// A 5 mm finger pressed into the crease, straight down and leaning along it (friction then
// pushes along x): the reaction's point of application is on the crease line, where the
// planes of the two faces meet below the proxy, and the body's torque is that of -F there.
// Before, it was the proxy centre less r along the contact normal, 0.15 r = 0.77 mm above the
// crease (one face's tangent point when only that face was within the touching band).
TEST(ConcaveCrease, ThePointOfApplicationInASymmetricVIsOnTheCrease) {
  const double r = 0.005, k = 1000.0;
  const ContactModel model(test::settings_for({v_crease()}, {test::finger(r, k)}, 0.8, 0.8));
  const double centre_z = r / std::cos(std::acos(-1.0) / 6.0);  // the sphere touching both faces
  for (const double lean : {0.0, 0.0005}) {
    test::Driver d(model);
    d.poses[0].position_m = glm::dvec3(0.0113, -0.0071, 0.0212);
    const glm::dvec3 above = d.poses[0].position_m + glm::dvec3(0.002, 0.0, centre_z + 0.003);
    for (int i = 0; i <= 10; ++i) d.tick(above - glm::dvec3(0, 0, 0.0032 * i / 10.0));
    for (int i = 1; i <= 10; ++i) {
      ASSERT_EQ(d.tick(above - glm::dvec3(-lean * i / 10.0, 0, 0.005)), ContactStatus::ok);
    }
    const ProxyRecord& rec = d.record();
    ASSERT_TRUE(rec.in_contact);
    ASSERT_FALSE(rec.slipping);
    const glm::dvec3 at = rec.contact_point_m - d.poses[0].position_m;
    std::printf("lean %.4f: point of application %.3e m off the crease, %.3e m along it from below the proxy\n",
                lean, std::hypot(at.y, at.z), at.x - (rec.proxy_point_m.x - d.poses[0].position_m.x));
    EXPECT_NEAR(at.y, 0.0, 1e-9);
    EXPECT_NEAR(at.z, 0.0, 1e-9);
    EXPECT_NEAR(at.x, rec.proxy_point_m.x - d.poses[0].position_m.x, 1e-9);
    EXPECT_NEAR(glm::length(d.wrenches[0].force_n + rec.force_n), 0.0, 1e-12);
    const glm::dvec3 torque = glm::cross(at, d.wrenches[0].force_n);
    EXPECT_NEAR(glm::length(d.wrenches[0].torque_n_m - torque), 0.0, 1e-12);
    if (lean > 0.0) {
      EXPECT_GT(std::abs(rec.force_n.x), 0.1);
    }
  }
}

// A flat ring (an annulus of n sides, the hole's radius ri, the outer ro, 2 hz thick, axis z),
// closed and outward: the hole has a vertex at angle 0 and one at pi, each a concave crease.
TriangleMesh ring_mesh(double ri, double ro, double hz, int n) {
  TriangleMesh m;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::acos(-1.0) * i / n;
    const glm::dvec3 in(ri * std::cos(a), ri * std::sin(a), 0.0), out(ro * std::cos(a), ro * std::sin(a), 0.0);
    m.vertices_m.push_back(in - glm::dvec3(0, 0, hz));   // 4i: inner bottom
    m.vertices_m.push_back(in + glm::dvec3(0, 0, hz));   // 4i + 1: inner top
    m.vertices_m.push_back(out - glm::dvec3(0, 0, hz));  // 4i + 2: outer bottom
    m.vertices_m.push_back(out + glm::dvec3(0, 0, hz));  // 4i + 3: outer top
  }
  const auto v = [n](int i, int which) { return static_cast<std::uint32_t>(4 * (i % n) + which); };
  for (int i = 0; i < n; ++i) {
    const int j = i + 1;
    m.triangles.push_back({v(i, 2), v(j, 2), v(j, 3)});  // outer wall, facing out
    m.triangles.push_back({v(i, 2), v(j, 3), v(i, 3)});
    m.triangles.push_back({v(i, 0), v(j, 1), v(j, 0)});  // the hole's wall, facing the axis
    m.triangles.push_back({v(i, 0), v(i, 1), v(j, 1)});
    m.triangles.push_back({v(i, 1), v(i, 3), v(j, 3)});  // top
    m.triangles.push_back({v(i, 1), v(j, 3), v(j, 1)});
    m.triangles.push_back({v(i, 0), v(j, 2), v(i, 2)});  // bottom
    m.triangles.push_back({v(i, 0), v(j, 0), v(j, 2)});
  }
  return m;
}

// Only a body that is not convex has creases to search (convex_surface): a box and a finely
// tessellated sphere are convex; the ring, two boxes in one mesh, an open quad and a box with one
// vertex pushed in are not.
TEST(ConcaveCrease, ConvexSurfacesAreToldFromTheOthers) {
  EXPECT_TRUE(convex_surface(box_mesh({0.02, 0.03, 0.01}, 2)));
  EXPECT_TRUE(convex_surface(sphere_mesh(0.02, 32, 64)));
  EXPECT_FALSE(convex_surface(ring_mesh(0.02, 0.035, 0.004, 16)));
  TriangleMesh two = box_mesh({0.01, 0.01, 0.01}, 1);
  const TriangleMesh other = box_mesh({0.01, 0.01, 0.01}, 1);
  const auto base = static_cast<std::uint32_t>(two.vertices_m.size());
  for (const glm::dvec3& v : other.vertices_m) two.vertices_m.push_back(v + glm::dvec3(0.05, 0, 0));
  for (const auto& t : other.triangles) two.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  EXPECT_FALSE(convex_surface(two));
  EXPECT_FALSE(convex_surface(flat_quad()));
  TriangleMesh dented = box_mesh({0.02, 0.02, 0.02}, 1);  // a corner pushed in, closed still
  const glm::dvec3 corner = dented.vertices_m[0];
  for (glm::dvec3& v : dented.vertices_m) {
    if (v == corner) v *= 0.5;
  }
  ASSERT_TRUE(closed_surface(dented));
  EXPECT_FALSE(convex_surface(dented));
}

// Two fingers inside the hole of a 30 g ring press outwards into the creases at angle 0 and pi
// (1 N each, mu 0.8, no torsional friction), the ring's weight taken up over 0.5 s, then lift it
// 3 cm and hold it. The grasp's axis runs through the centre of mass, so gravity has no lever on
// it and the ring keeps its attitude. With the reaction at one face's tangent point, r sin(11.25
// degrees) = 1.2 mm off the crease, the two contacts made a hinge beside the centre of mass.
// The ring placed at `at`, turned by `yaw` about z (so that rounding is not symmetric). Each
// proxy starts in its crease touching one face and `gap_m` off the other (as a push-out or a
// slide along the one leaves it), the face it touches on the same side (+y) for both, so that
// their tangent points lie 1.2 mm beside the grasp's axis. Returns the largest turn.
double ring_turn(const glm::dvec3& at, double yaw, double gap_m, const char* hash_run) {
  const double ri = 0.02, ro = 0.035, hz = 0.004, r = 0.006, k = 1000.0, mass = 0.03, g = 9.81;
  const int n = 16;
  sim::BodySettings ring;
  ring.shape = sim::BoxSettings{glm::dvec3(ro, 0.9 * ro, hz)};  // sim's drawing; contact feels the ring
  ring.mass_kg = mass;
  ring.material = {0.8, 0.8, 0.0};
  ring.pose.position_m = at;
  ring.pose.orientation = glm::angleAxis(yaw, glm::dvec3(0, 0, 1));
  const FingerSettings f = test::finger(r, k, std::sqrt(2.0 * k * mass));
  const TriangleMesh felt = ring_mesh(ri, ro, hz, n);
  test::SimRig rig(ring, {f, f}, Material{0.8, 0.8}, &felt);
  ContactState& state = *rig.state;
  // in the crease at (ri, 0, 0): n+ = -(c, s, 0) the touched face's inward normal, n- = -(c, -s, 0)
  // the other's; the centre d1 = r + skin from the first and d1 + gap from the second
  const double c = std::cos(std::acos(-1.0) / n), s = std::sin(std::acos(-1.0) / n);
  const double d1 = r + rig.model->settings().skin_m, d2 = d1 + gap_m;
  const glm::dvec3 offset(-(d1 + d2) / (2.0 * c), (d2 - d1) / (2.0 * s), 0.0);
  const auto world = [&](const glm::dvec3& p) { return at + ring.pose.orientation * p; };
  state.place_proxy(0, world(glm::dvec3(ri, 0, 0) + offset));
  state.place_proxy(1, world(glm::dvec3(-ri - offset.x, offset.y, 0)));  // its mirror in x
  const double depth = 1.0 / k;
  const glm::dvec3 rest[2] = {world(glm::dvec3(ri + offset.x + depth, 0, 0)),
                              world(glm::dvec3(-ri - offset.x - depth, 0, 0))};
  double turned = 0.0;
  const glm::dquat start = rig.sim_state.orientation[0];
  for (int i = 0; i < 3000; ++i) {
    // the weight taken up over 0.5 s, then a 3 cm lift in 1 s from 1 s on
    const double t = std::clamp((i - 1000) / 1000.0, 0.0, 1.0);
    const glm::dvec3 lift(0, 0, 0.03 * t * t * (3.0 - 2.0 * t));
    const glm::dvec3 devices[2] = {rest[0] + lift, rest[1] + lift};
    rig.tick(devices, glm::dvec3(0, 0, mass * g * std::max(0.0, 1.0 - i / 500.0)), glm::dvec3(0.0));
    const glm::dquat q = rig.sim_state.orientation[0] * glm::conjugate(start);
    turned = std::max(turned, 2.0 * std::acos(std::min(1.0, std::abs(q.w))));
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(state.proxies[i].record.in_contact);
    EXPECT_FALSE(state.proxies[i].record.slipping);
  }
  EXPECT_NEAR(rig.sim_state.position_m[0].z - at.z, 0.03 - mass * g / (2.0 * k), 1e-3);
  test::print_state_hash(hash_run, state.hash());
  return turned;
}

TEST(ConcaveCrease, ARingGraspedFromInsideItsHoleIsLiftedWithoutTurning) {
  double worst = 0.0;
  for (int j = 0; j < 4; ++j) {
    const double turned = ring_turn(glm::dvec3(0.0123 * j, -0.0311, 0.0517 + 0.01 * j), 0.2 + 0.41 * j, 5e-9,
                                    ("ring held from inside " + std::to_string(j)).c_str());
    std::printf("ring held from inside, placement %d: turned %.3e rad at most\n", j, turned);
    worst = std::max(worst, turned);
  }
  EXPECT_LT(worst, 0.01);
}

}  // namespace
}  // namespace graspsim::contact
