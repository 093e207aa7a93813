#pragma once
// The JSON of a glTF mesh, checked before tinygltf sees it. tinygltf's parser recurses once per
// nesting level, reads every image and every buffer it is told of, and accepts what glTF 2.0
// forbids; so the container and the text are checked here (the .glb header, nesting depth,
// duplicate keys, the asset version) and tinygltf is handed a reduced document that holds only
// the geometry: scenes, nodes, meshes, accessors and buffer views, never buffers or images.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace graspsim::scenes::gltf {

/// Deepest nesting of arrays and objects a glTF's JSON may have: the geometry needs 6 levels,
/// extras a few more; 15,000 levels overflowed tinygltf's recursive parser.
inline constexpr std::size_t kMaxJsonDepth = 64;

/// A .glb's JSON chunk and BIN chunk, or a .gltf's whole text (bin empty).
struct Container {
  std::string_view json;
  std::span<const unsigned char> bin;
  bool binary = false;
};

/// Splits a .glb (version 2, the lengths in its header and chunks consistent with the bytes) or
/// takes the bytes as .gltf text. Throws SceneError naming `file`.
Container split_container(std::span<const unsigned char> bytes, const std::string& file);

/// Throws SceneError naming `file` and the line if arrays and objects nest deeper than
/// kMaxJsonDepth. One pass, no recursion, no allocation: it runs on text nothing has parsed yet.
void require_nesting_at_most(std::string_view text, std::size_t max_depth, const std::string& file);

/// Parses the glTF's JSON: nesting checked first, then a key given twice in one object is an
/// error (glTF requires unique keys; nlohmann would keep the last silently).
nlohmann::json parse_gltf_json(std::string_view text, const std::string& file);

/// A buffer the document names: its JSON place, its `uri` (empty for a .glb's BIN chunk) and
/// its byteLength.
struct BufferRef {
  std::string pointer;
  std::string uri;
  std::uint64_t byte_length = 0;
};

/// What tinygltf is given, and the buffers it is not.
struct Reduced {
  std::string json_text;  ///< asset, scene, scenes, nodes, meshes (POSITION only), accessors, bufferViews
  std::vector<BufferRef> buffers;
  std::vector<bool> sparse;  ///< per accessor: sparse (not read; refused when a primitive uses it)
};

/// Checks asset.version (2.x; minVersion at most 2.0) and the types of the values the reader
/// uses, and builds the reduced document. Throws SceneError naming `file` and the JSON pointer.
Reduced reduce_document(const nlohmann::json& doc, bool binary, const std::string& file);

/// At most `max` characters of `s`, with "..." when cut: a 16 MB data URI is never echoed.
std::string excerpt(std::string_view s, std::size_t max = 40);

}  // namespace graspsim::scenes::gltf
