// The exported glTF read back by tinygltf (an independent reader) and played as a viewer plays
// it: at keyframe times, each object's vertices and every skinned hand vertex land where the
// run put them, within 1e-6 m (glTF stores float32), for both hands.
#include <gtest/gtest.h>

#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "haptics/registry.hpp"
#include "scenes/format/default_scene.hpp"
#include "scenes/render/gltf_export.hpp"
#include "scenes/render/watcher.hpp"
#include "scenes/format/scene_loader.hpp"

namespace graspsim::render {
namespace {

struct Run {
  scenes::RunResult run;
  std::vector<scenes::Snapshot> snapshots;
};

Run demo(bool left, double seconds) {
  static const haptics::Registry registry = haptics::default_registry();
  scenes::SceneDescription scene = scenes::parse_scene(scenes::default_scene_json(left), "<paper demo>", "");
  scene.duration_s = seconds;
  WatcherOptions w;
  w.keep_snapshots = true;
  Watcher watcher(w);
  scenes::RunOptions o;
  o.compile.data_dir = GRASPSIM_DATA_DIR;
  o.registry = &registry;
  o.watcher = &watcher;
  Run r{scenes::run_scene(std::move(scene), o), {}};
  r.snapshots = watcher.snapshots();
  return r;
}

template <typename T>
std::vector<T> values(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(accessor)];
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const std::size_t n = a.count * static_cast<std::size_t>(tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)));
  std::vector<T> out(n);
  std::memcpy(out.data(), m.buffers[static_cast<std::size_t>(v.buffer)].data.data() + v.byteOffset + a.byteOffset, n * sizeof(T));
  return out;
}

// A viewer's local matrix of a node at time t: its animated translation and rotation (linear,
// slerp between keyframes), else its own.
glm::dmat4 local_at(const tinygltf::Model& m, int node, float t) {
  const tinygltf::Node& n = m.nodes[static_cast<std::size_t>(node)];
  glm::dvec3 tr(0.0);
  glm::dquat q(1.0, 0.0, 0.0, 0.0);
  if (n.translation.size() == 3) tr = {n.translation[0], n.translation[1], n.translation[2]};
  if (n.rotation.size() == 4) q = glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
  for (const tinygltf::Animation& anim : m.animations)
    for (const tinygltf::AnimationChannel& c : anim.channels) {
      if (c.target_node != node) continue;
      const tinygltf::AnimationSampler& s = anim.samplers[static_cast<std::size_t>(c.sampler)];
      const std::vector<float> in = values<float>(m, s.input), out = values<float>(m, s.output);
      const std::size_t k = static_cast<std::size_t>(std::upper_bound(in.begin(), in.end(), t) - in.begin());
      const std::size_t i1 = std::min(k, in.size() - 1), i0 = k == 0 ? 0 : k - 1;
      const double u = i1 == i0 ? 0.0 : (t - in[i0]) / (in[i1] - in[i0]);
      if (c.target_path == "translation") {
        const glm::dvec3 a(out[3 * i0], out[3 * i0 + 1], out[3 * i0 + 2]), b(out[3 * i1], out[3 * i1 + 1], out[3 * i1 + 2]);
        tr = a + (b - a) * u;
      } else {
        const glm::dquat a(out[4 * i0 + 3], out[4 * i0], out[4 * i0 + 1], out[4 * i0 + 2]);
        const glm::dquat b(out[4 * i1 + 3], out[4 * i1], out[4 * i1 + 1], out[4 * i1 + 2]);
        q = glm::normalize(glm::slerp(a, b, u));
      }
    }
  glm::dmat4 r = glm::mat4_cast(q);
  r[3] = glm::dvec4(tr, 1.0);
  return r;
}

void world_matrices(const tinygltf::Model& m, int node, const glm::dmat4& parent, float t, std::vector<glm::dmat4>& out) {
  out[static_cast<std::size_t>(node)] = parent * local_at(m, node, t);
  for (const int c : m.nodes[static_cast<std::size_t>(node)].children) world_matrices(m, c, out[static_cast<std::size_t>(node)], t, out);
}

