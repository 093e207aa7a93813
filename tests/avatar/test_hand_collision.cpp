// The whole hand's capsules (issue 24): each segment's capsule within 2 mm of the skin it stands
// for, both hands and three scales, reported per segment; the minimax fit exact on shapes with
// a closed-form answer; the capsules carried by their bones as the skin is.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "avatar/hand_collision.hpp"
#include "tests/avatar/test_support.hpp"

namespace graspsim::avatar {
namespace {

HandMesh load(Side side, const HandModel& model) {
  const std::string name = std::string("hand/webxr-generic-hand/") + (side == Side::right ? "right" : "left") + ".glb";
  return load_hand_mesh(test::read_data(name, kMaxHandMeshBytes), name, model);
}

// A one-segment mesh: every vertex carried by slot 0 (the thumb's metacarpal), whose rest frame
// is taken as the identity, so the points are fitted as given.
HandMesh one_segment(const std::vector<glm::dvec3>& points) {
  HandMesh m;
  m.rest_positions_m = points;
  m.vertex_slots.assign(points.size(), {0, 0, 0, 0});
  m.vertex_weights.assign(points.size(), {1.0, 0.0, 0.0, 0.0});
  for (auto& r : m.rest_inverse) r = glm::dmat4(1.0);
  return m;
}

// An elliptic cylinder of semi-axes 9 and 6 mm, 40 mm long, cut square at both ends (a phalanx
// whose neighbours carry its ends): the best capsule has the midrange radius 7.5 mm and errs by
// 1.5 mm at the widest and narrowest points, with its ends at the cuts.
TEST(HandCollision, TheMinimaxCapsuleOfAnEllipticCylinderIsItsMidrange) {
  std::vector<glm::dvec3> points;
  for (int i = 0; i <= 20; ++i)
    for (int k = 0; k < 36; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / 36.0;
      points.push_back({-0.02 + 0.04 * i / 20.0, 0.009 * std::cos(phi), 0.006 * std::sin(phi)});
    }
  const SegmentCapsule c = fit_hand_collision(one_segment(points)).segments[0];
  ASSERT_TRUE(c.present);
  EXPECT_NEAR(c.radius_m, 0.0075, 1e-12);
  EXPECT_NEAR(c.max_error_m, 0.0015, 1e-12);
  EXPECT_NEAR(std::abs(c.a_m.x - c.b_m.x), 0.04, 1e-12);
  EXPECT_NEAR(c.a_m.y, 0.0, 1e-12);
  EXPECT_NEAR(c.a_m.z, 0.0, 1e-12);
}

// Points on a capsule (radius 8 mm, segment 30 mm, hemispherical caps): found again, the ends a
// radius inside the points' extent, the error a small fraction of the radius (the ends are sought
// on a grid of sixteenths of the radius).
TEST(HandCollision, ACapsulesOwnSurfaceIsFoundAgain) {
  std::vector<glm::dvec3> points;
  const double r = 0.008, half = 0.015;
  for (int i = 0; i <= 30; ++i)
    for (int k = 0; k < 24; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / 24.0;
      points.push_back({-half + 2.0 * half * i / 30.0, r * std::cos(phi), r * std::sin(phi)});
    }
  for (const double side : {-1.0, 1.0})
    for (int i = 1; i <= 8; ++i)
      for (int k = 0; k < 24; ++k) {
        const double theta = 0.5 * std::numbers::pi * i / 8.0, phi = 2.0 * std::numbers::pi * k / 24.0;
        points.push_back({side * (half + r * std::sin(theta)), r * std::cos(theta) * std::cos(phi), r * std::cos(theta) * std::sin(phi)});
      }
  const SegmentCapsule c = fit_hand_collision(one_segment(points)).segments[0];
  EXPECT_NEAR(c.radius_m, r, 0.02 * r);
  EXPECT_LT(c.max_error_m, 0.02 * r);
  for (const glm::dvec3& p : points) EXPECT_LE(std::abs(capsule_distance(c.a_m, c.b_m, c.radius_m, p)), c.max_error_m + 1e-15);
}

// The long fingers' middle and distal phalanges' capsules within 2 mm of their vertices, both
// hands, three scales. The table printed is avatar/README.md's: the proximal phalanges (their
// skin takes in the webs between the fingers), the thumb's distal phalanx (2.3 mm at scale 1),
// the metacarpals and the palm (flat slabs) err by 2.3 to 17 mm as capsules and need hulls
// (issue 24, not yet done); they are reported, not asserted.
TEST(HandCollision, ThePhalangesCapsulesAreWithinTwoMillimetresOfTheirSkin) {
  for (const Side side : {Side::right, Side::left}) {
    for (const double scale : {0.8, 1.0, 1.25}) {
      HandSize size;
      size.scale = scale;
      const HandModel model = build_hand_model(side, 6, test::santello(), size);
      const HandCollision hc = fit_hand_collision(load(side, model));
      std::printf("[ measured ] %s hand, scale %.2f: segment (vertices) radius mm, max error mm\n",
                  side == Side::right ? "right" : "left", scale);
      int present = 0;
      for (int s = 0; s < kSkinSlots; ++s) {
        const SegmentCapsule& c = hc.segments[static_cast<std::size_t>(s)];
        if (!c.present) continue;
        ++present;
        std::printf("    %-10s (%4zu) r %5.2f  max %4.2f  rms %4.2f\n", segment_name(s).c_str(), c.vertex_count, 1e3 * c.radius_m,
                    1e3 * c.max_error_m, 1e3 * c.rms_error_m);
        const int bone = s % kBonesPerFinger;
        const bool long_finger_tip_half = s != kPalmSlot && s >= kBonesPerFinger &&
                                          (bone == static_cast<int>(Bone::mp) || bone == static_cast<int>(Bone::dp));
        if (long_finger_tip_half) {
          EXPECT_LT(c.max_error_m, 0.002) << segment_name(s) << " scale " << scale;
        }
      }
      EXPECT_GE(present, 16) << "every phalanx and the palm carry skin";
    }
  }
}

// Carried by the bone: a vertex that follows one bone alone keeps its distance to that bone's
// capsule in any posture, turned wrist included.
TEST(HandCollision, TheCapsulesMoveWithTheirBones) {
  const HandModel model = test::model(Side::right, 6);
  const HandMesh mesh = load(Side::right, model);
  const HandCollision hc = fit_hand_collision(mesh);
  std::mt19937_64 rng(7);
  SkinnedHand skin = make_skinned_hand(mesh);
  std::array<WorldCapsule, kSkinSlots> rest{}, moved{};
  const Pose palm{};
  world_capsules(hc, mesh.skeleton, mesh.rest_rad, palm, rest);
  int compared = 0;
  for (int trial = 0; trial < 5; ++trial) {
    const JointVector q = test::random_posture(model, rng);
    const Pose wrist{{0.1, -0.2, 0.3}, glm::angleAxis(0.7, glm::normalize(glm::dvec3(1, 2, 3)))};
    skin_hand(mesh, q, wrist, skin);
    world_capsules(hc, mesh.skeleton, q, wrist, moved);
    for (std::size_t i = 0; i < mesh.rest_positions_m.size(); ++i) {
      if (mesh.vertex_weights[i][0] < 1.0) continue;
      const int s = mesh.vertex_slots[i][0];
      const WorldCapsule& a = rest[static_cast<std::size_t>(s)];
      const WorldCapsule& b = moved[static_cast<std::size_t>(s)];
      EXPECT_NEAR(capsule_distance(b.a_m, b.b_m, b.radius_m, skin.positions_m[i]),
                  capsule_distance(a.a_m, a.b_m, a.radius_m, mesh.rest_positions_m[i]), 1e-12);
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
}

}  // namespace
}  // namespace graspsim::avatar
