#pragma once
// The bytes of a glTF mesh's buffers, with its files kept to its folder. A mesh is something
// people download and share: the files it names are resolved against its own folder (after
// percent-decoding and normalising, symlinks followed) and refused if they leave it, if they are
// absolute, name a scheme or hold a NUL byte. Each file is read once however many buffers name
// it, and the buffers one mesh pulls in are capped in total. Images are never opened.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "scenes/format/gltf_json.hpp"
#include "scenes/format/scene_loader.hpp"

namespace graspsim::scenes::gltf {

/// The most bytes of buffers (files and data URIs) one mesh may pull in.
inline constexpr std::uint64_t kMaxBufferBytes = kMaxMeshFileBytes;

/// Told the path of every file the mesh reader opens, before it is opened (tests trace them).
using OpenObserver = std::function<void(const std::filesystem::path&)>;

/// The file `uri` names, resolved inside `folder`. Throws SceneError "file: pointer: ..." naming
/// the URI (an excerpt) when it is absolute, has a scheme, holds a NUL byte or a bad percent
/// escape, or resolves (symlinks followed) outside the folder; `folder` empty refuses every file.
std::filesystem::path resolve_in_folder(const std::filesystem::path& folder, std::string_view uri, const std::string& file,
                                        const std::string& pointer);

/// The bytes of a base64 data URI (application/octet-stream or application/gltf-buffer), decoded
/// strictly: only the base64 alphabet, '=' padding only at the end, nothing after it.
std::vector<unsigned char> decode_data_uri(std::string_view uri, std::uint64_t max_bytes, const std::string& file,
                                           const std::string& pointer);

/// Holds the bytes of a mesh's buffers while its geometry is read.
class BufferStore {
 public:
  /// `folder`: where the mesh's files must be (empty: external files are refused).
  BufferStore(std::filesystem::path folder, const std::string& file, OpenObserver observer);

  /// One span per buffer, each exactly its byteLength; `bin` is a .glb's BIN chunk.
  std::vector<std::span<const unsigned char>> load(const std::vector<BufferRef>& buffers, std::span<const unsigned char> bin);

 private:
  std::span<const unsigned char> external(const BufferRef& b);
  std::uint64_t remaining() const { return kMaxBufferBytes - total_; }

  std::filesystem::path folder_;
  const std::string* file_;
  OpenObserver observer_;
  std::map<std::filesystem::path, std::string> files_;  // canonical path -> bytes: each file read once
  std::vector<std::vector<unsigned char>> decoded_;      // data URIs
  std::uint64_t total_ = 0;
};

}  // namespace graspsim::scenes::gltf