void expect_poses_round_trip(bool left) {
  const Run r = demo(left, 1.2);
  ASSERT_GE(r.snapshots.size(), 30u);
  const scenes::SessionModel& model = *r.run.model;
  const std::string glb = gltf_document(model, r.snapshots, true);
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromMemory(&m, &err, &warn, reinterpret_cast<const unsigned char*>(glb.data()),
                                          static_cast<unsigned>(glb.size())))
      << err;
  EXPECT_TRUE(err.empty() && warn.empty()) << err << warn;
  ASSERT_EQ(m.skins.size(), 1u);
  ASSERT_EQ(m.animations.size(), 1u);

  const avatar::HandMesh& mesh = *model.hand_mesh;
  avatar::SkinnedHand skinned = avatar::make_skinned_hand(mesh);
  double worst_object_m = 0.0, worst_hand_m = 0.0;
  for (const std::size_t k : {std::size_t{0}, r.snapshots.size() / 2, r.snapshots.size() - 1}) {
    const scenes::Snapshot& s = r.snapshots[k];
    std::vector<glm::dmat4> world(m.nodes.size(), glm::dmat4(1.0));
    for (const int root : m.scenes[0].nodes) world_matrices(m, root, glm::dmat4(1.0), static_cast<float>(s.time_s), world);
    // every object's vertices, as the run's pose places them
    for (std::size_t o = 0; o < model.scene.objects.size(); ++o) {
      const auto node = static_cast<std::size_t>(std::find_if(m.nodes.begin(), m.nodes.end(), [&](const tinygltf::Node& n) {
                                                   return n.name == model.scene.objects[o].name;
                                                 }) - m.nodes.begin());
      ASSERT_LT(node, m.nodes.size());
      const std::vector<float> p = values<float>(m, m.meshes[static_cast<std::size_t>(m.nodes[node].mesh)].primitives[0].attributes.at("POSITION"));
      for (std::size_t v = 0; v < p.size(); v += 3) {
        const glm::dvec3 local(p[v], p[v + 1], p[v + 2]);
        const glm::dvec3 expected = s.object_position_m[o] + s.object_orientation[o] * local;
        worst_object_m = std::max(worst_object_m, glm::length(glm::dvec3(world[node] * glm::dvec4(local, 1.0)) - expected));
      }
    }
    // every hand vertex skinned as glTF says (joint world times inverse bind), against avatar::skin_hand
    const tinygltf::Skin& skin = m.skins[0];
    const std::vector<float> ibm = values<float>(m, skin.inverseBindMatrices);
    const tinygltf::Primitive& hand = m.meshes[static_cast<std::size_t>(m.nodes[static_cast<std::size_t>(std::find_if(
                                                  m.nodes.begin(), m.nodes.end(), [](const tinygltf::Node& n) { return n.skin == 0; }) -
                                                                                                            m.nodes.begin())].mesh)].primitives[0];
    const std::vector<float> p = values<float>(m, hand.attributes.at("POSITION")), w = values<float>(m, hand.attributes.at("WEIGHTS_0"));
    const std::vector<std::uint8_t> j = values<std::uint8_t>(m, hand.attributes.at("JOINTS_0"));
    avatar::JointVector q;
    for (int i = 0; i < avatar::kJointCount; ++i) q[i] = s.joint_angles_rad[static_cast<std::size_t>(i)];
    avatar::skin_hand(mesh, q, s.wrist, skinned);
    for (std::size_t v = 0; v < p.size() / 3; ++v) {
      glm::dvec3 x(0.0);
      for (std::size_t c = 0; c < 4; ++c) {
        const std::size_t joint = j[4 * v + c];
        glm::dmat4 inverse_bind = glm::make_mat4(ibm.data() + 16 * joint);
        x += static_cast<double>(w[4 * v + c]) *
             glm::dvec3(world[static_cast<std::size_t>(skin.joints[joint])] * inverse_bind * glm::dvec4(p[3 * v], p[3 * v + 1], p[3 * v + 2], 1.0));
      }
      worst_hand_m = std::max(worst_hand_m, glm::length(x - skinned.positions_m[v]));
    }
  }
  std::printf("%s hand: glTF poses within %.3g m (objects) and %.3g m (skinned hand) of the run's\n", left ? "left" : "right",
              worst_object_m, worst_hand_m);
  EXPECT_LE(worst_object_m, 1e-6);
  EXPECT_LE(worst_hand_m, 1e-6);

  // the JSON form carries the same data inside
  const std::string gltf = gltf_document(model, r.snapshots, false);
  tinygltf::Model a;
  ASSERT_TRUE(loader.LoadASCIIFromString(&a, &err, &warn, gltf.data(), static_cast<unsigned>(gltf.size()), "")) << err;
  EXPECT_EQ(a.buffers[0].data, m.buffers[0].data);
}

TEST(Gltf, LeftHandRunLoadsBackWithItsPoses) { expect_poses_round_trip(true); }
TEST(Gltf, RightHandRunLoadsBackWithItsPoses) { expect_poses_round_trip(false); }

}  // namespace
}  // namespace graspsim::render
