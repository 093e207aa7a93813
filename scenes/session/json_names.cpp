// Names that are not UTF-8, written reversibly (see json_names.hpp).
#include "scenes/session/json_names.hpp"

#include <cstdio>

namespace graspsim::scenes {

// RFC 3629 section 4, the table of well-formed byte sequences
std::size_t utf8_length(std::string_view text, std::size_t i) {
  const auto at = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b = at(i);
  if (b < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
  if (b >= 0xC2 && b <= 0xDF) {
    n = 2;
  } else if (b >= 0xE0 && b <= 0xEF) {
    n = 3;
    if (b == 0xE0) lo = 0xA0;  // not overlong
    if (b == 0xED) hi = 0x9F;  // not a surrogate
  } else if (b >= 0xF0 && b <= 0xF4) {
    n = 4;
    if (b == 0xF0) lo = 0x90;  // not overlong
    if (b == 0xF4) hi = 0x8F;  // not past U+10FFFF
  } else {
    return 0;
  }
  if (i + n > text.size() || at(i + 1) < lo || at(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (at(i + k) < 0x80 || at(i + k) > 0xBF) return 0;
  return n;
}

namespace {

nlohmann::ordered_json escaped(const nlohmann::ordered_json& v) {
  if (v.is_string()) return escape_name(v.get_ref<const std::string&>());
  if (v.is_array()) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const auto& e : v) out.push_back(escaped(e));
    return out;
  }
  if (v.is_object()) {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    for (const auto& item : v.items()) out[escape_name(item.key())] = escaped(item.value());
    return out;
  }
  return v;
}

}  // namespace

std::string escape_name(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    if (text[i] == '\\') {
      out += "\\\\";
      ++i;
      continue;
    }
    const std::size_t n = utf8_length(text, i);
    if (n == 0) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned char>(text[i]));
      out += hex;
      ++i;
      continue;
    }
    out.append(text.substr(i, n));
    i += n;
  }
  return out;
}

std::string dump_with_names_escaped(const nlohmann::ordered_json& doc, int indent) {
  // every string is valid UTF-8 once escaped: the strict dump cannot throw
  return escaped(doc).dump(indent) + "\n";
}

}  // namespace graspsim::scenes
