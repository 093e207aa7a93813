// Narrowphase: every pair kind in a configuration with a known separation, normal and patch.
#include <gtest/gtest.h>

#include <numbers>

#include "sim/narrowphase.hpp"
#include "tests/sim/sim_scenes.hpp"

namespace graspsim::sim {
namespace {

constexpr double pi = std::numbers::pi;

struct Pair {
  Model model;
  State state;
  ContactManifold manifold;
};

Pair collide(const ShapeSettings& a, const Pose& pa, const ShapeSettings& b, const Pose& pb, double margin = 0.0) {
  ModelBuilder builder;
  BodySettings sa, sb;
  sa.shape = a, sb.shape = b;
  sa.pose = pa, sb.pose = pb;
  if (std::holds_alternative<HalfSpaceSettings>(a)) sa.motion = MotionType::static_body;
  builder.add_body(sa);
  builder.add_body(sb);
  Pair p{builder.build(), {}, {}};
  p.state = make_state(p.model);
  StepScratch& w = p.state.scratch;
  const NarrowphaseBuffers buf{w.vertices_m, w.face_normals, w.edge_arcs, w.clip_in_m, w.clip_out_m, w.clip_in_ids, w.clip_out_ids, w.candidates, w.face_sides};
  p.manifold.body_a = 0, p.manifold.body_b = 1;
  collide_bodies(p.model.bodies[0], p.state.pose(0), p.model.bodies[1], p.state.pose(1), margin, buf, p.manifold);
  return p;
}

Pose at(double x, double y, double z, glm::dquat q = glm::dquat(1.0, 0.0, 0.0, 0.0)) { return {{x, y, z}, q}; }

void expect_normal(const ContactManifold& m, const glm::dvec3& n) {
  EXPECT_NEAR(glm::length(m.normal - glm::normalize(n)), 0.0, 1e-9) << m.normal.x << " " << m.normal.y << " " << m.normal.z;
}

void expect_all_separations(const ContactManifold& m, double s, double tol = 1e-9) {
  for (std::uint32_t k = 0; k < m.point_count; ++k) EXPECT_NEAR(m.points[k].separation_m, s, tol);
}

TEST(Narrowphase, SphereSphere) {
  const Pair p = collide(SphereSettings{0.05}, at(0, 0, 0), SphereSettings{0.08}, at(0.12, 0, 0));
  ASSERT_EQ(p.manifold.point_count, 1u);
  expect_normal(p.manifold, {1, 0, 0});
  expect_all_separations(p.manifold, -0.01);
  EXPECT_NEAR(p.manifold.points[0].position_m.x, 0.045, 1e-12);
  EXPECT_EQ(collide(SphereSettings{0.05}, at(0, 0, 0), SphereSettings{0.08}, at(0.14, 0, 0)).manifold.point_count, 0u);
}

TEST(Narrowphase, SphereCapsuleAndCapsuleCapsule) {
  const glm::dquat along_x = glm::angleAxis(pi / 2, glm::dvec3(0, 1, 0));
  Pair p = collide(SphereSettings{0.05}, at(0.03, 0, 0.065), CapsuleSettings{0.02, 0.1}, at(0, 0, 0, along_x));
  ASSERT_EQ(p.manifold.point_count, 1u);
  expect_normal(p.manifold, {0, 0, -1});
  expect_all_separations(p.manifold, -0.005);
  // crossed capsules: one point; parallel: two
  p = collide(CapsuleSettings{0.02, 0.1}, at(0, 0, 0, along_x), CapsuleSettings{0.03, 0.1},
              at(0.02, 0.01, 0.045, glm::angleAxis(pi / 2, glm::dvec3(1, 0, 0))));
  ASSERT_EQ(p.manifold.point_count, 1u);
  expect_normal(p.manifold, {0, 0, 1});
  expect_all_separations(p.manifold, -0.005);
  p = collide(CapsuleSettings{0.02, 0.1}, at(0, 0, 0, along_x), CapsuleSettings{0.03, 0.1}, at(0.05, 0, 0.045, along_x));
  ASSERT_EQ(p.manifold.point_count, 2u);
  expect_normal(p.manifold, {0, 0, 1});
  expect_all_separations(p.manifold, -0.005);
  EXPECT_NEAR(std::abs(p.manifold.points[0].position_m.x - p.manifold.points[1].position_m.x), 0.15, 1e-9);
}

TEST(Narrowphase, HalfSpaceAgainstEveryShape) {
  const glm::dquat tilt = glm::angleAxis(0.3, glm::dvec3(0, 1, 0));
  Pair p = collide(HalfSpaceSettings{}, at(0, 0, 0), SphereSettings{0.05}, at(1, 2, 0.04));
  ASSERT_EQ(p.manifold.point_count, 1u);
  expect_normal(p.manifold, {0, 0, 1});
  expect_all_separations(p.manifold, -0.01);
  p = collide(HalfSpaceSettings{}, at(0, 0, 0), CapsuleSettings{0.02, 0.1}, at(0, 0, 0.019, glm::angleAxis(pi / 2, glm::dvec3(0, 1, 0))));
  ASSERT_EQ(p.manifold.point_count, 2u);
  expect_all_separations(p.manifold, -0.001);
  // a tilted box touches with the two corners of its lowest edge
  const double low = 0.1 * std::cos(0.3) + 0.1 * std::sin(0.3);
  p = collide(HalfSpaceSettings{}, at(0, 0, 0), BoxSettings{glm::dvec3(0.1)}, at(0, 0, low - 0.002, tilt));
  ASSERT_EQ(p.manifold.point_count, 2u);
  expect_all_separations(p.manifold, -0.002);
  // a box flat on the plane: 4 corners
  p = collide(HalfSpaceSettings{}, at(0, 0, 0), BoxSettings{glm::dvec3(0.1)}, at(0, 0, 0.1));
  EXPECT_EQ(p.manifold.point_count, 4u);
  expect_all_separations(p.manifold, 0.0);
}

TEST(Narrowphase, SphereAgainstBoxFaceEdgeAndInside) {
  const BoxSettings box{glm::dvec3(0.1)};
  Pair p = collide(box, at(0, 0, 0), SphereSettings{0.05}, at(0.02, 0.03, 0.14));
  ASSERT_EQ(p.manifold.point_count, 1u);
  expect_normal(p.manifold, {0, 0, 1});
  expect_all_separations(p.manifold, -0.01);
  p = collide(box, at(0, 0, 0), SphereSettings{0.05}, at(0.13, 0, 0.13));
  ASSERT_EQ(p.manifold.point_count, 1u);
  expect_normal(p.manifold, {1, 0, 1});
  expect_all_separations(p.manifold, 0.03 * std::sqrt(2.0) - 0.05);
  p = collide(box, at(0, 0, 0), SphereSettings{0.05}, at(0.0, 0.0, 0.09));  // centre inside
  ASSERT_EQ(p.manifold.point_count, 1u);
  expect_normal(p.manifold, {0, 0, 1});
  expect_all_separations(p.manifold, -0.06);
  // sphere first, box second: the normal flips
  p = collide(SphereSettings{0.05}, at(0.02, 0.03, 0.14), box, at(0, 0, 0));
  expect_normal(p.manifold, {0, 0, -1});
}

TEST(Narrowphase, CapsuleLyingOnABoxGivesTwoPoints) {
  const glm::dquat along_x = glm::angleAxis(pi / 2, glm::dvec3(0, 1, 0));
  Pair p = collide(BoxSettings{glm::dvec3(0.1)}, at(0, 0, 0), CapsuleSettings{0.02, 0.05}, at(0.01, 0, 0.115, along_x));
  ASSERT_EQ(p.manifold.point_count, 2u);
  expect_normal(p.manifold, {0, 0, 1});
  expect_all_separations(p.manifold, -0.005);
  // standing on its end: one point
  p = collide(BoxSettings{glm::dvec3(0.1)}, at(0, 0, 0), CapsuleSettings{0.02, 0.05}, at(0.01, 0, 0.169));
  ASSERT_EQ(p.manifold.point_count, 1u);
  expect_all_separations(p.manifold, -0.001);
  // axis through the box (core inside): pushed out through the nearest face
  p = collide(BoxSettings{glm::dvec3(0.1)}, at(0, 0, 0), CapsuleSettings{0.02, 0.05}, at(0, 0, 0.09, along_x));
  ASSERT_EQ(p.manifold.point_count, 2u);
  expect_normal(p.manifold, {0, 0, 1});
  expect_all_separations(p.manifold, -0.03);
}

TEST(Narrowphase, BoxOnRotatedBoxClipsToAFourPointPatch) {
  const BoxSettings box{glm::dvec3(0.1)};
  Pair p = collide(box, at(0, 0, 0), box, at(0.01, 0, 0.19, glm::angleAxis(pi / 4, glm::dvec3(0, 0, 1))));
  ASSERT_EQ(p.manifold.point_count, 4u);
  expect_normal(p.manifold, {0, 0, 1});
  expect_all_separations(p.manifold, -0.01);
  for (std::uint32_t k = 0; k < 4; ++k) EXPECT_NEAR(p.manifold.points[k].position_m.z, 0.095, 1e-9);
  // ids persist when the box moves a little
  Pair q = collide(box, at(0, 0, 0), box, at(0.012, 0.001, 0.1905, glm::angleAxis(pi / 4, glm::dvec3(0, 0, 1))));
  ASSERT_EQ(q.manifold.point_count, 4u);
  for (std::uint32_t k = 0; k < 4; ++k) EXPECT_EQ(q.manifold.points[k].id, p.manifold.points[k].id);
}

TEST(Narrowphase, CrossedEdgesGiveOneEdgeContact) {
  const BoxSettings box{glm::dvec3(0.1)};
  const double edge = 0.1 * std::sqrt(2.0);
  Pair p = collide(box, at(0, 0, 0, glm::angleAxis(pi / 4, glm::dvec3(0, 1, 0))), box,
                   at(0, 0, 2 * edge - 0.01, glm::angleAxis(pi / 4, glm::dvec3(1, 0, 0))));
  ASSERT_EQ(p.manifold.point_count, 1u);
  expect_normal(p.manifold, {0, 0, 1});
  expect_all_separations(p.manifold, -0.01);
  EXPECT_NEAR(glm::length(p.manifold.points[0].position_m - glm::dvec3(0, 0, edge - 0.005)), 0.0, 1e-9);
}

TEST(Narrowphase, HullAgainstHullAndSphere) {
  // hulls of box corners behave as the boxes
  std::vector<glm::dvec3> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back(i & 1 ? 0.1 : -0.1, i & 2 ? 0.1 : -0.1, i & 4 ? 0.1 : -0.1);
  const ConvexHullSettings hull{corners};
  Pair p = collide(hull, at(0, 0, 0), hull, at(0.05, 0.05, 0.195));
  ASSERT_EQ(p.manifold.point_count, 4u);
  expect_normal(p.manifold, {0, 0, 1});
  expect_all_separations(p.manifold, -0.005);
  p = collide(hull, at(0, 0, 0), SphereSettings{0.05}, at(0, 0.149, 0));
  ASSERT_EQ(p.manifold.point_count, 1u);
  expect_normal(p.manifold, {0, 1, 0});
  expect_all_separations(p.manifold, -0.001);
  // a random hull against a box: no contact when apart by more than the margin
  const ConvexHullSettings blob{scenes::sphere_points(30, 0.05, 5)};
  EXPECT_EQ(collide(blob, at(0, 0, 0), BoxSettings{glm::dvec3(0.1)}, at(0, 0, 0.16)).manifold.point_count, 0u);
  EXPECT_GT(collide(blob, at(0, 0, 0), BoxSettings{glm::dvec3(0.1)}, at(0, 0, 0.1)).manifold.point_count, 0u);
}

TEST(Narrowphase, SpeculativeMarginFindsPointsBeforeTouching) {
  Pair p = collide(HalfSpaceSettings{}, at(0, 0, 0), BoxSettings{glm::dvec3(0.1)}, at(0, 0, 0.101), 0.002);
  ASSERT_EQ(p.manifold.point_count, 4u);
  expect_all_separations(p.manifold, 0.001);
  EXPECT_EQ(collide(HalfSpaceSettings{}, at(0, 0, 0), BoxSettings{glm::dvec3(0.1)}, at(0, 0, 0.103), 0.002).manifold.point_count, 0u);
}

TEST(Narrowphase, RandomOverlapsOfEveryPairKindGiveFiniteUnitNormalsAndAtMostFourPoints) {
  const ShapeSettings shapes[] = {SphereSettings{0.05}, BoxSettings{glm::dvec3(0.03, 0.05, 0.07)},
                                  CapsuleSettings{0.03, 0.05}, ConvexHullSettings{scenes::sphere_points(16, 0.06, 9)}};
  ModelBuilder builder;
  for (const ShapeSettings& s : shapes) {
    BodySettings b;
    b.shape = s;
    builder.add_body(b);
  }
  const Model model = builder.build();
  State state = make_state(model);
  StepScratch& w = state.scratch;
  const NarrowphaseBuffers buf{w.vertices_m, w.face_normals, w.edge_arcs, w.clip_in_m, w.clip_out_m, w.clip_in_ids, w.clip_out_ids, w.candidates, w.face_sides};
  scenes::Random rng(42);
  auto random_pose = [&](double spread) {
    return Pose{spread * glm::dvec3(rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5),
                glm::normalize(glm::dquat(rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5))};
  };
  int touching = 0;
  for (BodyId a = 0; a < 4; ++a)
    for (BodyId b = 0; b < 4; ++b)
      for (int trial = 0; trial < 300; ++trial) {
        // from deep overlap (centres together) to apart
        const double spread = trial < 20 ? 1e-9 : 0.25;
        const Pose pa = random_pose(spread), pb = random_pose(spread);
        ContactManifold m;
        collide_bodies(model.bodies[a], pa, model.bodies[b], pb, 0.002, buf, m);
        ASSERT_LE(m.point_count, 4u);
        if (m.point_count == 0) continue;
        ++touching;
        ASSERT_NEAR(glm::length(m.normal), 1.0, 1e-9) << a << " " << b << " " << trial;
        for (std::uint32_t k = 0; k < m.point_count; ++k) {
          ASSERT_TRUE(std::isfinite(m.points[k].separation_m));
          ASSERT_LE(m.points[k].separation_m, 0.002 + 1e-12);
          ASSERT_TRUE(std::isfinite(m.points[k].position_m.x + m.points[k].position_m.y + m.points[k].position_m.z));
        }
      }
  EXPECT_GT(touching, 1000);
}

}  // namespace
}  // namespace graspsim::sim
