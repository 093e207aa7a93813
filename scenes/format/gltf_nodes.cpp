// The node hierarchy of a glTF mesh (see gltf_nodes.hpp).
#include "scenes/format/gltf_nodes.hpp"

#include <tiny_gltf.h>

#include <glm/gtc/quaternion.hpp>

#include "scenes/format/json_reader.hpp"

namespace graspsim::scenes::gltf {
namespace {

[[noreturn]] void fail(const std::string& file, const std::string& what) { throw SceneError(file + ": " + what); }

std::string node_place(std::size_t node) { return "/nodes/" + std::to_string(node); }

glm::dmat4 node_matrix(const tinygltf::Node& n, std::size_t index, const std::string& file) {
  if (n.matrix.size() == 16) {
    // column-major: the last row is elements 3, 7, 11 and 15
    if (n.matrix[3] != 0.0 || n.matrix[7] != 0.0 || n.matrix[11] != 0.0 || n.matrix[15] != 1.0) {
      fail(file, node_place(index) + "/matrix: the last row is not 0 0 0 1 (a glTF node matrix is an affine transform)");
    }
    glm::dmat4 t(1.0);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) t[c][r] = n.matrix[static_cast<std::size_t>(c * 4 + r)];
    return t;
  }
  glm::dmat4 t(1.0);
  if (n.translation.size() == 3) t[3] = glm::dvec4(n.translation[0], n.translation[1], n.translation[2], 1.0);
  glm::dmat4 r(1.0);
  if (n.rotation.size() == 4) {
    r = glm::mat4_cast(glm::normalize(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2])));
  }
  glm::dmat4 s(1.0);
  if (n.scale.size() == 3) s = glm::dmat4(glm::dvec4(n.scale[0], 0, 0, 0), glm::dvec4(0, n.scale[1], 0, 0), glm::dvec4(0, 0, n.scale[2], 0), glm::dvec4(0, 0, 0, 1));
  return t * r * s;
}

struct Walk {
  const tinygltf::Model& m;
  const std::string& file;
  std::vector<Instance> out;

  void node(std::size_t index, const glm::dmat4& parent, int depth) {
    if (depth > kMaxNodeDepth) {
      fail(file, node_place(index) + ": the node hierarchy is deeper than " + std::to_string(kMaxNodeDepth) + " levels");
    }
    const tinygltf::Node& n = m.nodes[index];
    const glm::dmat4 to_root = parent * node_matrix(n, index, file);
    if (n.mesh >= 0) {
      if (static_cast<std::size_t>(n.mesh) >= m.meshes.size()) fail(file, node_place(index) + "/mesh: names a mesh that does not exist");
      if (out.size() == kMaxInstances) {
        fail(file, "the default scene places more than " + std::to_string(kMaxInstances) + " meshes (at most " +
                       std::to_string(kMaxInstances) + " node instances are read)");
      }
      out.push_back({n.mesh, to_root});
    }
    for (const int child : n.children) node(static_cast<std::size_t>(child), to_root, depth + 1);
  }
};

}  // namespace

std::vector<Instance> scene_instances(const tinygltf::Model& m, const std::string& file) {
  Walk walk{m, file, {}};
  if (m.scenes.empty()) {
    // no scene graph: every mesh as it is
    for (std::size_t i = 0; i < m.meshes.size() && i < kMaxInstances + 1; ++i) walk.out.push_back({static_cast<int>(i), glm::dmat4(1.0)});
    if (walk.out.size() > kMaxInstances) fail(file, "more than " + std::to_string(kMaxInstances) + " meshes (at most that many are read)");
    return walk.out;
  }
  // Every node has one parent at most and none is its own child: the hierarchy is a set of trees,
  // so walking it from the scene's roots visits each node once (no cycles, no 2^depth blow-up).
  constexpr int kNone = -1, kRoot = -2;
  std::vector<int> parent(m.nodes.size(), kNone);
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    for (std::size_t k = 0; k < m.nodes[i].children.size(); ++k) {
      const int c = m.nodes[i].children[k];
      const std::string place = node_place(i) + "/children/" + std::to_string(k);
      if (c < 0 || static_cast<std::size_t>(c) >= m.nodes.size()) fail(file, place + ": names a node that does not exist");
      if (static_cast<std::size_t>(c) == i) fail(file, place + ": a node is its own child");
      if (parent[static_cast<std::size_t>(c)] != kNone) {
        fail(file, place + ": node " + std::to_string(c) + " is a child of node " + std::to_string(parent[static_cast<std::size_t>(c)]) +
                       " already (glTF node hierarchies are trees: one parent per node)");
      }
      parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
    }
  }
  const int scene = m.defaultScene >= 0 ? m.defaultScene : 0;
  if (static_cast<std::size_t>(scene) >= m.scenes.size()) fail(file, "/scene: the default scene does not exist");
  const std::vector<int>& roots = m.scenes[static_cast<std::size_t>(scene)].nodes;
  for (std::size_t k = 0; k < roots.size(); ++k) {
    const std::string place = "/scenes/" + std::to_string(scene) + "/nodes/" + std::to_string(k);
    const int r = roots[k];
    if (r < 0 || static_cast<std::size_t>(r) >= m.nodes.size()) fail(file, place + ": names a node that does not exist");
    int& p = parent[static_cast<std::size_t>(r)];
    if (p == kRoot) fail(file, place + ": node " + std::to_string(r) + " is named twice as a root of the scene");
    if (p != kNone) fail(file, place + ": node " + std::to_string(r) + " is a root of the scene and a child of node " + std::to_string(p));
    p = kRoot;
  }
  for (const int r : roots) walk.node(static_cast<std::size_t>(r), glm::dmat4(1.0), 0);
  return walk.out;
}

}  // namespace graspsim::scenes::gltf
