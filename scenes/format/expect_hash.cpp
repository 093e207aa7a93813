// The golden state hash of a scene file: its spelling, and its rewrite in place.
#include "scenes/format/expect_hash.hpp"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "scenes/format/json_reader.hpp"

namespace graspsim::scenes {
namespace {

constexpr std::string_view kKey = "expect_hash";

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// Where the top-level object's members are in the text, found by a scan that knows only strings
// (with their escapes) and brackets: enough to rewrite one member and keep every other byte.
struct TopLevel {
  std::size_t first_key = std::string_view::npos;  ///< the first member's key (its opening quote)
  std::size_t last_end = std::string_view::npos;   ///< just past the last member's value
  std::size_t value_begin = std::string_view::npos, value_end = 0;  ///< expect_hash's value, quotes included
};

// Just past the string whose opening quote is at `i`; npos when it never closes.
std::size_t string_end(std::string_view text, std::size_t i) {
  for (std::size_t j = i + 1; j < text.size(); ++j) {
    if (text[j] == '\\') {
      ++j;
    } else if (text[j] == '"') {
      return j + 1;
    }
  }
  return std::string_view::npos;
}

// The key's text as JSON decodes it ("expect\u005fhash" is expect_hash too).
std::string decoded(std::string_view quoted) {
  try {
    const nlohmann::json j = nlohmann::json::parse(quoted);
    return j.is_string() ? j.get<std::string>() : std::string();
  } catch (const nlohmann::json::exception&) {
    return {};
  }
}

TopLevel scan(std::string_view text, const std::string& file) {
  TopLevel t;
  const auto fail = [&](const std::string& why) -> TopLevel {
    throw SceneError(file + ": cannot rewrite expect_hash: " + why);
  };
  std::size_t i = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // a byte-order mark, as the reader allows
  while (i < text.size() && is_space(text[i])) ++i;
  if (i >= text.size() || text[i] != '{') return fail("the file is not a JSON object");
  int depth = 0;
  bool key_next = false;  // at depth 1, the next string is a member's key
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (is_space(c)) continue;
    if (c == '"') {
      const std::size_t end = string_end(text, i);
      if (end == std::string_view::npos) return fail("a string never closes");
      if (depth == 1 && key_next) {
        if (t.first_key == std::string_view::npos) t.first_key = i;
        if (decoded(text.substr(i, end - i)) == kKey) {
          std::size_t v = end;
          while (v < text.size() && (is_space(text[v]) || text[v] == ':')) ++v;
          if (v >= text.size() || text[v] != '"') return fail("its value is not a string");
          t.value_begin = v;
          t.value_end = string_end(text, v);
          if (t.value_end == std::string_view::npos) return fail("a string never closes");
        }
        key_next = false;
      } else if (depth == 1) {
        t.last_end = end;
      }
      i = end - 1;
    } else if (c == '{' || c == '[') {
      if (++depth == 1) key_next = true;
    } else if (c == '}' || c == ']') {
      if (--depth == 0) {
        if (text.find_first_not_of(" \t\r\n", i + 1) != std::string_view::npos) return fail("text follows the object");
        if (t.first_key == std::string_view::npos) return fail("the object has no members");
        return t;
      }
      if (depth == 1) t.last_end = i + 1;
    } else if (c == ',') {
      if (depth == 1) key_next = true;
    } else if (depth == 1 && c != ':') {
      t.last_end = i + 1;  // a number, true, false or null, a character at a time
    }
  }
  return fail("the object never closes");
}

// The text a member is indented with: what stands between the line's start and the first key, or
// nothing when the first key shares the line of the opening brace.
std::string indentation(std::string_view text, std::size_t first_key) {
  const std::size_t line = text.rfind('\n', first_key);
  if (line == std::string_view::npos) return {};
  const std::string_view lead = text.substr(line + 1, first_key - line - 1);
  return lead.find_first_not_of(" \t") == std::string_view::npos ? std::string(lead) : std::string();
}

}  // namespace

std::optional<std::uint64_t> parse_state_hash(std::string_view text) {
  if (text.size() != 16) return std::nullopt;
  std::uint64_t h = 0;
  for (const char c : text) {
    const int digit = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
    if (digit < 0) return std::nullopt;
    h = h << 4 | static_cast<std::uint64_t>(digit);
  }
  return h;
}

std::string state_hash_text(std::uint64_t hash) {
  char text[20];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

std::string set_expect_hash(std::string_view text, std::uint64_t hash, const std::string& file) {
  const TopLevel t = scan(text, file);
  std::string value(1, '"');  // appended: GCC 12 misreads "\"" + a temporary here (-Wrestrict)
  value += state_hash_text(hash);
  value += '"';
  std::string out;
  if (t.value_begin != std::string_view::npos) {
    out = std::string(text.substr(0, t.value_begin)) + value + std::string(text.substr(t.value_end));
  } else {
    const std::string indent = indentation(text, t.first_key);
    const bool on_one_line = text.rfind('\n', t.first_key) == std::string_view::npos;
    out = std::string(text.substr(0, t.last_end)) + (on_one_line ? ", " : ",\n" + indent) + "\"" + std::string(kKey) +
          "\": " + value + std::string(text.substr(t.last_end));
  }
  // read back: the key holds the hash and nothing else moved (a scan that misread the file
  // must not write it)
  nlohmann::json before = parse_json(text, file), after = parse_json(out, file);
  const auto it = after.find(kKey);
  const bool holds = it != after.end() && it->is_string() && it->get<std::string>() == state_hash_text(hash);
  before.erase(std::string(kKey));
  after.erase(std::string(kKey));
  if (!holds || before != after) throw SceneError(file + ": cannot rewrite expect_hash: the rewritten text reads back otherwise");
  return out;
}

}  // namespace graspsim::scenes
