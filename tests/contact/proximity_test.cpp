// The Embree proximity world against exact answers on instanced, moved bodies.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "contact/primitive_meshes.hpp"
#include "contact/proximity.hpp"
#include "contact/triangle_queries.hpp"

namespace graspsim::contact {
namespace {

// Two unit-ish boxes sharing one mesh, a sphere, at rotated, translated poses.
struct World {
  ProximityModel model{{box_mesh({0.05, 0.03, 0.02}, 3), sphere_mesh(0.04, 16, 24)}, {0, kNoMesh, 1, 0}};
  ProximityScene scene{model};
  std::vector<BodyPose> poses{
      {{0.0, 0.0, 0.0}, glm::angleAxis(0.3, glm::normalize(glm::dvec3(1, 2, 3)))},
      {{9.0, 9.0, 9.0}, {1, 0, 0, 0}},
      {{0.2, 0.0, 0.05}, glm::angleAxis(-1.1, glm::normalize(glm::dvec3(0, 1, 1)))},
      {{-0.15, 0.1, 0.0}, glm::angleAxis(2.0, glm::dvec3(0, 0, 1))}};
  World() { scene.set_poses(poses); }

  // brute force over every triangle of every body
  double exact_distance(const glm::dvec3& p, std::uint32_t& body_out) const {
    double best = 1e300;
    for (std::uint32_t b = 0; b < poses.size(); ++b) {
      const TriangleMesh* mesh = model.body_mesh(b);
      if (mesh == nullptr) continue;
      const glm::dvec3 q = to_body(poses[b], p);
      for (std::uint32_t t = 0; t < mesh->triangles.size(); ++t) {
        glm::dvec3 a, bb, c;
        model.triangle_in_body(b, t, a, bb, c);
        const double d = glm::length(q - closest_point_on_triangle(q, a, bb, c).point);
        if (d < best) {
          best = d;
          body_out = b;
        }
      }
    }
    return best;
  }
};

TEST(Proximity, ClosestPointMatchesBruteForce) {
  World w;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.25, 0.3);
  for (int i = 0; i < 300; ++i) {
    const glm::dvec3 p(u(rng), u(rng), u(rng) * 0.5);
    std::uint32_t body = kNoBody;
    const double exact = w.exact_distance(p, body);
    const CastHit hit = w.scene.closest_point(p, 1.0);
    ASSERT_TRUE(hit.hit());
    EXPECT_NEAR(glm::length(hit.point_m - p), exact, 1e-12);
  }
}

TEST(Proximity, GatherFindsExactlyTheTrianglesNearASegment) {
  World w;
  const glm::dvec3 a(0.04, 0.0, 0.03), b(0.06, 0.01, 0.0);
  const double radius = 0.01;
  ASSERT_TRUE(w.scene.gather(a, b, radius));
  std::size_t expected = 0;
  for (std::uint32_t body = 0; body < w.poses.size(); ++body) {
    const TriangleMesh* mesh = w.model.body_mesh(body);
    if (mesh == nullptr) continue;
    for (std::uint32_t t = 0; t < mesh->triangles.size(); ++t) {
      glm::dvec3 p, q, r;
      w.model.triangle_in_body(body, t, p, q, r);
      const double d = segment_triangle_distance(to_body(w.poses[body], a), to_body(w.poses[body], b), p, q, r);
      if (d <= radius) ++expected;
    }
  }
  EXPECT_GT(expected, 0u);
  EXPECT_EQ(w.scene.gathered().size(), expected);
  const auto got = w.scene.gathered();
  for (std::size_t i = 1; i < got.size(); ++i) {
    EXPECT_TRUE(got[i - 1].body < got[i].body || (got[i - 1].body == got[i].body && got[i - 1].triangle < got[i].triangle));
  }
}

// The gather's disc prefilter (face plane + bounding radius) must reject nothing the exact test
// keeps: on a fine sphere, swept-finger segments grazing the surface at about r (the band where
// the bound is tightest) gather exactly the brute-force set, in (body, triangle) order, each
// triangle once (Embree's spatial splits put one triangle in several leaves).
TEST(Proximity, GatherNearACurvedSurfaceMatchesBruteForce) {
  const double sphere_r = 0.05;
  const double radius = 0.005;
  ProximityModel model{{sphere_mesh(sphere_r, 60, 120)}, {0}};
  ProximityScene scene{model};
  const std::vector<BodyPose> poses{{{0.01, -0.02, 0.003}, glm::angleAxis(0.7, glm::normalize(glm::dvec3(1, -2, 1)))}};
  scene.set_poses(poses);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::size_t total = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const glm::dvec3 dir = glm::normalize(glm::dvec3(uni(rng), uni(rng), uni(rng)));
    const glm::dvec3 a_body = dir * (sphere_r + radius + 2e-4 * uni(rng));
    const glm::dvec3 step = trial % 4 == 0 ? glm::dvec3(0.0)
                                           : glm::dvec3(uni(rng), uni(rng), uni(rng)) * (1e-4 * (trial % 4));
    const glm::dvec3 a = to_world(poses[0], a_body);
    const glm::dvec3 b = to_world(poses[0], a_body + step);
    ASSERT_TRUE(scene.gather(a, b, radius));
    std::vector<std::uint32_t> expected;
    const TriangleMesh* mesh = model.body_mesh(0);
    for (std::uint32_t t = 0; t < mesh->triangles.size(); ++t) {
      glm::dvec3 p, q, r;
      model.triangle_in_body(0, t, p, q, r);
      const glm::dvec3 pa = to_body(poses[0], a), pb = to_body(poses[0], b);
      const double d = pa == pb ? glm::length(pa - closest_point_on_triangle(pa, p, q, r).point)
                                : segment_triangle_distance(pa, pb, p, q, r);
      if (d <= radius) expected.push_back(t);
    }
    const auto got = scene.gathered();
    ASSERT_EQ(got.size(), expected.size()) << "trial " << trial;
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].triangle, expected[i]) << "trial " << trial;
    total += got.size();
  }
  EXPECT_GT(total, 40u);  // the segments really graze the surface
}

