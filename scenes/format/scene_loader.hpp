#pragma once
// Scene files (JSON, SI units; scenes/README.md is the reference): read, validated and turned
// into a SceneDescription. Every error is a SceneError whose message is one line naming the
// file, the JSON pointer, what was expected and what was found.
#include <cstddef>
#include <string>
#include <string_view>

#include "scenes/format/scene.hpp"

namespace graspsim::scenes {

/// Scene files larger than this are refused before they are read.
inline constexpr std::size_t kMaxSceneFileBytes = std::size_t{16} << 20;
/// glTF meshes (.glb, .gltf and their buffers) larger than this are refused before they are read.
inline constexpr std::size_t kMaxMeshFileBytes = std::size_t{256} << 20;
/// Longest simulated run a scene may ask for (s): the whole run is recorded in memory.
inline constexpr double kMaxDurationS = 600.0;

/// Reads and validates the scene file at `path`; files it names (meshes, trajectories) are
/// found relative to its folder.
SceneDescription load_scene(const std::string& path);

/// The same from text: `file` names it in messages, `base_dir` resolves the files it names.
SceneDescription parse_scene(std::string_view text, const std::string& file, const std::string& base_dir);

}  // namespace graspsim::scenes
