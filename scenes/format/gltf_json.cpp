// The JSON of a glTF mesh, checked before tinygltf sees it (see gltf_json.hpp; the rules are the
// glTF 2.0 specification's, Khronos 2021, sections 3.5 "JSON encoding" and 4.4 "GLB").
#include "scenes/format/gltf_json.hpp"

#include <algorithm>
#include <climits>
#include <cstring>
#include <limits>
#include <set>

#include "scenes/format/json_reader.hpp"

namespace graspsim::scenes::gltf {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& file, const std::string& what) { throw SceneError(file + ": " + what); }

std::uint32_t le32(std::span<const unsigned char> b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | static_cast<std::uint32_t>(b[at + 1]) << 8 |
         static_cast<std::uint32_t>(b[at + 2]) << 16 | static_cast<std::uint32_t>(b[at + 3]) << 24;
}

constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"

// Whole numbers up to 2^64 - 1 (sizes and offsets): nlohmann keeps them exact.
std::uint64_t unsigned_at(const JsonValue& v, std::string_view expected) {
  if (v.raw().is_number_unsigned()) return v.raw().get<std::uint64_t>();
  if (v.raw().is_number_integer() && v.raw().get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(v.raw().get<std::int64_t>());
  v.fail(expected);
}

int index_at(const JsonValue& v) { return v.integer_in(0, INT_MAX, "an index (a whole number from 0)"); }

json indices(const JsonValue& v) {
  json out = json::array();
  for (const JsonValue& e : v.elements("an array of indices")) out.push_back(index_at(e));
  return out;
}

json numbers(const JsonValue& v, std::size_t n, std::string_view expected) {
  json out = json::array();
  for (const JsonValue& e : v.elements(expected, n, n)) out.push_back(e.number(expected));
  return out;
}

// Copies the optional member `key` of `from` through `convert`.
template <typename Convert>
void copy(const JsonValue& from, std::string_view key, json& to, Convert convert) {
  if (const auto m = from.find(key)) to[std::string(key)] = convert(*m);
}

std::vector<JsonValue> array_of_objects(const JsonValue& doc, std::string_view key) {
  std::vector<JsonValue> out;
  if (const auto a = doc.find(key)) {
    for (const JsonValue& e : a->elements("an array of objects")) {
      if (!e.is_object()) e.fail("an object");
      out.push_back(e);
    }
  }
  return out;
}

void check_asset(const JsonValue& doc) {
  const JsonValue asset = doc.at("asset", "the asset object with \"version\": \"2.0\"");
  const JsonValue version = asset.at("version", "\"2.0\"");
  const std::string v = version.string("a glTF version \"2.x\"");
  if (v.size() < 3 || v.compare(0, 2, "2.") != 0 || !std::all_of(v.begin() + 2, v.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    version.fail("a glTF version \"2.x\" (only glTF 2.0 is read)");
  }
  if (const auto min = asset.find("minVersion")) {
    if (min->string("a minimum version \"2.0\"") != "2.0") min->fail("a minimum version of \"2.0\" (this reader implements glTF 2.0)");
  }
}

json reduce_node(const JsonValue& n) {
  if (n.has("matrix") && (n.has("translation") || n.has("rotation") || n.has("scale"))) {
    n.fail_with("a node with both \"matrix\" and translation, rotation or scale (glTF allows one or the other)");
  }
  json out = json::object();
  copy(n, "children", out, indices);
  copy(n, "mesh", out, index_at);
  copy(n, "matrix", out, [](const JsonValue& m) { return numbers(m, 16, "a 4x4 matrix of 16 numbers"); });
  copy(n, "translation", out, [](const JsonValue& m) { return numbers(m, 3, "a translation of 3 numbers"); });
  copy(n, "rotation", out, [](const JsonValue& m) { return numbers(m, 4, "a quaternion of 4 numbers"); });
  copy(n, "scale", out, [](const JsonValue& m) { return numbers(m, 3, "a scale of 3 numbers"); });
  return out;
}

json reduce_mesh(const JsonValue& m) {
  json primitives = json::array();
  for (const JsonValue& p : m.at("primitives", "an array of primitives").elements("an array of at least one primitive", 1)) {
    json out = json::object();
    json attributes = json::object();
    // only the positions are used: the other attributes are neither read nor checked
    const JsonValue a = p.at("attributes", "an object of attributes");
    if (!a.is_object()) a.fail("an object of attributes");
    copy(a, "POSITION", attributes, index_at);
    out["attributes"] = attributes;
    copy(p, "indices", out, index_at);
    copy(p, "mode", out, [](const JsonValue& v) { return v.integer_in(0, 6, "a primitive mode from 0 to 6"); });
    primitives.push_back(out);
  }
  return json{{"primitives", primitives}};
}

json reduce_accessor(const JsonValue& a) {
  constexpr std::string_view kSize = "a whole number from 0 to 2^64 - 1";
  json out = json::object();
  copy(a, "bufferView", out, index_at);
  copy(a, "byteOffset", out, [&](const JsonValue& v) { return unsigned_at(v, kSize); });
  out["componentType"] = a.at("componentType", "a component type (5126 for float)").integer_in(5120, 5126, "a component type from 5120 to 5126");
  out["count"] = unsigned_at(a.at("count", "the number of elements"), kSize);
  out["type"] = a.at("type", "an element type (\"VEC3\", \"SCALAR\", ...)").string("an element type");
  copy(a, "normalized", out, [](const JsonValue& v) { return v.boolean(); });
  return out;
}

json reduce_buffer_view(const JsonValue& v) {
  constexpr std::string_view kSize = "a whole number from 0 to 2^64 - 1";
  json out = json::object();
  out["buffer"] = index_at(v.at("buffer", "the index of a buffer"));
  copy(v, "byteOffset", out, [&](const JsonValue& x) { return unsigned_at(x, kSize); });
  out["byteLength"] = unsigned_at(v.at("byteLength", "the length in bytes"), kSize);
  copy(v, "byteStride", out, [](const JsonValue& x) { return x.integer_in(4, 252, "a byte stride from 4 to 252"); });
  return out;
}

}  // namespace

std::string excerpt(std::string_view s, std::size_t max) {
  std::string out;
  for (const char c : s.substr(0, std::min(s.size(), max))) {
    const auto u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u == 0x7f) ? '?' : c;  // a control character never reaches the terminal raw
  }
  return s.size() > max ? out + "..." : out;
}

