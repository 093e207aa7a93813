#pragma once
// Triangle meshes from glTF 2.0 files (tinygltf): every triangle primitive of the default scene,
// node transforms applied, in metres. A mesh an object is made of must be a solid: closed,
// consistently wound outwards, with volume; anything else is a SceneError naming the file.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace graspsim::scenes {

/// Most triangles one glTF file may give after instancing (and three vertices each): counted
/// from the accessors before any is read.
inline constexpr std::uint64_t kMaxGltfTriangles = 2'000'000;
/// Largest extent a mesh may have once scaled, m: the scene loader's limit for primitive sizes
/// (a mesh in millimetres read as metres is 1000 times too large; give its scale).
inline constexpr double kMaxMeshExtentM = 10.0;
/// Smallest extent, m (as a primitive's smallest size).
inline constexpr double kMinMeshExtentM = 1e-5;

struct GltfReadOptions {
  /// Told every file the reader opens, before it is opened (tests trace the opens with it).
  std::function<void(const std::filesystem::path&)> on_open;
};

struct LoadedMesh {
  std::vector<glm::dvec3> vertices_m;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// Reads a .glb or .gltf file; the buffers it names must be in its folder (gltf_files.hpp), its
/// images are never opened. Throws SceneError naming the file and the JSON place for a missing,
/// non-regular, oversized, truncated or corrupt file, one that breaks a rule of glTF 2.0 the
/// reader relies on, one over the limits above, or one without triangles.
LoadedMesh load_gltf_mesh(const std::string& path, const GltfReadOptions& options = {});

/// The same from the bytes of a .glb or .gltf; `base_dir` is the folder its files must be in
/// (empty: it may name none, only data URIs and a .glb's BIN chunk).
LoadedMesh parse_gltf_mesh(std::span<const unsigned char> bytes, const std::string& file, const std::string& base_dir,
                           const GltfReadOptions& options = {});

/// Throws SceneError naming `file` unless the mesh is a solid: finite vertices, an extent from
/// kMinMeshExtentM to kMaxMeshExtentM, no zero-area triangle, closed (every edge shared by two
/// triangles, once each way), and a positive volume (outward winding) above min_volume_m3.
void require_solid_mesh(const LoadedMesh& mesh, const std::string& file, double min_volume_m3 = 1e-12);

/// Signed volume enclosed by the triangles (positive for outward winding), m^3.
double enclosed_volume_m3(const LoadedMesh& mesh);

}  // namespace graspsim::scenes
