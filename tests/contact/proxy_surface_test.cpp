// The god-object on a flat surface, several bodies at once, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "helpers.hpp"

namespace graspsim::contact {
namespace {

using test::Driver;

class FlatSurface : public ::testing::TestWithParam<double> {};

TEST_P(FlatSurface, DeviceTwoMillimetresBelowGivesKTimesDepth) {
  const double r = GetParam();
  const double k = 1500.0;
  const ContactModel model(test::settings_for({test::ground_mesh()}, {test::finger(r, k)}));
  Driver d(model);
  // approach from above, then hold 2 mm below the surface (for a finger, its centre 2 mm
  // closer than touching)
  for (int i = 0; i <= 20; ++i) d.tick(glm::dvec3(0.01, -0.02, r + 0.01 - 0.012 * i / 20.0));
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(d.tick(glm::dvec3(0.01, -0.02, r - 0.002)), ContactStatus::ok);
    const ProxyRecord& rec = d.record();
    EXPECT_TRUE(rec.in_contact);
    EXPECT_EQ(rec.body, 0u);
    EXPECT_NEAR(rec.proxy_point_m.z, r, 2e-9);  // resting on the surface
    EXPECT_NEAR(rec.force_n.z, k * 0.002, 1e-6 * k * 0.002);
    EXPECT_NEAR(rec.force_n.x, 0.0, 1e-12);
    EXPECT_NEAR(rec.force_n.y, 0.0, 1e-12);
    EXPECT_NEAR(rec.normal_force_n, k * 0.002, 1e-6 * k * 0.002);
    // the body feels the opposite force at the contact point
    EXPECT_NEAR(d.wrenches[0].force_n.z, -k * 0.002, 1e-6 * k * 0.002);
    EXPECT_NEAR(rec.contact_point_m.z, 0.0, 2e-9);
  }
  // pulled back out, the proxy follows freely and the force vanishes
  d.tick(glm::dvec3(0.01, -0.02, r + 0.003));
  EXPECT_FALSE(d.record().in_contact);
  EXPECT_EQ(glm::length(d.record().force_n), 0.0);
}

INSTANTIATE_TEST_SUITE_P(PointAndFinger, FlatSurface, ::testing::Values(0.0, 0.008));

// The first tick after a placement has no device velocity to damp: F = k (x_p - x_d) exactly.
// With the placement point taken as the device's last, it was (k + b / dt)(x_p - x_d): 3.3 N
// where 0.3 N was due, on the device and on the body.
TEST(ProxySurface, FirstTickAfterPlacementHasNoDampingSpike) {
  const double k = 1000.0, b = 10.0, r = 0.004;
  const ContactModel model(test::settings_for({test::ground_mesh()}, {test::finger(r, k, b)}));
  Driver d(model);
  d.state.place_proxy(0, glm::dvec3(0, 0, r + 1.5e-10));  // resting on the ground
  for (int i = 0; i < 3; ++i) {  // the device held 0.3 mm below: the proxy never moves
    ASSERT_EQ(d.tick(glm::dvec3(0, 0, r - 0.0003)), ContactStatus::ok);
    ASSERT_TRUE(d.record().in_contact) << "tick " << i;
    EXPECT_NEAR(d.record().force_n.z, k * 0.0003, 1e-6 * k * 0.0003) << "tick " << i;
    EXPECT_NEAR(d.wrenches[0].force_n.z, -k * 0.0003, 1e-6 * k * 0.0003) << "tick " << i;
  }
}

// A device that starts inside a body does not trap its proxy there: the finger waits, feeling
// nothing, and its proxy is placed at the first device point outside. Placed inside, the proxy
// was held at the top face from within and pulled the device down with -10 N from 1 cm above.
TEST(ProxySurface, ADeviceStartingInsideABodyWaitsUntilItIsOut) {
  const double k = 1000.0;
  const ContactModel model(test::settings_for({box_mesh({0.03, 0.03, 0.01}, 2)}, {test::finger(0.0, k)}, 0.5, 0.4));
  // placed by its first update at the box's centre, by the caller inside, or exactly on the top
  for (const int start : {0, 1, 2}) {
    Driver d(model);
    if (start == 1) d.state.place_proxy(0, glm::dvec3(0.001, 0.0, -0.005));
    const double z0 = start == 2 ? 0.01 : 0.0005;
    for (int i = 0; i <= 20; ++i) {  // up through the top (z = 0.01) to 1 cm above
      const glm::dvec3 device(0.001, 0.0, z0 + 0.001 * i);
      ASSERT_EQ(d.tick(device), ContactStatus::ok);
      const ProxyRecord& rec = d.record();
      const std::string at = "start " + std::to_string(start) + " tick " + std::to_string(i);
      EXPECT_EQ(rec.waiting_outside, device.z <= 0.01) << at;
      EXPECT_FALSE(rec.in_contact) << at;
      EXPECT_EQ(glm::length(rec.force_n), 0.0) << at;
      EXPECT_EQ(glm::length(d.wrenches[0].force_n), 0.0) << at;
      if (rec.waiting_outside) {
        EXPECT_EQ(rec.body, 0u) << at;
      }
    }
    // placed outside, it is an ordinary proxy: pressed 2 mm into the top it rests there
    for (int i = 0; i <= 20; ++i) d.tick(glm::dvec3(0.001, 0.0, 0.02 - 0.012 * i / 20.0));
    const ProxyRecord& rec = d.record();
    EXPECT_TRUE(rec.in_contact);
    EXPECT_NEAR(rec.proxy_point_m.z, 0.01, 2e-9);
    EXPECT_NEAR(rec.force_n.z, k * 0.002, 1e-6 * k * 0.002);
  }
}

// A device a hair inside a face at its first update (closer than the float rays can tell the
// sides apart) waits as well: 1e-10 m inside the top was taken as outside, and the proxy then
// pulled the device in with -5 N from 5 mm above.
TEST(ProxySurface, ADeviceAHairInsideAFaceWaitsToo) {
  const double k = 1000.0;
  const ContactModel model(test::settings_for({box_mesh({0.03, 0.03, 0.01}, 2)}, {test::finger(0.0, k)}, 0.5, 0.4));
  for (const double eps : {1e-10, 5e-10, 1e-9, 1e-8, 1e-7}) {
    Driver d(model);
    d.tick(glm::dvec3(0.0123, 0.0071, 0.01 - eps));
    EXPECT_TRUE(d.record().waiting_outside) << eps;
    for (int i = 1; i <= 5; ++i) {
      d.tick(glm::dvec3(0.0123, 0.0071, 0.01 + 0.001 * i));
      EXPECT_FALSE(d.record().in_contact) << eps << " tick " << i;
      EXPECT_EQ(glm::length(d.record().force_n), 0.0) << eps << " tick " << i;
    }
  }
}

// Each body is judged by its own float margin: a 40 m floor 1 m away (margin 3e-5 m) does not
// keep a point proxy 20 um above a small box from starting.
TEST(ProxySurface, EachBodyIsJudgedByItsOwnFloatMargin) {
  const ContactModel model(test::settings_for({box_mesh({0.03, 0.03, 0.01}, 2), box_mesh({20.0, 20.0, 0.01}, 1)},
                                              {test::finger(0.0, 1000.0)}));
  Driver d(model);
  d.poses[1].position_m = {0.0, 0.0, -1.0};
  d.tick(glm::dvec3(0.001, 0.002, 0.01 + 2e-5));
  EXPECT_FALSE(d.record().waiting_outside);
  d.tick(glm::dvec3(0.001, 0.002, 0.01 - 0.002));  // and it is a proxy: pressed in, it rests on the top
  EXPECT_TRUE(d.record().in_contact);
  EXPECT_NEAR(d.record().force_n.z, 1000.0 * 0.002, 1e-6 * 2.0);
}

// A proxy placed this tick has no place among last tick's poses, so no body is swept against it:
// placed just clear of a body moving away, it stays free. Swept, it was caught on the face from
// inside and dragged along, pulling the device (0.05 N more every tick).
TEST(ProxySurface, AProxyPlacedThisTickIsNotSweptByABodyMovingAway) {
  const double k = 1000.0;
  const ContactModel model(test::settings_for({box_mesh({0.03, 0.03, 0.01}, 2)}, {test::finger(0.0, k)}, 0.5, 0.4));
  for (const bool waited : {true, false}) {
    Driver d(model);
    // waiting: the device starts 50 um inside, above the bottom face (z = -0.01), and the box
    // rises off it at 0.1 m/s; placed: place_proxy 50 um below the bottom of the rising box
    const glm::dvec3 device(0.001, 0.0, waited ? -0.01 + 5e-5 : -0.01 + 1e-4 - 5e-5);
    if (!waited) d.tick(glm::dvec3(0.001, 0.0, -0.05));
    for (int i = 0; i < 12; ++i) {
      const double lift = 1e-4 * (waited ? i : i + 1);
      d.poses[0].position_m = {0.0, 0.0, lift};
      if (!waited && i == 0) d.state.place_proxy(0, device);
      ASSERT_EQ(d.tick(device), ContactStatus::ok);
      const ProxyRecord& rec = d.record();
      EXPECT_EQ(rec.waiting_outside, waited && i == 0) << "tick " << i;
      EXPECT_FALSE(rec.in_contact) << "tick " << i;
      EXPECT_EQ(glm::length(rec.force_n), 0.0) << "tick " << i;
    }
  }
}

// After a jump (a reset, a restored state) forget_motion() keeps the jump from being swept: a box
// moved 1 m sideways in one tick would push a free proxy it crosses. And the hash sees the last
// poses, which decide the next tick.
TEST(ProxySurface, AJumpIsNotSweptAfterForgetMotionAndTheHashSeesTheLastPoses) {
  const ContactModel model(test::settings_for({box_mesh({0.03, 0.03, 0.01}, 2)}, {test::finger(0.0, 1000.0)}, 0.5, 0.4));
  const glm::dvec3 device(0.001, 0.0, 0.0);
  for (const bool forget : {false, true}) {
    Driver d(model);
    d.poses[0].position_m = {-1.0, 0.0, 0.0};
    d.tick(device);
    d.tick(device);
    d.poses[0].position_m = {1.0, 0.0, 0.0};  // the jump passes through the proxy
    if (forget) d.state.forget_motion();
    d.tick(device);
    EXPECT_EQ(glm::length(d.record().proxy_point_m - device) > 0.01, !forget) << forget;
  }
  Driver a(model), b(model);
  a.poses[0].position_m = {0.0, 0.0, -0.011};
  b.poses[0].position_m = {1.0, 0.0, 0.0};
  for (int i = 0; i < 2; ++i) {
    a.tick(device);
    b.tick(device);
  }
  EXPECT_NE(a.state.hash(), b.state.hash());  // the same proxies, other last poses
}

// forget_motion() restarts every proxy where it was: a box that jumps onto a free proxy leaves it
// waiting, not held inside (it pulled the device in with -5 N from 5 mm above), and a proxy
// resting on a box that is reset 5 mm down feels no damping across the jump (-5 N with b = 5).
TEST(ProxySurface, ForgetMotionRestartsEveryProxyWhereItWas) {
  const double k = 1000.0;
  const ContactModel model(
      test::settings_for({box_mesh({0.03, 0.03, 0.01}, 2)}, {test::finger(0.0, k, 5.0)}, 0.5, 0.4));
  {
    Driver d(model);
    const glm::dvec3 device(0.001, 0.002, 0.0);
    d.poses[0].position_m = {-1.0, 0.0, 0.0};
    d.tick(device);
    d.tick(device);
    d.poses[0].position_m = {0.0, 0.0, 0.0};  // lands around the proxy
    d.state.forget_motion();
    d.tick(device);
    EXPECT_TRUE(d.record().waiting_outside);
    EXPECT_EQ(d.record().body, 0u);
    for (int i = 1; i <= 15; ++i) d.tick(device + glm::dvec3(0, 0, 0.001 * i));  // out through the top
    EXPECT_FALSE(d.record().waiting_outside);
    EXPECT_FALSE(d.record().in_contact);
    EXPECT_EQ(glm::length(d.record().force_n), 0.0);
  }
  {
    Driver d(model);
    const glm::dvec3 device(0.001, 0.002, 0.01 - 0.002);
    for (int i = 0; i <= 20; ++i) d.tick(device + glm::dvec3(0, 0, 0.012 * (1.0 - i / 20.0)));
    for (int i = 0; i < 5; ++i) d.tick(device);
    ASSERT_TRUE(d.record().in_contact);
    d.poses[0].position_m = {0.0, 0.0, -0.005};  // reset 5 mm down: the device is now 3 mm above
    d.state.forget_motion();
    d.tick(device);
    EXPECT_FALSE(d.record().in_contact);
    EXPECT_EQ(glm::length(d.record().force_n), 0.0);  // no b (x_p jump) / dt
  }
}

TEST(ProxySurface, GrooveOfTwoBodiesHoldsTheProxyOnBothAndSplitsTheReaction) {
  // two plates tilted 45 degrees into a V: the proxy sits in the groove touching both
  TriangleMesh plate = box_mesh({0.05, 0.05, 0.001}, 1);
  const double r = 0.004;
  const ContactModel model(test::settings_for({plate, plate}, {test::finger(r)}));
  Driver d(model);
  const double s = std::sqrt(0.5);
  d.poses[0] = {{-0.05 * s, 0.0, 0.05 * s}, glm::angleAxis(M_PI / 4, glm::dvec3(0, 1, 0))};
  d.poses[1] = {{0.05 * s, 0.0, 0.05 * s}, glm::angleAxis(-M_PI / 4, glm::dvec3(0, 1, 0))};
  for (int i = 0; i <= 40; ++i) d.tick(glm::dvec3(0.0, 0.0, 0.05 - 0.05 * i / 40.0));
  for (int i = 0; i < 5; ++i) d.tick(glm::dvec3(0.0, 0.0, 0.0));
  const ProxyRecord& rec = d.record();
  ASSERT_TRUE(rec.in_contact);
  EXPECT_EQ(rec.constraint_count, 2);
  // symmetric groove: the proxy is on the axis, above the device, the force straight up
  EXPECT_NEAR(rec.proxy_point_m.x, 0.0, 1e-9);
  EXPECT_GT(rec.proxy_point_m.z, 0.0);
  EXPECT_NEAR(rec.force_n.x, 0.0, 1e-6);
  const glm::dvec3 total = d.wrenches[0].force_n + d.wrenches[1].force_n;
  EXPECT_NEAR(glm::length(total + rec.force_n), 0.0, 1e-9);
  EXPECT_NEAR(d.wrenches[0].force_n.z, d.wrenches[1].force_n.z, 1e-6);
  EXPECT_LT(d.wrenches[0].force_n.z, 0.0);
}

TEST(ProxySurface, BadInputIsRefusedWithoutTouchingTheState) {
  const ContactModel model(test::settings_for({test::ground_mesh()}, {test::finger(0.0)}));
  Driver d(model);
  d.tick(glm::dvec3(0, 0, 0.01));
  const std::uint64_t before = d.state.hash();
  EXPECT_EQ(d.tick(glm::dvec3(0, NAN, 0.01)), ContactStatus::bad_input);
  EXPECT_EQ(d.tick(glm::dvec3(0, 0, 0.01), 0.0), ContactStatus::bad_input);
  d.poses[0].orientation = glm::dquat(2.0, 0.0, 0.0, 0.0);
  EXPECT_EQ(d.tick(glm::dvec3(0, 0, 0.01)), ContactStatus::bad_input);
  EXPECT_EQ(d.state.hash(), before);
}

// Each refusal can be put in words that name what is wrong and where, for the log of whoever
// drives the update; good inputs have no explanation.
TEST(ProxySurface, BadInputIsExplainedByName) {
  const ContactModel model(test::settings_for({test::ground_mesh(), test::ground_mesh()},
                                              {test::finger(0.0), test::finger(0.002)}));
  std::vector<BodyPose> poses(2);
  std::vector<BodyWrench> wrenches(2);
  std::vector<glm::dvec3> devices{{0, 0, 0.01}, {0.01, 0, 0.01}};
  ContactState state(model);
  const auto why = [&](double dt = 1e-3) { return explain_bad_input(model, poses, devices, dt, state, wrenches); };
  const auto says = [&](const std::string& text, const char* part) {
    return text.find(part) != std::string::npos ? testing::AssertionSuccess()
                                                 : testing::AssertionFailure() << "\"" << text << "\" lacks \"" << part << "\"";
  };
  EXPECT_EQ(why(), "");
  EXPECT_TRUE(says(why(0.0), "time step 0"));
  EXPECT_TRUE(says(why(NAN), "positive and finite"));
  EXPECT_TRUE(says(why(1.0), "time step 1 s: it must be positive and finite, in seconds, from 1e-06 to 0.1"));
  EXPECT_TRUE(says(why(1e-310), "time step 1e-310 s"));
  EXPECT_EQ(why(0.1), "");
  EXPECT_EQ(why(1e-6), "");
  devices[1].y = INFINITY;
  EXPECT_TRUE(says(why(), "finger 1's device point (0.01, inf, 0.01) is not finite"));
  devices[1].y = 0.0;
  poses[1].orientation = glm::dquat(2.0, 0.0, 0.0, 0.0);
  EXPECT_TRUE(says(why(), "body 1's orientation"));
  EXPECT_TRUE(says(why(), "normalise it"));
  poses[1].orientation = glm::dquat(1.0, 0.0, 0.0, 0.0);
  poses[0].position_m.z = NAN;
  EXPECT_TRUE(says(why(), "body 0's position"));
  poses[0].position_m.z = 0.0;
  EXPECT_EQ(explain_bad_input(model, {poses.data(), 1}, devices, 1e-3, state, wrenches),
            "contact update: 1 body poses for a model of 2 bodies: pass one pose per contact body, in body order");
  EXPECT_EQ(explain_bad_input(model, poses, {devices.data(), 1}, 1e-3, state, wrenches),
            "contact update: 1 device points for a model of 2 fingers: pass one device point per finger, in finger "
            "order");
  EXPECT_EQ(explain_bad_input(model, poses, devices, 1e-3, state, {wrenches.data(), 1}),
            "contact update: room for 1 wrenches for a model of 2 bodies: pass one wrench per contact body");
  // a state made for another model (a scene reloaded, the old state kept) is refused by name
  const ContactModel other(test::settings_for({test::ground_mesh()}, {test::finger(0.0)}));
  ContactState stale(other);
  EXPECT_EQ(update(model, poses, devices, 1e-3, stale, wrenches), ContactStatus::bad_input);
  EXPECT_EQ(explain_bad_input(model, poses, devices, 1e-3, stale, wrenches),
            "contact update: the contact state was made for another model (1 fingers) and the model has 2 fingers "
            "and 2 bodies: make a new ContactState from this model (after a scene reload too)");
  // each explained input is one update() refuses, and the good ones it takes
  EXPECT_EQ(update(model, poses, devices, 1e-3, state, wrenches), ContactStatus::ok);
  EXPECT_EQ(update(model, poses, devices, 0.0, state, wrenches), ContactStatus::bad_input);
  EXPECT_EQ(update(model, poses, devices, 1.0, state, wrenches), ContactStatus::bad_input);
}

TEST(ProxySurface, ModelRejectsBadSettingsByName) {
  auto s = test::settings_for({test::ground_mesh()}, {test::finger(0.0, -5.0)});
  try {
    ContactModel model(s);
    FAIL() << "negative stiffness accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("finger 0: stiffness_n_per_m"), std::string::npos) << e.what();
  }
  auto bad_mesh = test::settings_for({test::ground_mesh()}, {test::finger(0.0)});
  bad_mesh.meshes[0].triangles[3][1] = 99999;
  EXPECT_THROW(ContactModel{bad_mesh}, std::invalid_argument);
  // the same pair twice, in either order: the second would be ignored without a word
  auto twice = test::settings_for({test::ground_mesh()}, {test::finger(0.0)});
  twice.materials.push_back(Material{0.2, 0.1});
  twice.pair_overrides = {FrictionPairOverride{0, 1, FrictionPair{0.5, 0.4}},
                          FrictionPairOverride{1, 0, FrictionPair{0.9, 0.8}}};
  try {
    ContactModel model(twice);
    FAIL() << "a repeated pair override accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "contact model: friction pair override 1 (materials 1 and 0) repeats override 0; keep one entry per pair");
  }
}

TEST(ProxySurface, SameInputsSameBits) {
  const ContactModel model(test::settings_for({sphere_mesh(0.03, 12, 16)}, {test::finger(0.002)}, 0.5, 0.3));
  Driver a(model), b(model);
  for (int i = 0; i < 500; ++i) {
    const double t = i * 1e-3;
    const glm::dvec3 p(0.02 * std::sin(7 * t), 0.015 * std::cos(5 * t), 0.05 - 0.04 * std::min(1.0, t * 4));
    a.tick(p);
    b.tick(p);
  }
  EXPECT_EQ(a.state.hash(), b.state.hash());
  EXPECT_TRUE(a.record().in_contact);
}

}  // namespace
}  // namespace graspsim::contact
