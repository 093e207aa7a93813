#pragma once
// Triangle meshes from glTF 2.0 files (tinygltf): every triangle primitive of the default scene,
// node transforms applied, in metres. A mesh an object is made of must be a solid: closed,
// consistently wound outwards, with volume; anything else is a SceneError naming the file.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace graspsim::scenes {

struct LoadedMesh {
  std::vector<glm::dvec3> vertices_m;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// Reads a .glb or .gltf file (external buffers are read relative to it, each under the mesh
/// size limit of scene_loader.hpp). Throws SceneError for a missing, non-regular, oversized,
/// truncated or corrupt file, or one without triangles.
LoadedMesh load_gltf_mesh(const std::string& path);

/// The same from the bytes of a .glb (or the text of a .gltf with embedded buffers).
LoadedMesh parse_gltf_mesh(std::span<const unsigned char> bytes, const std::string& file, const std::string& base_dir);

/// Throws SceneError naming `file` unless the mesh is a solid: finite vertices, no zero-area
/// triangle, closed (every edge shared by two triangles, once each way), and a positive volume
/// (outward winding) above min_volume_m3.
void require_solid_mesh(const LoadedMesh& mesh, const std::string& file, double min_volume_m3 = 1e-12);

/// Signed volume enclosed by the triangles (positive for outward winding), m^3.
double enclosed_volume_m3(const LoadedMesh& mesh);

}  // namespace graspsim::scenes
