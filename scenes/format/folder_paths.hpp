#pragma once
// Files kept to a folder: the one rule for every file a scene or a mesh names. A scene file is
// something people download and share, so a name in it is resolved against its own folder and
// refused when it is empty, holds a NUL byte, is absolute, or leaves the folder once normalised
// ("a/../../x") or once its symbolic links are followed (a link inside pointing outside). The
// name is a plain path: the callers decode it first when it is written otherwise (a glTF URI's
// percent escapes).
#include <filesystem>
#include <string>
#include <string_view>

namespace graspsim::scenes {

/// Whose folder it is, for the messages ("the mesh's folder"), and what the user allowed.
struct FolderRule {
  std::string_view owner;      ///< "scene" or "mesh"
  bool allow_outside = false;  ///< absolute names and names outside the folder are fine (a NUL still is not)
  std::string_view allow_hint;  ///< how the user allows that, for the messages ("--allow-outside-paths"); empty: no way
};

struct FolderPath {
  std::filesystem::path path;       ///< folder / name, normalised: the name as the user spelt it
  std::filesystem::path canonical;  ///< the same with symbolic links followed (what was checked)
  /// Why the name is refused, as words that follow it in an error ("leaves the scene's folder:
  /// ..."), with what to do; empty when it is not.
  std::string refusal;
};

/// Resolves `name` inside `folder` under `rule`; `folder` empty: this owner has no folder and
/// every name is refused (unless allowed outside and absolute).
FolderPath confine_to_folder(const std::filesystem::path& folder, std::string_view name, const FolderRule& rule);

}  // namespace graspsim::scenes