// The boxes and the faceted sphere are closed and convex: a point is inside exactly when it lies
// below every face's plane. inside_body() (ray parity) agrees on random points around them,
// except within 1e-6 m of a face, which may go either way. An open surface has no inside.
TEST(Proximity, InsideBodyAgreesWithTheFacePlanesOfConvexBodies) {
  World w;
  EXPECT_TRUE(w.model.closed(0));
  EXPECT_TRUE(w.model.closed(1));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int inside = 0, checked = 0;
  for (int i = 0; i < 3000; ++i) {
    const std::uint32_t near_body = std::array<std::uint32_t, 3>{0, 2, 3}[i % 3];
    const glm::dvec3 p = w.poses[near_body].position_m + glm::dvec3(u(rng), u(rng), u(rng)) * 0.06;
    std::uint32_t expected = kNoBody;
    bool clear = true;
    for (std::uint32_t b = 0; b < w.poses.size() && expected == kNoBody; ++b) {
      const TriangleMesh* mesh = w.model.body_mesh(b);
      if (mesh == nullptr) continue;
      const glm::dvec3 q = to_body(w.poses[b], p);
      double highest = -1e300;
      for (std::uint32_t t = 0; t < mesh->triangles.size(); ++t) {
        glm::dvec3 a, bb, c;
        w.model.triangle_in_body(b, t, a, bb, c);
        highest = std::max(highest, glm::dot(glm::normalize(glm::cross(bb - a, c - a)), q - a));
      }
      if (std::abs(highest) < 1e-6) clear = false;
      if (highest < 0.0) expected = b;
    }
    if (!clear) continue;
    ++checked;
    inside += expected != kNoBody;
    ASSERT_EQ(w.scene.inside_body(p), expected) << "point " << i;
  }
  EXPECT_GT(inside, 300);
  EXPECT_GT(checked, 2900);
  // one open square: never inside, on either side
  TriangleMesh square;
  square.vertices_m = {{-0.1, -0.1, 0.0}, {0.1, -0.1, 0.0}, {0.1, 0.1, 0.0}, {-0.1, 0.1, 0.0}};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  const ProximityModel open_model({square}, {0});
  ProximityScene open_scene(open_model);
  EXPECT_FALSE(open_model.closed(0));
  EXPECT_EQ(open_scene.inside_body({0.0, 0.0, -0.01}), kNoBody);
  EXPECT_EQ(open_scene.inside_body({0.0, 0.0, 0.01}), kNoBody);
}

