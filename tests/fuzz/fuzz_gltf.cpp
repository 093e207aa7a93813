// libFuzzer harness: the glTF mesh reader of scene objects (parse_gltf_mesh) and the solid check.
// Random bytes rarely make a valid buffer with a lying accessor, so the fuzzer also mutates the
// structure: it parses a .gltf (or a .glb's JSON chunk), sets the numbers the bounds checks and the
// node walk depend on (counts, offsets, strides, indices, children, matrices) to values near the
// edges of their types, and writes the file back; seeds are in corpus/gltf (make_hostile_gltf.py).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <span>
#include <string>

#include "scenes/format/gltf_mesh.hpp"
#include "scenes/format/json_reader.hpp"
#include <nlohmann/json.hpp>

#include "scenes/format/gltf_json.hpp"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size) __attribute__((weak));

namespace {

using nlohmann::json;

std::int64_t edge_value(std::minstd_rand& rng) {
  static const std::uint64_t values[] = {0, 1, 2, 3, 4, 7, 8, 12, 16, 252, 255, 256, 65535, 65536,
                                         (1ull << 31) - 1, (1ull << 32) - 1, 1ull << 32, 1ull << 62, 1ull << 63,
                                         ~0ull, ~0ull - 7, ~0ull - 15, ~0ull / 12 + 1, ~0ull / 4 + 1};
  return static_cast<std::int64_t>(values[rng() % std::size(values)]);
}

void set_number(json& o, const char* key, std::minstd_rand& rng) {
  if (rng() % 6 == 0) o[key] = -1;
  else if (rng() % 3 == 0) o[key] = rng() % 64;
  else o[key] = static_cast<std::uint64_t>(edge_value(rng));
}

// One structural edit of a parsed glTF document.
void mutate(json& doc, std::minstd_rand& rng) {
  static const char* sections[] = {"accessors", "bufferViews", "nodes", "scenes", "meshes", "buffers"};
  const char* section = sections[rng() % std::size(sections)];
  json& list = doc[section];
  if (!list.is_array() || list.empty()) {
    list = json::array({json::object()});
  }
  json& e = list[rng() % list.size()];
  if (!e.is_object()) e = json::object();
  switch (rng() % 4) {
    case 0:  // a copy of the element, appended: indices past the old end become valid
      list.push_back(e);
      return;
    case 1:
      if (std::string(section) == "nodes") {
        json& children = e["children"];
        if (!children.is_array()) children = json::array();
        children.push_back(rng() % (list.size() + 1));  // a second parent, a cycle, a node twice
        return;
      }
      break;
    case 2:
      if (std::string(section) == "nodes") {
        json m = json::array();
        for (int i = 0; i < 16; ++i) m.push_back(i % 5 == 0 ? 1.0 : (rng() % 8 == 0 ? static_cast<double>(rng() % 3) : 0.0));
        e["matrix"] = m;
        return;
      }
      break;
    default:
      break;
  }
  static const char* keys[] = {"count", "byteOffset", "byteLength", "byteStride", "buffer", "bufferView", "mesh", "indices", "scene"};
  set_number(e, keys[rng() % std::size(keys)], rng);
}

std::uint32_t le32(const std::uint8_t* p) { return p[0] | p[1] << 8 | p[2] << 16 | static_cast<std::uint32_t>(p[3]) << 24; }
void put32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>(v >> (8 * i)));
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size, unsigned int seed) {
  std::minstd_rand rng(seed);
  const bool glb = size >= 20 && std::memcmp(data, "glTF", 4) == 0;
  std::size_t json_at = 0, json_size = size;
  if (glb) {
    json_at = 20;
    json_size = std::min<std::size_t>(le32(data + 12), size - 20);
  }
  const std::string_view text(reinterpret_cast<const char*>(data) + json_at, json_size);
  json doc;
  try {
    // dumping a deeply nested document recurses: leave those to the byte mutator
    graspsim::scenes::gltf::require_nesting_at_most(text, graspsim::scenes::gltf::kMaxJsonDepth, "");
    doc = json::parse(text);
  } catch (const std::exception&) {
  }
  if (!doc.is_object() || rng() % 4 == 0) return LLVMFuzzerMutate(data, size, max_size);
  mutate(doc, rng);
  std::string out = doc.dump();
  if (glb) {
    out.append((4 - out.size() % 4) % 4, ' ');
    const std::size_t rest_at = json_at + json_size;  // the BIN chunk and whatever follows, as it was
    std::string file = "glTF";
    put32(file, 2);
    put32(file, static_cast<std::uint32_t>(20 + out.size() + (size - rest_at)));
    put32(file, static_cast<std::uint32_t>(out.size()));
    put32(file, 0x4E4F534A);
    file += out;
    file.append(reinterpret_cast<const char*>(data) + rest_at, size - rest_at);
    out = std::move(file);
  }
  if (out.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::memcpy(data, out.data(), out.size());
  return out.size();
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace graspsim::scenes;
  try {
    // no folder: a fuzzed file may name no file on this machine, only data URIs and a BIN chunk
    const LoadedMesh mesh = parse_gltf_mesh(std::span<const unsigned char>(data, size), "fuzz.glb", "");
    for (const auto& t : mesh.triangles) {
      for (const std::uint32_t v : t) {
        if (v >= mesh.vertices_m.size()) __builtin_trap();  // every index the reader gives is in range
      }
    }
    if (mesh.triangles.size() > kMaxGltfTriangles || mesh.vertices_m.size() > 3 * kMaxGltfTriangles) __builtin_trap();
    require_solid_mesh(mesh, "fuzz.glb");
  } catch (const SceneError& e) {
    if (std::strlen(e.what()) > 1000 || std::strchr(e.what(), '\n') != nullptr) __builtin_trap();  // one short line
  }
  return 0;
}
