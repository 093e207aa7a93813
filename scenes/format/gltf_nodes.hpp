#pragma once
// The node hierarchy of a glTF mesh: which meshes the default scene places, and where. glTF 2.0
// (section 3.5.2) makes the hierarchy a set of disjoint trees, so a node named as a child twice
// (the "each node names the next one twice" graph that instances a mesh 2^depth times) is
// refused, and so is a node matrix that is not affine.
#include <cstddef>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

namespace tinygltf {
class Model;
}

namespace graspsim::scenes::gltf {

/// Deepest node hierarchy read.
inline constexpr int kMaxNodeDepth = 64;
/// Most meshes one file may place (each node with a mesh is one).
inline constexpr std::size_t kMaxInstances = 10000;

/// A mesh placed by a node: the mesh's index and the node's transform to the scene root.
struct Instance {
  int mesh = -1;
  glm::dmat4 to_root{1.0};
};

/// The instances of the default scene (scene 0 without one), or every mesh once when the file has
/// no scenes. Throws SceneError naming `file` and the node's JSON pointer for a node that does
/// not exist, is a child twice or of two parents, a root that is also a child, a hierarchy deeper
/// than kMaxNodeDepth, more than kMaxInstances instances, or a matrix whose last row is not
/// 0 0 0 1.
std::vector<Instance> scene_instances(const tinygltf::Model& m, const std::string& file);

}  // namespace graspsim::scenes::gltf
