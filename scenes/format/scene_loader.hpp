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
/// Longest simulated run a scene may ask for (s): a day. The recording streams to disk, so memory
/// does not grow with it; the run is refused before it starts if the disk cannot hold it.
inline constexpr double kMaxDurationS = 86400.0;

/// What the user allows a scene beyond the rule.
struct LoadOptions {
  /// Files the scene names may be absolute or outside its folder (graspsim's
  /// --allow-outside-paths); an empty name or one holding a NUL byte is still refused, and a
  /// mesh's own buffers stay in the mesh's folder.
  bool allow_outside_paths = false;
};

/// Reads and validates the scene file at `path`. Every file it names (meshes, convex parts,
/// trajectories, a replayed log, the Falcon's firmware) is found in its folder and must stay
/// there: an absolute name, one that leaves the folder once normalised or once its symbolic
/// links are followed, an empty one or one holding a NUL byte is a SceneError naming the key
/// (folder_paths.hpp), unless `options` allows outside paths.
SceneDescription load_scene(const std::string& path, const LoadOptions& options = {});

/// A file a loaded scene read or names, and what it is ("the mesh of \"mug\"", "the trajectory of
/// finger 0", ...), for a caller that must not write onto any of them.
struct NamedFile {
  std::string what;
  std::string path;
};
/// Every file `scene` was read from or names: the scene itself, meshes, convex parts files,
/// trajectory files, and the device options that name a file (a replayed log, firmware).
std::vector<NamedFile> files_of(const SceneDescription& scene);

/// The same from text: `file` names it in messages, `base_dir` is its folder (empty: the
/// current folder).
SceneDescription parse_scene(std::string_view text, const std::string& file, const std::string& base_dir,
                             const LoadOptions& options = {});

}  // namespace graspsim::scenes
