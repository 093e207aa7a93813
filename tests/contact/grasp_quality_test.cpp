// Grasp quality (contact/grasp_quality.hpp) against the closed form of two antipodal soft
// fingers on a sphere, an independent vertex enumeration for a symmetric tripod, invariance to
// moving the whole grasp, and zero for grasps that cannot resist every wrench.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "contact/grasp_quality.hpp"

namespace graspsim::contact {
namespace {

constexpr double kR = 0.03;  // sphere radius, m

// Two fingers pushing on a sphere of radius R at +-R x (outward normals +-x).
std::vector<GraspContact> antipodal(double mu, double gamma_m) {
  return {{.point_m = {kR, 0, 0}, .normal = {1, 0, 0}, .mu = mu, .torsion_m = gamma_m},
          {.point_m = {-kR, 0, 0}, .normal = {-1, 0, 0}, .mu = mu, .torsion_m = gamma_m}};
}

// Closed form for the antipodal pair, torques over rho = R. In the coordinates (f_x, tau_x, P, Q)
// the first contact's edges are (-1, 0, mu sqrt2 (cos, sin), 0), the second's (1, 0, 0, mu sqrt2
// (cos, sin)), P and Q two orthogonal planes of the transverse force and torque; the torsion adds
// (-+1, +-g, 0, 0) with g = gamma / R. epsilon = 1 / max |u| over the polar body {u : u.w <= 1},
// whose farthest point has the transverse parts between two edges: k = mu sqrt2 cos(pi / m).
// L1: the vertices are a = 0 with P = Q = 1/k, |b| = 1/g, or a = +-1 with P or Q = 2/k.
double antipodal_l1(double mu, double gamma_m, int m) {
  const double k = mu * std::numbers::sqrt2 * std::cos(std::numbers::pi / m), g = gamma_m / kR;
  return 1.0 / std::sqrt(std::max(2.0 / (k * k) + 1.0 / (g * g), 1.0 + 4.0 / (k * k)));
}
// L-infinity (each set with the origin): the support is the sum of the two contacts', the f_x
// terms cancel, and the polar body's farthest vertex is a = 1, P = 1/k (|u|^2 = 1 + 1/k^2) or
// a = 1/2, P = 1/(2k), Q = 1/(2k), |b| = 1/(2g) (1/4 + 1/(2k^2) + 1/(4g^2)).
double antipodal_linf(double mu, double gamma_m, int m) {
  const double k = mu * std::numbers::sqrt2 * std::cos(std::numbers::pi / m), g = gamma_m / kR;
  return 1.0 / std::sqrt(std::max(1.0 + 1.0 / (k * k), 0.25 + 0.5 / (k * k) + 0.25 / (g * g)));
}

GraspObject sphere_at_origin() { return {.centre_of_mass_m = glm::dvec3(0.0), .characteristic_length_m = kR}; }

TEST(GraspQuality, AntipodalSoftFingersMatchTheClosedForm) {
  // gamma small (the torsion limits) and large (the transverse cone limits): both branches
  for (const double gamma : {0.2 * kR, 1.0 * kR}) {
    for (const int m : {4, 8}) {
      const GraspQuality q = grasp_quality(antipodal(0.5, gamma), sphere_at_origin(), {.cone_edges = m});
      EXPECT_NEAR(q.epsilon_l1, antipodal_l1(0.5, gamma, m), 1e-6) << "gamma " << gamma << " m " << m;
      EXPECT_NEAR(q.epsilon_linf, antipodal_linf(0.5, gamma, m), 1e-6) << "gamma " << gamma << " m " << m;
      EXPECT_GT(q.volume_l1, 0.0);
    }
  }
}

TEST(GraspQuality, AntipodalWithoutTorsionCannotResistATwist) {
  // point contacts on one line: the torque about that line is unresisted
  const GraspQuality q = grasp_quality(antipodal(0.5, 0.0), sphere_at_origin(), {.cone_edges = 4});
  EXPECT_EQ(q.epsilon_l1, 0.0);
  EXPECT_EQ(q.epsilon_linf, 0.0);
}

TEST(GraspQuality, FrictionlessAndSingleContactsScoreZero) {
  const GraspQuality frictionless = grasp_quality(antipodal(0.0, 0.01), sphere_at_origin(), {.cone_edges = 4});
  EXPECT_EQ(frictionless.epsilon_l1, 0.0);
  EXPECT_EQ(frictionless.epsilon_linf, 0.0);
  EXPECT_EQ(frictionless.volume_l1, 0.0);
  const std::vector<GraspContact> one = {antipodal(0.5, 0.01)[0]};
  const GraspQuality single = grasp_quality(one, sphere_at_origin(), {.cone_edges = 4});
  EXPECT_EQ(single.epsilon_l1, 0.0);
  EXPECT_EQ(single.epsilon_linf, 0.0);
}

// Three point contacts with friction at 120 degrees on the sphere's equator.
std::vector<GraspContact> tripod(double mu) {
  std::vector<GraspContact> out;
  for (int i = 0; i < 3; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 3.0 + 0.3;
    const glm::dvec3 n(std::cos(a), std::sin(a), 0.0);
    out.push_back({.point_m = kR * n, .normal = n, .mu = mu});
  }
  return out;
}

// 1 / (the farthest vertex of the polar body {u : u.w_i <= 1}), by enumerating every 6 of the
// primitive wrenches as the vertex's tight constraints: no hull involved.
double polar_epsilon(const std::vector<double>& w) {
  const std::size_t n = w.size() / 6;
  double farthest = 0.0;
  std::array<std::size_t, 6> pick{};
  const auto solve = [&](std::array<double, 36> a, std::array<double, 6> b, std::array<double, 6>& u) {
    for (int c = 0; c < 6; ++c) {
      int p = c;
      for (int r = c + 1; r < 6; ++r)
        if (std::abs(a[r * 6 + c]) > std::abs(a[p * 6 + c])) p = r;
      if (std::abs(a[p * 6 + c]) < 1e-12) return false;
      for (int k = 0; k < 6; ++k) std::swap(a[c * 6 + k], a[p * 6 + k]);
      std::swap(b[c], b[p]);
      for (int r = 0; r < 6; ++r) {
        if (r == c) continue;
        const double f = a[r * 6 + c] / a[c * 6 + c];
        for (int k = 0; k < 6; ++k) a[r * 6 + k] -= f * a[c * 6 + k];
        b[r] -= f * b[c];
      }
    }
    for (int c = 0; c < 6; ++c) u[c] = b[c] / a[c * 6 + c];
    return true;
  };
  const auto recurse = [&](auto&& self, std::size_t depth, std::size_t from) -> void {
    if (depth == 6) {
      std::array<double, 36> a{};
      std::array<double, 6> b{}, u{};
      for (std::size_t r = 0; r < 6; ++r) {
        for (std::size_t c = 0; c < 6; ++c) a[r * 6 + c] = w[pick[r] * 6 + c];
        b[r] = 1.0;
      }
      if (!solve(a, b, u)) return;
      for (std::size_t j = 0; j < n; ++j) {
        double d = 0.0;
        for (std::size_t c = 0; c < 6; ++c) d += u[c] * w[j * 6 + c];
        if (d > 1.0 + 1e-9) return;
      }
      double len = 0.0;
      for (const double x : u) len += x * x;
      farthest = std::max(farthest, std::sqrt(len));
      return;
    }
    for (std::size_t i = from; i < n; ++i) {
      pick[depth] = i;
      self(self, depth + 1, i + 1);
    }
  };
  recurse(recurse, 0, 0);
  return farthest > 0.0 ? 1.0 / farthest : 0.0;
}

TEST(GraspQuality, SymmetricTripodMatchesThePolarBodysFarthestVertex) {
  const GraspObject object = sphere_at_origin();
  for (const int m : {4, 6}) {
    const std::vector<GraspContact> c = tripod(0.6);
    std::vector<double> w;
    for (const GraspContact& g : c) {
      std::vector<double> p(primitive_count(g, m) * 6);
      primitive_wrenches(g, object, m, p);
      w.insert(w.end(), p.begin(), p.end());
    }
    const double expected = polar_epsilon(w);
    ASSERT_GT(expected, 0.01);
    // (the L1 form alone: the L-infinity form's 343-point hull is the slow part)
    EXPECT_NEAR(grasp_quality(c, object, {.cone_edges = m, .max_minkowski_points = 0}).epsilon_l1, expected, 1e-6) << "m " << m;
  }
}

// The grasp moved as a whole: every point and normal, the centre of mass and the object's frame.
std::vector<GraspContact> moved(std::vector<GraspContact> c, const glm::dquat& q, const glm::dvec3& t) {
  for (GraspContact& g : c) {
    g.point_m = q * g.point_m + t;
    g.normal = q * g.normal;
  }
  return c;
}

TEST(GraspQuality, TurningOrTranslatingTheWholeGraspChangesNothing) {
  const glm::dquat q = glm::angleAxis(1.1, glm::normalize(glm::dvec3(0.3, -0.5, 0.8)));
  const glm::dvec3 t(0.4, -1.2, 0.7);
  for (const std::vector<GraspContact>& c : {antipodal(0.4, 0.3 * kR), tripod(0.6)}) {
    // 6 edges: not a multiple of 4, so the pyramids' phase about each normal matters
    // (the L-infinity form for the soft pair's 81 points; the tripod's 343 would take seconds)
    const GraspQualitySettings settings{.cone_edges = 6, .max_minkowski_points = 100};
    const GraspQuality a = grasp_quality(c, sphere_at_origin(), settings);
    ASSERT_GT(a.epsilon_l1, 0.01);
    const GraspObject turned{.centre_of_mass_m = t, .orientation = q, .characteristic_length_m = kR};
    const GraspQuality b = grasp_quality(moved(c, q, t), turned, settings);
    EXPECT_NEAR(b.epsilon_l1, a.epsilon_l1, 1e-9);
    EXPECT_EQ(a.linf_too_large, c.size() == 3);
    if (!a.linf_too_large) {
      EXPECT_NEAR(b.epsilon_linf, a.epsilon_linf, 1e-9);
    }
    EXPECT_NEAR(b.volume_l1, a.volume_l1, 1e-9 * a.volume_l1);
  }
}

TEST(GraspQuality, ScalingTheGraspWithItsLengthChangesNothing) {
  // every point and the characteristic length doubled: the torques over rho are the same
  std::vector<GraspContact> c = tripod(0.6);
  const GraspQuality a = grasp_quality(c, sphere_at_origin(), {.cone_edges = 4});
  for (GraspContact& g : c) g.point_m *= 2.0;
  const GraspQuality b = grasp_quality(c, {.centre_of_mass_m = glm::dvec3(0.0), .characteristic_length_m = 2.0 * kR}, {.cone_edges = 4});
  EXPECT_NEAR(b.epsilon_l1, a.epsilon_l1, 1e-12);
  EXPECT_NEAR(b.epsilon_linf, a.epsilon_linf, 1e-12);
}

TEST(GraspQuality, MoreFrictionNeverLowersEpsilon) {
  // the cones only widen: each hull holds the one before it. Over a range of mu and both grasps.
  for (const bool soft : {false, true}) {
    double last_l1 = 0.0, last_linf = 0.0;
    for (double mu = 0.1; mu <= 1.5; mu += 0.2) {
      std::vector<GraspContact> c = tripod(mu);
      if (soft) c = antipodal(mu, 0.3 * kR);
      // (the L-infinity form for the soft pair's 49 points, not the tripod's 125: seconds each)
      const GraspQuality q = grasp_quality(c, sphere_at_origin(), {.cone_edges = 4, .max_minkowski_points = 100});
      EXPECT_GE(q.epsilon_l1, last_l1 - 1e-12) << "mu " << mu;
      if (soft) {
        EXPECT_GE(q.epsilon_linf, last_linf - 1e-12) << "mu " << mu;
        EXPECT_GE(q.epsilon_linf, q.epsilon_l1 - 1e-12) << "the L1 set lies inside the L-infinity set";
      }
      last_l1 = q.epsilon_l1;
      last_linf = q.epsilon_linf;
    }
    EXPECT_GT(last_l1, 0.05);
  }
}

TEST(GraspQuality, TooLargeAMinkowskiSumIsNotEvaluated) {
  std::vector<GraspContact> c = tripod(0.6);
  const GraspQuality q = grasp_quality(c, sphere_at_origin(), {.cone_edges = 8, .max_minkowski_points = 500});
  EXPECT_EQ(minkowski_point_count(c, 8), 729u);  // (8 + 1)^3
  EXPECT_TRUE(q.linf_too_large);
  EXPECT_TRUE(std::isnan(q.epsilon_linf));
  EXPECT_GT(q.epsilon_l1, 0.0);
}

// The whole hand's segments join the haptic fingers as point contacts with friction (no torsion:
// hard fingers, scenes/session/grasp_columns.hpp). A segment pressing where the first soft finger
// does, with more friction (mu_s > mu), widens that contact's cone: the first contact's edge
// constraints on the polar body, -a + h(P1) <= 1, become the segment's (same normal, so the same
// edge directions), the torsion's g |b| <= 1 - |a| stay. With K = mu sqrt2 cos(pi / m) per cone,
// |u|^2 = a^2 + (1 + a)^2 / K_s^2 + (1 - a)^2 / K^2 + (1 - |a|)^2 / g^2, convex on each half of
// [-1, 1]: its largest value is at a = -1, 0 or 1.
double pair_and_segment_l1(double mu, double gamma_m, double mu_segment, int m) {
  const double c = std::numbers::sqrt2 * std::cos(std::numbers::pi / m);
  const double k = mu * c, ks = std::max(mu, mu_segment) * c, g = gamma_m / kR;
  return 1.0 / std::sqrt(std::max({1.0 + 4.0 / (k * k), 1.0 / (k * k) + 1.0 / (ks * ks) + 1.0 / (g * g), 1.0 + 4.0 / (ks * ks)}));
}

std::vector<GraspContact> with(std::vector<GraspContact> c, const GraspContact& more) {
  c.push_back(more);
  return c;
}

TEST(GraspQuality, TwoSoftFingersAndASegmentMatchTheClosedForm) {
  for (const int m : {4, 8, 16}) {
    for (const double mu_segment : {0.8, 1.2}) {
      const GraspContact segment{.point_m = {kR, 0, 0}, .normal = {1, 0, 0}, .mu = mu_segment};
      const GraspQuality q =
          grasp_quality(with(antipodal(0.5, 0.2 * kR), segment), sphere_at_origin(), {.cone_edges = m, .max_minkowski_points = 0});
      EXPECT_NEAR(q.epsilon_l1, pair_and_segment_l1(0.5, 0.2 * kR, mu_segment, m), 1e-6) << "m " << m << " mu " << mu_segment;
      // and it grew: the torsion branch of the pair alone, 2 / K^2 + 1 / g^2, lost 1 / K^2 - 1 / K_s^2
      EXPECT_GT(q.epsilon_l1, antipodal_l1(0.5, 0.2 * kR, m) + 1e-3) << "m " << m;
    }
  }
}

TEST(GraspQuality, ASegmentContactNeverLowersEpsilon) {
  // A palm under the ball, a phalanx over it and one on a flank, added one by one to the soft
  // pair: each hull holds the one before. The palm alone leaves epsilon as it was (the pair's
  // farthest polar vertices come in mirror pairs, and one contact cuts only some of them); palm
  // and phalanx together resist the twist about the pair's axis by their friction and raise it
  // strictly, checked against the polar body's farthest vertex.
  const GraspObject object = sphere_at_origin();
  const glm::dvec3 flank = glm::normalize(glm::dvec3(0.3, -1, -0.4));
  const std::vector<GraspContact> segments = {{.point_m = {0, 0, -kR}, .normal = {0, 0, -1}, .mu = 0.6},
                                              {.point_m = {0, 0, kR}, .normal = {0, 0, 1}, .mu = 0.6},
                                              {.point_m = kR * flank, .normal = flank, .mu = 0.6}};
  std::vector<GraspContact> c = antipodal(0.5, 0.2 * kR);
  double last = grasp_quality(c, object, {.cone_edges = 4, .max_minkowski_points = 0}).epsilon_l1;
  ASSERT_NEAR(last, antipodal_l1(0.5, 0.2 * kR, 4), 1e-6);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    c.push_back(segments[i]);
    const double now = grasp_quality(c, object, {.cone_edges = 4, .max_minkowski_points = 0}).epsilon_l1;
    EXPECT_GE(now, last - 1e-12) << "segment " << i;
    if (i == 1) {
      EXPECT_GT(now, last + 0.1) << "palm and phalanx";
      std::vector<double> w;
      for (const GraspContact& g : c) {
        std::vector<double> p(primitive_count(g, 4) * 6);
        primitive_wrenches(g, object, 4, p);
        w.insert(w.end(), p.begin(), p.end());
      }
      EXPECT_NEAR(now, polar_epsilon(w), 1e-6);
    }
    last = now;
  }
}

TEST(GraspQuality, TurningTheWholeHandsGraspChangesNothing) {
  const glm::dquat q = glm::angleAxis(-2.3, glm::normalize(glm::dvec3(-0.7, 0.2, 0.5)));
  const glm::dvec3 t(-0.3, 0.8, 0.25);
  const std::vector<GraspContact> c = with(antipodal(0.5, 0.2 * kR), {.point_m = {0, 0, -kR}, .normal = {0, 0, -1}, .mu = 0.6});
  const GraspQualitySettings settings{.cone_edges = 6, .max_minkowski_points = 0};
  const GraspQuality a = grasp_quality(c, sphere_at_origin(), settings);
  ASSERT_GT(a.epsilon_l1, 0.05);
  const GraspQuality b = grasp_quality(moved(c, q, t), {.centre_of_mass_m = t, .orientation = q, .characteristic_length_m = kR}, settings);
  EXPECT_NEAR(b.epsilon_l1, a.epsilon_l1, 1e-9);
  EXPECT_NEAR(b.volume_l1, a.volume_l1, 1e-9 * a.volume_l1);
}

TEST(GraspQuality, BadSettingsAreRefused) {
  EXPECT_THROW(grasp_quality(tripod(0.5), sphere_at_origin(), {.cone_edges = 2}), std::invalid_argument);
  EXPECT_THROW(grasp_quality(tripod(0.5), {.characteristic_length_m = 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace graspsim::contact
