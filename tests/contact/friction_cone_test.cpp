// Harwin & Melder's friction cone on a flat surface: stick, slide on the rim, re-stick.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "contact/friction_cone.hpp"
#include "contact/material.hpp"
#include "helpers.hpp"

namespace graspsim::contact {
namespace {

using test::Driver;

class FrictionCone : public ::testing::TestWithParam<double> {};

TEST_P(FrictionCone, SticksSlidesOnTheRimAndResticksByHysteresis) {
  const double r = GetParam();
  const double k = 1000.0, mu_s = 0.6, mu_d = 0.4, h = 0.6, depth = 0.002;
  FingerSettings f = test::finger(r, k);
  f.hysteresis = h;
  const ContactModel model(test::settings_for({test::ground_mesh()}, {f}, mu_s, mu_d));
  Driver d(model);
  const double z = r - depth;
  d.tick(glm::dvec3(0.0, 0.0, r + 0.001));
  d.tick(glm::dvec3(0.0, 0.0, z));
  const double fn = k * depth;
  const glm::dvec3 dir = glm::normalize(glm::dvec3(1.0, 0.5, 0.0));
  const double step = 1e-5;  // 10 um per tick = 1 cm/s
  double s = 0.0;
  int first_slip = -1;
  int tick = 0;
  const auto check_cone = [&](const ProxyRecord& rec) {
    ASSERT_TRUE(rec.in_contact);
    EXPECT_NEAR(rec.normal_force_n, fn, 1e-6 * fn);
    EXPECT_LE(glm::length(rec.tangential_force_n), mu_s * rec.normal_force_n * (1 + 1e-12)) << "tick " << tick;
  };
  // stick while k s < mu_s F_n, then slide with |F_t| = mu_d F_n
  for (; tick < 300; ++tick) {
    s += step;
    d.tick(glm::dvec3(0.0, 0.0, z) + dir * s);
    const ProxyRecord& rec = d.record();
    check_cone(rec);
    const double ft = glm::length(rec.tangential_force_n);
    if (!rec.slipping) {
      ASSERT_LT(first_slip, 0) << "slipping must last while the device keeps moving";
      EXPECT_NEAR(ft, k * s, 1e-9 * k * s);
      EXPECT_LE(k * s, mu_s * fn * (1 + 1e-12));
    } else {
      if (first_slip < 0) {
        first_slip = tick;
        EXPECT_GT(k * s, mu_s * fn * (1 - 1e-9));
        EXPECT_LE(k * (s - step), mu_s * fn * (1 + 1e-9));
      }
      EXPECT_NEAR(ft, mu_d * fn, 1e-6 * mu_d * fn) << "tick " << tick;
      // the tangential force points back along the motion
      EXPECT_NEAR(glm::dot(rec.tangential_force_n, dir), -ft, 1e-9);
    }
  }
  ASSERT_GT(first_slip, 0);
  // the device stops: the proxy stays on the rim, no creep, still mu_d F_n
  const glm::dvec3 held = d.record().proxy_point_m;
  for (int i = 0; i < 100; ++i, ++tick) {
    d.tick(glm::dvec3(0.0, 0.0, z) + dir * s);
    check_cone(d.record());
    EXPECT_EQ(d.record().proxy_point_m, held);
    EXPECT_NEAR(glm::length(d.record().tangential_force_n), mu_d * fn, 1e-6 * mu_d * fn);
  }
  // easing back re-sticks once theta < h atan(mu_d), i.e. |x_p - g| < d tan(h atan(mu_d))
  const double restick_offset = depth * std::tan(h * std::atan(mu_d));
  const double rim = mu_d * depth;
  bool restuck = false;
  for (int i = 0; i < 200 && !restuck; ++i, ++tick) {
    s -= step;
    d.tick(glm::dvec3(0.0, 0.0, z) + dir * s);
    const ProxyRecord& rec = d.record();
    check_cone(rec);
    const double offset = rim - (i + 1) * step;  // the proxy does not move while inside the cone
    EXPECT_EQ(rec.proxy_point_m, held);
    if (!rec.slipping) {
      restuck = true;
      EXPECT_LT(offset, restick_offset + 1e-12);
      EXPECT_GE(offset + step, restick_offset - 1e-12);
    } else {
      EXPECT_GE(offset, restick_offset - 1e-12);
    }
  }
  EXPECT_TRUE(restuck);
  // stuck again: the static cone holds until k |x_p - g| > mu_s F_n
  for (int i = 0; i < 60; ++i, ++tick) {
    s += step;
    d.tick(glm::dvec3(0.0, 0.0, z) + dir * s);
    check_cone(d.record());
  }
}

INSTANTIATE_TEST_SUITE_P(PointAndFinger, FrictionCone, ::testing::Values(0.0, 0.006));

TEST(FrictionConeRule, AlwaysSlipsWhenDynamicExceedsStatic) {
  const FrictionConeStep s = friction_cone_step({0.001, 0, 0}, {0, 0, 0}, 0.002, {0.3, 0.5}, 0.6, false, true);
  EXPECT_TRUE(s.slipping);
  EXPECT_NEAR(s.target.x, 0.001, 1e-15);  // inside the mu_d cone (0.001 / 0.002 < 0.5): no move
}

TEST(Materials, GeometricMeanUnlessOverridden) {
  const std::vector<Material> mats{{0.81, 0.64}, {0.25, 0.16}, {0.0, 0.0}};
  const std::vector<FrictionPairOverride> ov{{2, 1, {0.7, 0.6}}};
  const FrictionPair p01 = combine_friction(mats, ov, 0, 1);
  EXPECT_DOUBLE_EQ(p01.static_friction, std::sqrt(0.81 * 0.25));
  EXPECT_DOUBLE_EQ(p01.dynamic_friction, std::sqrt(0.64 * 0.16));
  EXPECT_DOUBLE_EQ(combine_friction(mats, ov, 0, 0).static_friction, 0.81);
  EXPECT_DOUBLE_EQ(combine_friction(mats, ov, 0, 2).static_friction, 0.0);
  EXPECT_DOUBLE_EQ(combine_friction(mats, ov, 1, 2).static_friction, 0.7);
}

}  // namespace
}  // namespace graspsim::contact

