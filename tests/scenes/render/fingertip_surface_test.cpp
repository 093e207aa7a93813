// Issue 16's acceptance on the mesh: in the paper's demo (the default scene), with each hand,
// whenever a haptic finger touches an object its skinned fingertip surface comes within 2 mm
// of the object's true surface (a sphere's radius, a box's faces) and never reaches more than
// 3 mm inside it. Measured on the skinned triangles of the finger's distal phalanx: their
// corners, edge midpoints and centroids, every 20 ms of contact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "haptics/registry.hpp"
#include "scenes/format/default_scene.hpp"
#include "scenes/render/watcher.hpp"
#include "scenes/format/scene_loader.hpp"

namespace graspsim::render {
namespace {

// signed distance from p to an object's true surface (negative inside), object at pose (c, q)
double signed_distance(const scenes::SceneShape& shape, const glm::dvec3& c, const glm::dquat& q, const glm::dvec3& p) {
  const glm::dvec3 local = glm::conjugate(q) * (p - c);
  if (const auto* s = std::get_if<scenes::SphereShape>(&shape)) return glm::length(local) - s->radius_m;
  const auto& b = std::get<scenes::BoxShape>(shape);
  const glm::dvec3 d = glm::abs(local) - b.half_extents_m;
  return glm::length(glm::max(d, 0.0)) + std::min(std::max(d.x, std::max(d.y, d.z)), 0.0);
}

struct Extremes {
  double worst_gap_m = -1.0;    // the largest closest approach over all contact instants
  double deepest_m = 1.0;       // the most negative signed distance of any fingertip point
  int instants = 0;
};

Extremes measure(bool left) {
  static const haptics::Registry registry = haptics::default_registry();
  scenes::SceneDescription scene = scenes::parse_scene(scenes::default_scene_json(left), "<paper demo>", "");
  WatcherOptions w;
  w.keep_snapshots = true;
  w.frame_rate_hz = 50.0;
  Watcher watcher(w);
  scenes::RunOptions o;
  o.compile.data_dir = GRASPSIM_DATA_DIR;
  o.registry = &registry;
  o.watcher = &watcher;
  const scenes::RunResult run = scenes::run_scene(std::move(scene), o);
  const scenes::SessionModel& m = *run.model;
  EXPECT_TRUE(m.hand_mesh.has_value());
  const avatar::HandMesh& mesh = *m.hand_mesh;
  avatar::SkinnedHand skinned = avatar::make_skinned_hand(mesh);

  Extremes e;
  for (const scenes::Snapshot& s : watcher.snapshots()) {
    avatar::JointVector q;
    for (int j = 0; j < avatar::kJointCount; ++j) q[j] = s.joint_angles_rad[static_cast<std::size_t>(j)];
    avatar::skin_hand(mesh, q, s.wrist, skinned);
    for (std::size_t i = 0; i < s.fingers.size(); ++i) {
      if (!s.fingers[i].in_contact) continue;
      const int finger = m.scene.fingers[i].finger;
      const std::string name(scenes::kFingerNames[static_cast<std::size_t>(finger)]);
      const auto body = static_cast<std::size_t>(run.recording.at(s.tick, static_cast<std::size_t>(run.recording.column(name + ".touching"))));
      const scenes::SceneObject& object = m.scene.objects[body];
      const int dp = avatar::bone_slot(static_cast<avatar::Finger>(finger), avatar::Bone::dp);
      double gap = 1.0;
      for (std::size_t t = 0; t + 2 < mesh.triangles.size(); t += 3) {
        std::array<glm::dvec3, 3> corner;
        bool distal = true;
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t v = mesh.triangles[t + static_cast<std::size_t>(k)];
          // a vertex of the distal phalanx: its heaviest influence is that bone
          const auto& w = mesh.vertex_weights[v];
          distal = distal && mesh.vertex_slots[v][static_cast<std::size_t>(std::max_element(w.begin(), w.end()) - w.begin())] == dp;
          corner[static_cast<std::size_t>(k)] = skinned.positions_m[v];
        }
        if (!distal) continue;
        const glm::dvec3 points[7] = {corner[0], corner[1], corner[2], 0.5 * (corner[0] + corner[1]), 0.5 * (corner[1] + corner[2]),
                                      0.5 * (corner[2] + corner[0]), (corner[0] + corner[1] + corner[2]) / 3.0};
        for (const glm::dvec3& p : points) {
          const double d = signed_distance(object.shape, s.object_position_m[body], s.object_orientation[body], p);
          gap = std::min(gap, d);
        }
      }
      e.worst_gap_m = std::max(e.worst_gap_m, gap);
      e.deepest_m = std::min(e.deepest_m, gap);
      ++e.instants;
    }
  }
  return e;
}

void expect_touching(bool left) {
  const Extremes e = measure(left);
  std::printf("%s hand: %d finger-contact instants; the fingertip's closest approach to the touched surface "
              "is at most %.3f mm away and at most %.3f mm inside\n",
              left ? "left" : "right", e.instants, e.worst_gap_m * 1e3, -e.deepest_m * 1e3);
  ASSERT_GT(e.instants, 500);  // both fingers on both objects for seconds
  EXPECT_LE(e.worst_gap_m, 0.002);
  EXPECT_GE(e.deepest_m, -0.003);
}

TEST(FingertipSurface, LeftHandTouchesWithinTwoMillimetresAndSinksAtMostThree) { expect_touching(true); }
TEST(FingertipSurface, RightHandTouchesWithinTwoMillimetresAndSinksAtMostThree) { expect_touching(false); }

}  // namespace
}  // namespace graspsim::render