TEST(Proximity, SegmentCastHitsTheMovedBoxFace) {
  World w;
  // straight down onto the sphere body at (0.2, 0, 0.05), radius 0.04 (vertex at the pole is
  // rotated away, so the hit is on a facet slightly inside the sphere)
  const CastHit hit = w.scene.segment_cast({0.2, 0.0, 0.2}, {0.2, 0.0, -0.2});
  ASSERT_TRUE(hit.hit());
  EXPECT_EQ(hit.body, 2u);
  EXPECT_LE(hit.point_m.z, 0.05 + 0.04 + 1e-12);
  EXPECT_GT(hit.point_m.z, 0.05 + 0.04 * std::cos(M_PI / 16) - 1e-9);
  EXPECT_GT(hit.normal.z, 0.9);
}

TEST(Proximity, SphereCastStopsAtTheRadius) {
  World w;
  // a sphere of radius 5 mm falling onto the box body 3, whose top is z = 0.02 in its frame
  const double r = 0.005;
  const CastHit hit = w.scene.sphere_cast({.start_m = {-0.15, 0.1, 0.2}, .end_m = {-0.15, 0.1, -0.2}, .radius_m = r});
  ASSERT_TRUE(hit.hit());
  EXPECT_EQ(hit.body, 3u);
  const glm::dvec3 centre = glm::dvec3(-0.15, 0.1, 0.2) + glm::dvec3(0, 0, -0.4) * hit.fraction;
  EXPECT_NEAR(centre.z, 0.02 + r, 1e-12);
  EXPECT_NEAR(hit.normal.z, 1.0, 1e-12);
}

// only_body: that body alone is swept or searched, whichever bodies lie nearer; a body without
// a mesh, or past the last, has nothing to hit.
TEST(Proximity, OnlyBodyQueriesSeeThatBodyAlone) {
  World w;
  // a line through the box body 3 at (-0.15, 0.1, 0) and the sphere body 2 at (0.2, 0, 0.05)
  const glm::dvec3 p3(-0.15, 0.1, 0.0), p2(0.2, 0.0, 0.05);
  const SphereCast all{.start_m = p3 - 0.5 * (p2 - p3), .end_m = p2 + 0.5 * (p2 - p3), .radius_m = 0.005};
  const CastHit first = w.scene.sphere_cast(all);
  ASSERT_TRUE(first.hit());
  EXPECT_EQ(first.body, 3u);
  SphereCast only = all;
  only.only_body = 2;
  const CastHit second = w.scene.sphere_cast(only);
  ASSERT_TRUE(second.hit());
  EXPECT_EQ(second.body, 2u);
  EXPECT_GT(second.fraction, first.fraction);
  // it stops on the sphere of radius 0.04 (its facets a little inside), the cast's 5 mm off
  const glm::dvec3 centre = all.start_m + (all.end_m - all.start_m) * second.fraction;
  EXPECT_LE(glm::length(centre - p2), 0.045 + 1e-12);
  EXPECT_GT(glm::length(centre - p2), 0.045 - 0.001);
  only.only_body = 3;
  EXPECT_EQ(w.scene.sphere_cast(only).fraction, first.fraction);
  for (const std::uint32_t none : {1u, 4u, 1000u}) {
    only.only_body = none;
    EXPECT_FALSE(w.scene.sphere_cast(only).hit()) << none;
    EXPECT_FALSE(w.scene.closest_point(p3, 10.0, none).hit()) << none;
  }
  // next to the box, the sphere's nearest point is still the sphere's
  const CastHit near_box = w.scene.closest_point(p3 + glm::dvec3(0.0, 0.0, 0.03), 1.0);
  const CastHit on_sphere = w.scene.closest_point(p3 + glm::dvec3(0.0, 0.0, 0.03), 1.0, 2);
  ASSERT_TRUE(near_box.hit() && on_sphere.hit());
  EXPECT_EQ(near_box.body, 3u);
  EXPECT_EQ(on_sphere.body, 2u);
  EXPECT_GT(glm::length(on_sphere.point_m - p2), 0.04 * std::cos(M_PI / 16) - 1e-9);
  EXPECT_LE(glm::length(on_sphere.point_m - p2), 0.04 + 1e-12);
}

}  // namespace
}  // namespace graspsim::contact