namespace graspsim::contact {
namespace {

// Sliding around the equator of a coarse (960-triangle) sphere: across every facet edge the
// proxy keeps up with the device and stays inside the cone, on its rim most of the time.
class FacetedSliding : public ::testing::TestWithParam<double> {};

TEST_P(FacetedSliding, StaysInsideTheConeAndOnItsRim) {
  const double r = GetParam(), mu = 0.3, R = 0.05;
  const ContactModel model(test::settings_for({sphere_mesh(R, 16, 32)}, {test::finger(r, 1000.0)}, mu, mu));
  test::Driver d(model);
  const double orbit = R + r - 0.002;
  const auto device = [&](int tick) {
    const double phi = 1e-4 * tick / orbit;  // 0.1 m/s
    return glm::dvec3(orbit * std::cos(0.013) * std::cos(phi), orbit * std::cos(0.013) * std::sin(phi),
                      orbit * std::sin(0.013));
  };
  d.state.place_proxy(0, device(0) * ((R + r + 0.005) / orbit));
  int on_rim = 0, counted = 0;
  for (int i = 0; i < 4000; ++i) {  // 0.4 m: more than a full turn
    d.tick(device(i));
    const ProxyRecord& rec = d.record();
    if (i < 20) continue;
    ASSERT_TRUE(rec.in_contact) << "tick " << i;
    const double ratio = glm::length(rec.tangential_force_n) / rec.normal_force_n;
    ASSERT_LE(ratio, mu * (1 + 1e-9)) << "tick " << i << " path " << rec.path_length << " planes " << rec.constraint_count;
    ++counted;
    on_rim += std::abs(ratio - mu) < 1e-6 * mu ? 1 : 0;
  }
  EXPECT_GT(on_rim, counted * 9 / 10);
  test::print_state_hash(r == 0.0 ? "faceted sliding, point" : "faceted sliding, finger", d.state.hash());
}

INSTANTIATE_TEST_SUITE_P(PointAndFinger, FacetedSliding, ::testing::Values(0.0, 0.005));

}  // namespace
}  // namespace graspsim::contact

// What a contact passes of the coupling force: pushing only, and at most mu F_n across.
namespace graspsim::contact {
namespace {

TEST(LimitToCone, PushesOnlyAndRubsAtMostMuTimesTheNormalForce) {
  const glm::dvec3 n(0.0, 0.0, 1.0);
  // inside the cone: unchanged, to the bit
  EXPECT_EQ(limit_to_cone({0.3, -0.4, 1.0}, n, 0.8), glm::dvec3(0.3, -0.4, 1.0));
  // beyond it: onto the rim, its direction across the normal kept: |F_t| = 0.8 * 2 exactly
  const glm::dvec3 rim = limit_to_cone({3.0, 4.0, 2.0}, n, 0.8);
  EXPECT_DOUBLE_EQ(rim.z, 2.0);
  EXPECT_NEAR(std::hypot(rim.x, rim.y), 1.6, 1e-15);
  EXPECT_NEAR(rim.x / rim.y, 0.75, 1e-15);
  // a damper pulling harder than the spring pushes: the surface lets go, nothing is passed
  EXPECT_EQ(limit_to_cone({0.1, 0.0, -0.2}, n, 0.8), glm::dvec3(0.0));
  EXPECT_EQ(limit_to_cone({0.1, 0.0, 0.0}, n, 0.8), glm::dvec3(0.0));
  // a frictionless contact passes the normal part only
  EXPECT_EQ(limit_to_cone({0.5, 0.5, 1.0}, n, 0.0), glm::dvec3(0.0, 0.0, 1.0));
}

TEST(ConeExcess, WhatTheClampTakesOffTheTangentialPart) {
  const glm::dvec3 n(0.0, 0.0, 1.0);
  EXPECT_EQ(cone_excess({0.3, -0.4, 1.0}, n, 0.8), 0.0);             // inside: nothing
  EXPECT_NEAR(cone_excess({3.0, 4.0, 2.0}, n, 0.8), 5.0 - 1.6, 1e-15);  // |F_t| 5 on a rim of 1.6
  EXPECT_NEAR(cone_excess({0.1, 0.0, -0.2}, n, 0.8), 0.1, 1e-15);     // a pull: all of |F_t|
  EXPECT_NEAR(cone_excess({0.5, 0.5, 1.0}, n, 0.0), std::sqrt(0.5), 1e-15);  // frictionless
  // the clamped force plus the excess along its tangential direction is the force's |F_t|
  const glm::dvec3 f(3.0, 4.0, 2.0), rim = limit_to_cone(f, n, 0.8);
  EXPECT_NEAR(std::hypot(rim.x, rim.y) + cone_excess(f, n, 0.8), 5.0, 1e-15);
}

}  // namespace
}  // namespace graspsim::contact
