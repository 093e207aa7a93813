// The skinned hand fitted to the model (issue 16): at rest and in any posture its joints and the
// end of its skin lie on the model's joints and fingertips (within 2 mm, measured on the mesh),
// for both hands, several n_z and scales; normals are skinned; the pads lie on the skin.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_access.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "avatar/gltf_skin.hpp"
#include "avatar/hand_mesh.hpp"
#include "tests/avatar/test_support.hpp"
#include "tests/support/alloc_counter.hpp"

namespace graspsim::avatar {
namespace {

std::string glb_name(Side side) {
  return std::string("hand/webxr-generic-hand/") + (side == Side::right ? "right" : "left") + ".glb";
}

HandMesh load(Side side, const HandModel& model) {
  return load_hand_mesh(test::read_data(glb_name(side), kMaxHandMeshBytes), glb_name(side), model);
}

glm::dvec3 apply(const glm::dmat4& m, const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); }

// The model point each glTF joint of the WebXR hand stands for at posture q (palm frame), or
// nullopt for joints the model has none for (long metacarpal bases, the WebXR tips).
std::optional<glm::dvec3> model_joint(const Skeleton& s, const JointVector& q, const std::string& name) {
  if (name == "wrist") return glm::dvec3(0.0);
  for (Finger f : kAllFingers) {
    const auto fr = finger_frames(s, f, finger_joints(q, f)).frames;
    const std::string p = f == Finger::thumb ? "thumb-" : std::string(finger_name(f)) + "-finger-";
    if (name == p + "metacarpal" && f == Finger::thumb) return fr[0].position_m;
    if (name == p + "phalanx-proximal") return fr[f == Finger::thumb ? 2 : 0].position_m;
    if (name == p + "phalanx-intermediate") return fr[2].position_m;
    if (name == p + "phalanx-distal") return fr[3].position_m;
  }
  return std::nullopt;
}

// The weight of a vertex on the distal bone of f.
double distal_weight(const HandMesh& m, std::size_t i, Finger f) {
  double w = 0.0;
  for (std::size_t c = 0; c < 4; ++c)
    if (m.vertex_slots[i][c] == bone_slot(f, Bone::dp)) w += m.vertex_weights[i][c];
  return w;
}

// The triangles of f's fingertip skin (every corner mostly on the distal bone): another finger
// crossing the ray in a random posture is not this finger's tip.
std::vector<std::uint32_t> distal_triangles(const HandMesh& m, Finger f) {
  std::vector<std::uint32_t> out;
  for (std::size_t t = 0; t < m.triangles.size(); t += 3)
    if (distal_weight(m, m.triangles[t], f) >= 0.5 && distal_weight(m, m.triangles[t + 1], f) >= 0.5 &&
        distal_weight(m, m.triangles[t + 2], f) >= 0.5)
      out.insert(out.end(), {m.triangles[t], m.triangles[t + 1], m.triangles[t + 2]});
  return out;
}

struct FitError {
  double joint_m = 0.0;  // worst mesh joint vs model joint
  double tip_m = 0.0;    // worst end of the skin along the distal bone vs model fingertip
};

// Measured on the skinned mesh: its joints through their slot matrices, and its fingertips as
// where a ray from the model's distal joint along the distal bone leaves the skinned surface.
FitError fit_error(const HandMesh& mesh, const JointVector& q, const glm::dvec3& wrist, SkinnedHand& skinned) {
  skin_hand(mesh, q, Pose{wrist}, skinned);
  FitError e;
  for (std::size_t j = 0; j < mesh.joint_names.size(); ++j) {
    const auto x = model_joint(mesh.skeleton, q, mesh.joint_names[j]);
    if (!x) continue;
    const glm::dvec3 at = apply(skinned.slot_matrices[static_cast<std::size_t>(mesh.joint_slots[j])], mesh.rest_joints_m[j]);
    e.joint_m = std::max(e.joint_m, glm::length(at - (*x + wrist)));
  }
  BonePoses bones;
  bone_poses(mesh.skeleton, q, bones);
  for (Finger f : kAllFingers) {
    const Pose& dp = bones[static_cast<std::size_t>(bone_slot(f, Bone::dp))];
    const glm::dvec3 along = dp.orientation * glm::normalize(tip_in_distal_frame(mesh.skeleton, f));
    const auto t = ray_mesh_distance(skinned.positions_m, distal_triangles(mesh, f), dp.position_m + wrist, along);
    const glm::dvec3 tip = fingertip(mesh.skeleton, f, finger_joints(q, f)) + wrist;
    e.tip_m = std::max(e.tip_m, t ? glm::length(dp.position_m + wrist + *t * along - tip) : INFINITY);
  }
  return e;
}

TEST(AvatarHandMesh, LoadsBothHandsWithUnitWeightsAndNormals) {
  for (Side side : {Side::right, Side::left}) {
    const HandMesh m = load(side, test::model(side, 2));
    EXPECT_EQ(m.rest_positions_m.size(), 1360u);
    EXPECT_EQ(m.triangles.size(), 3u * 2314u);
    EXPECT_EQ(m.joint_names.size(), 25u);
    for (std::size_t i = 0; i < m.vertex_weights.size(); ++i) {
      const auto& w = m.vertex_weights[i];
      EXPECT_NEAR(w[0] + w[1] + w[2] + w[3], 1.0, 1e-12);
      EXPECT_NEAR(glm::length(m.rest_normals[i]), 1.0, 1e-12);
      for (auto s : m.vertex_slots[i]) EXPECT_LT(s, kSkinSlots);
    }
  }
}

TEST(AvatarHandMesh, TheRestPostureReproducesTheFittedMesh) {
  for (Side side : {Side::right, Side::left}) {
    const HandMesh m = load(side, test::model(side, 2));
    SkinnedHand s = make_skinned_hand(m);
    skin_hand(m, m.rest_rad, Pose{}, s);
    double worst = 0.0, worst_normal = 0.0;
    for (std::size_t i = 0; i < s.positions_m.size(); ++i) {
      worst = std::max(worst, glm::length(s.positions_m[i] - m.rest_positions_m[i]));
      worst_normal = std::max(worst_normal, glm::length(s.normals[i] - m.rest_normals[i]));
    }
    EXPECT_LT(worst, 1e-12);
    EXPECT_LT(worst_normal, 1e-12);
  }
}

TEST(AvatarHandMesh, JointsAndFingertipsLieOnTheModelsWithin2mmInEveryPosture) {
  const glm::dvec3 wrist(0.1, -0.2, 0.3);
  for (Side side : {Side::right, Side::left}) {
    FitError worst_rest, worst_moved;
    for (double scale : {0.8, 1.0, 1.25}) {
      HandSize size;
      size.scale = scale;
      for (int n_z : {1, 2, 6, 15}) {
        const HandModel model = build_hand_model(side, n_z, test::santello(), size);
        const HandMesh mesh = load(side, model);
        SkinnedHand skinned = make_skinned_hand(mesh);
        std::vector<JointVector> postures = {model.mean_rad, synergy_posture(model, SynergyVector::Constant(n_z, 0.8))};
        std::mt19937_64 rng(static_cast<unsigned>(n_z * 10 + (side == Side::right ? 1 : 2)));
        for (int k = 0; k < 4; ++k) postures.push_back(test::random_posture(model, rng));
        clamp_to_limits(model, postures[1]);
        const FitError rest = fit_error(mesh, mesh.rest_rad, wrist, skinned);
        worst_rest = {std::max(worst_rest.joint_m, rest.joint_m), std::max(worst_rest.tip_m, rest.tip_m)};
        for (const JointVector& q : postures) {
          const FitError e = fit_error(mesh, q, wrist, skinned);
          worst_moved = {std::max(worst_moved.joint_m, e.joint_m), std::max(worst_moved.tip_m, e.tip_m)};
        }
      }
    }
    std::printf("%s hand, scales 0.8/1/1.25, n_z 1/2/6/15: at rest joints %.2g mm, tips %.3f mm; "
                "over 6 postures each (mean, flexed, 4 random) joints %.2g mm, tips %.3f mm\n",
                std::string(side_name(side)).c_str(), worst_rest.joint_m * 1e3, worst_rest.tip_m * 1e3,
                worst_moved.joint_m * 1e3, worst_moved.tip_m * 1e3);
    EXPECT_LT(worst_rest.joint_m, 2e-3);
    EXPECT_LT(worst_rest.tip_m, 2e-3);
    EXPECT_LT(worst_moved.joint_m, 2e-3);
    EXPECT_LT(worst_moved.tip_m, 2e-3);
  }
}

// Without the fit the mesh's own bones are millimetres to centimetres off the model's: the
// 2 mm checks above can fail.
TEST(AvatarHandMesh, TheMeshsOwnBonesWouldMissTheModels) {
  const std::string bytes = test::read_data(glb_name(Side::right), kMaxHandMeshBytes);
  const GltfSkin raw = parse_gltf_skin(bytes, "right.glb");
  const Skeleton s = build_skeleton(Side::right);
  auto joint = [&](const std::string& name) {
    const auto it = std::find(raw.joint_names.begin(), raw.joint_names.end(), name);
    return to_glm(raw.joint_positions[static_cast<std::size_t>(it - raw.joint_names.begin())]);
  };
  std::vector<glm::dvec3> positions;
  for (const auto& v : raw.positions) positions.push_back(to_glm(v));
  const glm::dvec3 dip = joint("index-finger-phalanx-distal");
  const glm::dvec3 along = glm::normalize(joint("index-finger-tip") - dip);
  const double mesh_distal = *ray_mesh_distance(positions, raw.triangles, dip, along);
  const double mesh_proximal = glm::length(joint("middle-finger-phalanx-intermediate") - joint("middle-finger-phalanx-proximal"));
  std::printf("unfitted: index distal %.1f mm (model %.1f), middle proximal %.1f mm (model %.1f)\n", mesh_distal * 1e3,
              s.bones[1].dp_m * 1e3, mesh_proximal * 1e3, s.bones[2].pp_m * 1e3);
  EXPECT_GT(std::abs(mesh_distal - s.bones[1].dp_m), 2e-3);
  EXPECT_GT(std::abs(mesh_proximal - s.bones[2].pp_m), 2e-3);
}

// The distal-only skin (the fingertip region) rides the model's distal bone rigidly.
TEST(AvatarHandMesh, TheFingertipRegionFollowsTheDistalBone) {
  for (Side side : {Side::right, Side::left}) {
    const HandModel model = test::model(side, 3);
    const HandMesh mesh = load(side, model);
    SkinnedHand skinned = make_skinned_hand(mesh);
    std::mt19937_64 rng(9);
    double worst = 0.0;
    int region = 0;
    for (int trial = 0; trial < 5; ++trial) {
      const JointVector q = test::random_posture(model, rng);
      skin_hand(mesh, q, Pose{}, skinned);
      BonePoses now, rest;
      bone_poses(mesh.skeleton, q, now);
      bone_poses(mesh.skeleton, mesh.rest_rad, rest);
      for (std::size_t i = 0; i < mesh.rest_positions_m.size(); ++i)
        for (Finger f : kAllFingers) {
          const auto dp = static_cast<std::size_t>(bone_slot(f, Bone::dp));
          if (mesh.vertex_slots[i][0] != dp || mesh.vertex_weights[i][0] != 1.0) continue;
          const glm::dvec3 in_now = glm::conjugate(now[dp].orientation) * (skinned.positions_m[i] - now[dp].position_m);
          const glm::dvec3 in_rest = glm::conjugate(rest[dp].orientation) * (mesh.rest_positions_m[i] - rest[dp].position_m);
          worst = std::max(worst, glm::length(in_now - in_rest));
          if (trial == 0) ++region;
        }
    }
    std::printf("%s: %d fingertip-region vertices, worst drift in the distal frame %.2g m\n",
                std::string(side_name(side)).c_str(), region, worst);
    EXPECT_GT(region, 100);
    EXPECT_LT(worst, 1e-12);
  }
}

// Per vertex, the angle between its skinned normal and the area-weighted normal of its skinned
// triangles: in a strongly flexed posture near what the authored normals show at rest (linear
// blend skinning ignores the weights' gradients at the creases) and facing the triangles' side;
// the rest normals left unskinned are far off and a third face the wrong way.
TEST(AvatarHandMesh, NormalsAreUnitAndAgreeWithTheSkinnedTriangles) {
  for (Side side : {Side::right, Side::left}) {
    const HandModel model = test::model(side, 2);
    const HandMesh mesh = load(side, model);
    SkinnedHand skinned = make_skinned_hand(mesh);
    auto stats = [&](const JointVector& q, bool skin_normals) {
      skin_hand(mesh, q, Pose{}, skinned);
      std::vector<glm::dvec3> face(skinned.positions_m.size(), glm::dvec3(0.0));
      for (std::size_t t = 0; t < mesh.triangles.size(); t += 3) {
        const auto& p = skinned.positions_m;
        const glm::dvec3 n = glm::cross(p[mesh.triangles[t + 1]] - p[mesh.triangles[t]], p[mesh.triangles[t + 2]] - p[mesh.triangles[t]]);
        for (int k = 0; k < 3; ++k) face[mesh.triangles[t + static_cast<std::size_t>(k)]] += n;
      }
      std::vector<double> angles;
      int flipped = 0;
      for (std::size_t i = 0; i < face.size(); ++i) {
        if (glm::dot(skin_normals ? skinned.normals[i] : mesh.rest_normals[i], face[i]) <= 0.0) ++flipped;
        const glm::dvec3 n = skin_normals ? skinned.normals[i] : mesh.rest_normals[i];
        EXPECT_NEAR(glm::length(skinned.normals[i]), 1.0, 1e-12);
        angles.push_back(std::acos(std::clamp(glm::dot(n, glm::normalize(face[i])), -1.0, 1.0)) * 180.0 / std::numbers::pi);
      }
      std::sort(angles.begin(), angles.end());
      double mean = 0.0;
      for (double a : angles) mean += a / static_cast<double>(angles.size());
      return std::array<double, 3>{mean, angles[angles.size() * 95 / 100], static_cast<double>(flipped)};
    };
    JointVector flexed = model.mean_rad;
    for (Finger f : {Finger::index, Finger::middle, Finger::ring, Finger::pinky})
      for (int k = 1; k < 4; ++k) flexed[joint_index(f, k)] = model.limits.upper_rad[joint_index(f, k)] * 0.8;
    const auto rest = stats(mesh.rest_rad, true);
    const auto bent = stats(flexed, true);
    const auto stale = stats(flexed, false);
    std::printf("%s: angle to the triangles' normals, mean / p95 / facing away: rest %.1f / %.1f deg / %.0f, flexed "
                "%.1f / %.1f deg / %.0f, flexed with unskinned normals %.1f / %.1f deg / %.0f\n",
                std::string(side_name(side)).c_str(), rest[0], rest[1], rest[2], bent[0], bent[1], bent[2], stale[0],
                stale[1], stale[2]);
    const double n = static_cast<double>(mesh.rest_normals.size());
    EXPECT_LT(bent[0], rest[0] + 6.5);
    EXPECT_LT(bent[2], 0.02 * n);
    EXPECT_GT(stale[0], bent[0] + 20.0);
    EXPECT_GT(stale[2], 0.1 * n);
  }
}

// The pad lies on the skin (a skinned vertex, in every posture), faces the palm (+y of the
// distal frame, the way flexion moves the tip), and no part of the fingertip stands out past
// the pad's tangent plane: a pinch touches there first.
TEST(AvatarHandMesh, PadsLieOnTheSkinFaceThePalmAndTouchFirst) {
  for (Side side : {Side::right, Side::left}) {
    const HandModel model = test::model(side, 2);
    const HandMesh mesh = load(side, model);
    SkinnedHand skinned = make_skinned_hand(mesh);
    std::mt19937_64 rng(12);
    const JointVector q = test::random_posture(model, rng);
    skin_hand(mesh, q, Pose{}, skinned);
    BonePoses bones;
    bone_poses(mesh.skeleton, q, bones);
    for (Finger f : kAllFingers) {
      const FingerPad& pad = mesh.pads[static_cast<std::size_t>(finger_index(f))];
      const auto dp = static_cast<std::size_t>(bone_slot(f, Bone::dp));
      const glm::dvec3 at = bones[dp].orientation * pad.point_m + bones[dp].position_m;
      const glm::dvec3 normal = bones[dp].orientation * pad.normal;
      double nearest = INFINITY, standout = -INFINITY;
      for (std::size_t i = 0; i < skinned.positions_m.size(); ++i) {
        nearest = std::min(nearest, glm::length(skinned.positions_m[i] - at));
        if (distal_weight(mesh, i, f) > 0.5) standout = std::max(standout, glm::dot(skinned.positions_m[i] - at, normal));
      }
      std::printf("%s %s pad: (%.1f, %.1f, %.1f) mm in the distal frame, normal (%.2f, %.2f, %.2f), half thickness "
                  "%.1f mm, fingertip past its tangent plane %.2f mm\n",
                  std::string(side_name(side)).c_str(), std::string(finger_name(f)).c_str(), pad.point_m.x * 1e3,
                  pad.point_m.y * 1e3, pad.point_m.z * 1e3, pad.normal.x, pad.normal.y, pad.normal.z,
                  pad.half_thickness_m * 1e3, standout * 1e3);
      EXPECT_LT(nearest, 1e-4) << finger_name(f);  // its skin is >= 99 % on the distal bone
      EXPECT_NEAR(glm::length(pad.normal), 1.0, 1e-12);
      EXPECT_GT(pad.normal.y, 0.7) << finger_name(f);
      EXPECT_GT(pad.half_thickness_m, 3e-3) << finger_name(f);
      EXPECT_LT(pad.half_thickness_m, 12e-3) << finger_name(f);
      EXPECT_LT(standout, 1e-3) << finger_name(f);
    }
  }
}

// The palm frame's pose turns and moves the skin as a whole: every vertex at p + R x, every
// normal R n, x and n skinned with the palm at the origin; the slot matrices likewise.
TEST(AvatarHandMesh, SkinningAtATurnedWristTurnsTheWholeSkin) {
  const HandModel model = test::model(Side::right, 2);
  const HandMesh mesh = load(Side::right, model);
  SkinnedHand plain = make_skinned_hand(mesh), turned = make_skinned_hand(mesh);
  JointVector q = model.mean_rad;
  q[5] += 0.3;  // index flexed a little off the mean
  const Pose wrist{glm::dvec3(0.1, -0.02, 0.3), glm::angleAxis(-2.0, glm::normalize(glm::dvec3(1.0, 2.0, -0.5)))};
  skin_hand(mesh, q, Pose{}, plain);
  skin_hand(mesh, q, wrist, turned);
  double worst_m = 0.0, worst_normal = 0.0;
  for (std::size_t v = 0; v < plain.positions_m.size(); ++v) {
    worst_m = std::max(worst_m, glm::length(turned.positions_m[v] - (wrist.position_m + wrist.orientation * plain.positions_m[v])));
    worst_normal = std::max(worst_normal, glm::length(turned.normals[v] - wrist.orientation * plain.normals[v]));
  }
  EXPECT_LT(worst_m, 1e-15);
  EXPECT_LT(worst_normal, 1e-14);
  const glm::dmat4 palm = glm::translate(glm::dmat4(1.0), wrist.position_m) * glm::mat4_cast(wrist.orientation);
  for (int b = 0; b < kSkinSlots; ++b) {
    const glm::dmat4 d = turned.slot_matrices[static_cast<std::size_t>(b)] - palm * plain.slot_matrices[static_cast<std::size_t>(b)];
    for (int c = 0; c < 4; ++c) EXPECT_LT(glm::length(d[c]), 1e-15) << "slot " << b;
  }
}

TEST(AvatarHandMesh, SkinningAllocatesNothing) {
  const HandModel model = test::model(Side::left, 2);
  const HandMesh mesh = load(Side::left, model);
  SkinnedHand skinned = make_skinned_hand(mesh);
  skin_hand(mesh, model.mean_rad, Pose{}, skinned);
  const graspsim::test::AllocationScope scope;
  for (int k = 0; k < 20; ++k) skin_hand(mesh, model.mean_rad, Pose{glm::dvec3(0.01 * k, 0.0, 0.0)}, skinned);
  EXPECT_EQ(scope.count(), 0u);
}

TEST(AvatarHandMesh, RayMeshDistanceOnACube) {
  // the unit cube [0, 1]^3 as 12 triangles
  const std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const std::vector<std::uint32_t> t = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                        2, 3, 7, 2, 7, 6, 1, 2, 6, 1, 6, 5, 0, 4, 7, 0, 7, 3};
  EXPECT_NEAR(*ray_mesh_distance(p, t, glm::dvec3(0.5, 0.5, 0.5), glm::dvec3(1, 0, 0)), 0.5, 1e-15);
  EXPECT_NEAR(*ray_mesh_distance(p, t, glm::dvec3(0.25, 0.5, 0.5), glm::dvec3(0, 0, -1)), 0.5, 1e-15);
  EXPECT_NEAR(*ray_mesh_distance(p, t, glm::dvec3(-2, 0.3, 0.6), glm::dvec3(1, 0, 0)), 2.0, 1e-15);
  EXPECT_FALSE(ray_mesh_distance(p, t, glm::dvec3(-2, 0.3, 0.6), glm::dvec3(-1, 0, 0)));
}

}  // namespace
}  // namespace graspsim::avatar