Container split_container(std::span<const unsigned char> bytes, const std::string& file) {
  Container c;
  if (bytes.size() < 4 || std::memcmp(bytes.data(), "glTF", 4) != 0) {
    c.json = std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    return c;
  }
  c.binary = true;
  if (bytes.size() < 20) fail(file, "a .glb shorter than its 12-byte header and first chunk header (a truncated file?)");
  const std::uint32_t version = le32(bytes, 4);
  if (version != 2) fail(file, "a .glb of version " + std::to_string(version) + ": only glTF 2.0 (.glb version 2) is read");
  const std::uint64_t length = le32(bytes, 8);
  if (length != bytes.size()) {
    fail(file, "the .glb header gives a length of " + std::to_string(length) + " bytes, the file has " + std::to_string(bytes.size()) +
                   " (a truncated or padded file?)");
  }
  const std::uint64_t json_length = le32(bytes, 12);
  if (le32(bytes, 16) != kChunkJson) fail(file, "the .glb's first chunk is not its JSON chunk");
  if (json_length > length - 20) fail(file, "the .glb's JSON chunk runs past the end of the file (a truncated file?)");
  c.json = std::string_view(reinterpret_cast<const char*>(bytes.data()) + 20, static_cast<std::size_t>(json_length));
  const std::uint64_t bin_at = 20 + json_length;
  if (length - bin_at >= 8 && le32(bytes, static_cast<std::size_t>(bin_at) + 4) == kChunkBin) {
    const std::uint64_t bin_length = le32(bytes, static_cast<std::size_t>(bin_at));
    if (bin_length > length - bin_at - 8) fail(file, "the .glb's BIN chunk runs past the end of the file (a truncated file?)");
    c.bin = bytes.subspan(static_cast<std::size_t>(bin_at) + 8, static_cast<std::size_t>(bin_length));
  }
  return c;
}

