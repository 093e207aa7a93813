// The bytes of a glTF mesh's buffers, its files kept to its folder (see gltf_files.hpp). URIs are
// RFC 3986 relative references (glTF 2.0 section 3.3.4); base64 is RFC 4648 section 4.
#include "scenes/format/gltf_files.hpp"

#include <stdexcept>

#include "haptics/file_io.hpp"
#include "scenes/format/folder_paths.hpp"
#include "scenes/format/json_reader.hpp"

namespace graspsim::scenes::gltf {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void refuse(const std::string& file, const std::string& pointer, std::string_view uri, const std::string& why) {
  throw SceneError(file + ": " + pointer + ": the URI \"" + excerpt(uri) + "\" " + why);
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

int base64_digit(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

}  // namespace

fs::path resolve_in_folder(const fs::path& folder, std::string_view uri, const std::string& file, const std::string& pointer) {
  const std::size_t colon = uri.find(':'), slash = uri.find('/');
  if (colon != std::string_view::npos && (slash == std::string_view::npos || colon < slash)) {
    refuse(file, pointer, uri, "has a scheme (http:, file:, ...): only files beside the mesh and base64 data URIs are read");
  }
  std::string decoded;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] != '%') {
      decoded += uri[i];
      continue;
    }
    const int hi = i + 2 < uri.size() ? hex_digit(uri[i + 1]) : -1, lo = hi >= 0 ? hex_digit(uri[i + 2]) : -1;
    if (lo < 0) refuse(file, pointer, uri, "has a '%' not followed by two hex digits");
    decoded += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  if (decoded.find('\\') != std::string::npos) refuse(file, pointer, uri, "holds a backslash: separate folders with '/'");
  // the rest is the rule of every file a scene or mesh names (folder_paths.hpp)
  const FolderPath p = confine_to_folder(folder, decoded, {"mesh", false, {}});
  if (!p.refusal.empty()) refuse(file, pointer, uri, p.refusal);
  return p.canonical;
}

std::vector<unsigned char> decode_data_uri(std::string_view uri, std::uint64_t max_bytes, const std::string& file,
                                           const std::string& pointer) {
  std::string_view data = uri;
  bool known = false;
  for (const std::string_view prefix : {"data:application/octet-stream;base64,", "data:application/gltf-buffer;base64,"}) {
    if (data.substr(0, prefix.size()) == prefix) {
      data.remove_prefix(prefix.size());
      known = true;
      break;
    }
  }
  if (!known) refuse(file, pointer, uri, "is a data URI that is not base64 application/octet-stream or application/gltf-buffer");
  if (data.size() % 4 != 0) refuse(file, pointer, uri, "has base64 data whose length is not a multiple of 4 (cut short, or trailing garbage?)");
  const std::size_t pad = data.size() >= 2 && data[data.size() - 2] == '=' ? 2 : (!data.empty() && data.back() == '=' ? 1 : 0);
  const std::uint64_t bytes = data.size() / 4 * 3 - pad;
  if (bytes > max_bytes) {
    refuse(file, pointer, uri, "decodes to " + std::to_string(bytes) + " bytes, over the " + haptics::describe_bytes(max_bytes) +
                                   " left of the mesh's buffer limit");
  }
  std::vector<unsigned char> out;
  out.reserve(static_cast<std::size_t>(bytes));
  std::uint32_t acc = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const bool padding = i >= data.size() - pad;
    const int d = padding ? 0 : base64_digit(data[i]);
    if (d < 0) {
      refuse(file, pointer, uri, "has a character that is not base64 at position " + std::to_string(i) + " of its data (trailing garbage?)");
    }
    acc = acc << 6 | static_cast<std::uint32_t>(d);
    if (i % 4 == 3) {
      for (int k = 2; k >= 0; --k) out.push_back(static_cast<unsigned char>(acc >> (8 * k)));
      acc = 0;
    }
  }
  out.resize(static_cast<std::size_t>(bytes));
  return out;
}

BufferStore::BufferStore(fs::path folder, const std::string& file, OpenObserver observer)
    : folder_(std::move(folder)), file_(&file), observer_(std::move(observer)) {}

std::span<const unsigned char> BufferStore::external(const BufferRef& b) {
  const std::string pointer = b.pointer + "/uri";
  const fs::path path = resolve_in_folder(folder_, b.uri, *file_, pointer);
  auto it = files_.find(path);
  if (it == files_.end()) {
    if (observer_) observer_(path);
    try {
      std::string bytes = haptics::read_regular_file(path.string(), static_cast<std::size_t>(remaining()), "glTF buffer");
      total_ += bytes.size();
      it = files_.emplace(path, std::move(bytes)).first;
    } catch (const std::invalid_argument& e) {
      refuse(*file_, pointer, b.uri, std::string("cannot be read (") + e.what() + "; the buffers of one mesh may hold " +
                                          haptics::describe_bytes(kMaxBufferBytes) + " in all)");
    }
  }
  return {reinterpret_cast<const unsigned char*>(it->second.data()), it->second.size()};
}

std::vector<std::span<const unsigned char>> BufferStore::load(const std::vector<BufferRef>& buffers, std::span<const unsigned char> bin) {
  std::vector<std::span<const unsigned char>> out;
  for (const BufferRef& b : buffers) {
    std::span<const unsigned char> data;
    if (b.uri.empty()) {
      // the .glb's BIN chunk: up to 3 bytes of padding after the buffer
      if (b.byte_length > bin.size() || bin.size() - b.byte_length > 3) {
        throw SceneError(*file_ + ": " + b.pointer + "/byteLength: " + std::to_string(b.byte_length) +
                         " bytes, and the .glb's BIN chunk holds " + std::to_string(bin.size()) + " (a truncated file?)");
      }
      out.push_back(bin.first(static_cast<std::size_t>(b.byte_length)));
      continue;
    }
    if (b.uri.rfind("data:", 0) == 0) {
      decoded_.push_back(decode_data_uri(b.uri, remaining(), *file_, b.pointer + "/uri"));
      total_ += decoded_.back().size();
      data = decoded_.back();
    } else {
      data = external(b);
    }
    if (data.size() != b.byte_length) {
      throw SceneError(*file_ + ": " + b.pointer + "/byteLength: " + std::to_string(b.byte_length) + " bytes, and the buffer \"" +
                       excerpt(b.uri) + "\" holds " + std::to_string(data.size()) + " (a truncated or mismatched file?)");
    }
    out.push_back(data);
  }
  return out;
}

}  // namespace graspsim::scenes::gltf