void require_nesting_at_most(std::string_view text, std::size_t max_depth, const std::string& file) {
  std::size_t depth = 0, line = 1;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (c == '\n') ++line;
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        fail(file, "line " + std::to_string(line) + ": JSON nested deeper than " + std::to_string(max_depth) +
                       " levels of arrays and objects (the most a glTF mesh may have here)");
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

nlohmann::json parse_gltf_json(std::string_view text, const std::string& file) {
  require_nesting_at_most(text, kMaxJsonDepth, file);
  // Where the parser is, for the pointer of a duplicate key: one frame per open array or object.
  struct Frame {
    bool object = false;
    std::set<std::string> keys;
    std::string key;
    std::size_t index = 0;
  };
  std::vector<Frame> frames;
  const auto where = [&frames] {
    std::string p;
    for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
      p += '/';
      p += frames[i].object ? excerpt(frames[i].key) : std::to_string(frames[i].index);
    }
    return p;
  };
  const auto element_done = [&frames] {
    if (!frames.empty() && !frames.back().object) ++frames.back().index;
  };
  const json::parser_callback_t track = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        frames.push_back(Frame{event == json::parse_event_t::object_start, {}, {}, 0});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames.pop_back();
        element_done();
        break;
      case json::parse_event_t::key: {
        Frame& f = frames.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second) {
          fail(file, excerpt(where(), 200) + "/" + excerpt(f.key) + ": the key \"" + excerpt(f.key) + "\" is given twice in one object (glTF keys are unique)");
        }
        break;
      }
      case json::parse_event_t::value:
        element_done();
        break;
    }
    return true;
  };
  try {
    return json::parse(text.begin(), text.end(), track);
  } catch (const json::exception&) {
  }
  // the reader of scene files says where the syntax error is; its excerpt of the text is cut short
  try {
    parse_json(text, file);
  } catch (const SceneError& e) {
    throw SceneError(excerpt(e.what(), 300));
  }
  fail(file, "not valid JSON");
}

Reduced reduce_document(const nlohmann::json& doc, bool binary, const std::string& file) {
  const JsonValue root(doc, "", file);
  if (!root.is_object()) root.fail("a glTF 2.0 JSON object");
  check_asset(root);
  json out = json::object();
  out["asset"] = json{{"version", "2.0"}};
  copy(root, "scene", out, index_at);
  json scenes = json::array();
  for (const JsonValue& s : array_of_objects(root, "scenes")) {
    json o = json::object();
    copy(s, "nodes", o, indices);
    scenes.push_back(o);
  }
  json nodes = json::array(), meshes = json::array(), accessors = json::array(), views = json::array();
  for (const JsonValue& n : array_of_objects(root, "nodes")) nodes.push_back(reduce_node(n));
  for (const JsonValue& m : array_of_objects(root, "meshes")) meshes.push_back(reduce_mesh(m));
  Reduced r;
  for (const JsonValue& a : array_of_objects(root, "accessors")) {
    accessors.push_back(reduce_accessor(a));
    r.sparse.push_back(a.has("sparse"));
  }
  for (const JsonValue& v : array_of_objects(root, "bufferViews")) views.push_back(reduce_buffer_view(v));
  out["scenes"] = scenes;
  out["nodes"] = nodes;
  out["meshes"] = meshes;
  out["accessors"] = accessors;
  out["bufferViews"] = views;
  for (const JsonValue& b : array_of_objects(root, "buffers")) {
    BufferRef ref;
    ref.pointer = b.pointer();
    ref.byte_length = unsigned_at(b.at("byteLength", "the length in bytes"), "a whole number from 0 to 2^64 - 1");
    if (const auto uri = b.find("uri")) {
      ref.uri = uri->string("a URI (a file name beside the mesh, or a base64 data URI)");
      if (ref.uri.empty()) uri->fail("a URI (a file name beside the mesh, or a base64 data URI)");
    } else if (!binary || !r.buffers.empty()) {
      b.fail_with("a buffer without \"uri\" (only the first buffer of a .glb may be its BIN chunk)");
    }
    r.buffers.push_back(std::move(ref));
  }
  r.json_text = out.dump();
  return r;
}

}  // namespace graspsim::scenes::gltf
