#include "scenes/format/json_reader.hpp"

#include "haptics/numbers.hpp"

#include "haptics/registry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace graspsim::scenes {
namespace {

// RFC 6901: '~' and '/' inside a key are written ~0 and ~1.
std::string pointer_token(std::string_view key) {
  std::string out;
  for (const char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string shortened(std::string_view s, std::size_t max) {
  return s.size() <= max ? std::string(s) : std::string(s.substr(0, max)) + "...";
}

std::string quoted_list(const std::vector<std::string_view>& words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) out.append(", ");
    out.append(words[i]);
  }
  return out;
}

}  // namespace

std::string nearest_word(std::string_view word, const std::vector<std::string_view>& known) {
  // a word that begins a known one is a shortening of it ("gravity" for "gravity_m_per_s2")
  std::string best;
  if (word.size() >= 3) {
    for (const std::string_view k : known) {
      if (k.size() > word.size() && k.substr(0, word.size()) == word && (best.empty() || k.size() < best.size())) best = std::string(k);
    }
    if (!best.empty()) return best;
  }
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string_view k : known) {
    const std::size_t d = haptics::edit_distance(word, k);
    if (d < best_distance) {
      best_distance = d;
      best = std::string(k);
    }
  }
  return best;
}

nlohmann::json parse_json(std::string_view text, const std::string& file) {
  try {
    return nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based, just past the offending character
    const std::size_t at = e.byte == 0 ? 0 : std::min<std::size_t>(e.byte - 1, text.size());
    const std::size_t line = 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + at, '\n'));
    const std::size_t line_start = text.rfind('\n', at == 0 ? 0 : at - 1);
    const std::size_t column = line_start == std::string_view::npos || at == 0 ? at + 1 : at - line_start;
    std::string what = e.what();
    // nlohmann's text is "[json.exception.parse_error.101] parse error at line L, column C: why"
    if (const std::size_t colon = what.find(": "); colon != std::string::npos) what = what.substr(colon + 2);
    if (text.empty() || std::all_of(text.begin(), text.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); })) {
      throw SceneError(file + ": the file is empty: expected a JSON object (see scenes/README.md)");
    }
    throw SceneError(file + ": line " + std::to_string(line) + ", column " + std::to_string(column) +
                     ": not valid JSON: " + what);
  } catch (const nlohmann::json::exception& e) {
    // a number beyond a double's range ("number overflow parsing '1e999'") has no position
    std::string what = e.what();
    if (const std::size_t bracket = what.find("] "); bracket != std::string::npos) what = what.substr(bracket + 2);
    // ...so the line is found from the number it quotes
    std::string where;
    if (const std::size_t q = what.find('\''), r = what.rfind('\''); q != std::string::npos && r > q + 1) {
      if (const std::size_t at = text.find(what.substr(q + 1, r - q - 1)); at != std::string_view::npos)
        where = "line " + std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n')) + ": ";
    }
    throw SceneError(file + ": " + where + "not valid JSON: " + what);
  }
}

std::string describe_json(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::boolean:
      return v.get<bool>() ? "true" : "false";
    case nlohmann::json::value_t::string:
      return "the string \"" + shortened(v.get_ref<const std::string&>(), 40) + "\"";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
      return v.dump();
    case nlohmann::json::value_t::number_float: {
      // the shortest form that reads back exactly: 600.0000001 past a limit of 600 is not "600"
      return haptics::format_number(v.get<double>());
    }
    case nlohmann::json::value_t::array:
      return v.empty() ? "an empty array" : "an array of " + std::to_string(v.size()) + (v.size() == 1 ? " value" : " values");
    case nlohmann::json::value_t::object:
      return v.empty() ? "an empty object" : "an object";
    default:
      return "a value of another kind";
  }
}

void JsonValue::fail(std::string_view expected) const {
  throw SceneError(file() + ": " + (pointer_.empty() ? "/" : pointer_) + ": expected " + std::string(expected) +
                   ", found " + describe_json(*value_));
}

void JsonValue::fail_with(std::string_view message) const {
  throw SceneError(file() + ": " + (pointer_.empty() ? "/" : pointer_) + ": " + std::string(message));
}

void JsonValue::expect_keys(std::initializer_list<std::string_view> known) const {
  expect_keys(std::vector<std::string_view>(known));
}

void JsonValue::expect_keys(const std::vector<std::string_view>& known) const {
  if (!value_->is_object()) fail("an object with the keys " + quoted_list(known));
  for (const auto& item : value_->items()) {
    if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
    const std::string near = nearest_word(item.key(), known);
    const std::string where = pointer_ + "/" + pointer_token(item.key());
    throw SceneError(file() + ": " + where + ": unknown key \"" + shortened(item.key(), 40) + "\"" +
                     (near.empty() ? "" : " (did you mean \"" + near + "\"?)") + "; known keys here: " +
                     quoted_list(known));
  }
}

bool JsonValue::has(std::string_view key) const { return value_->is_object() && value_->contains(key); }

JsonValue JsonValue::at(std::string_view key, std::string_view expected) const {
  if (!value_->is_object()) fail("an object");
  const auto it = value_->find(key);
  if (it == value_->end()) {
    fail_with("missing key \"" + std::string(key) + "\": expected " + std::string(expected));
  }
  return JsonValue(*it, pointer_ + "/" + pointer_token(key), file());
}

std::optional<JsonValue> JsonValue::find(std::string_view key) const {
  if (!value_->is_object()) fail("an object");
  const auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return JsonValue(*it, pointer_ + "/" + pointer_token(key), file());
}

std::vector<JsonValue> JsonValue::elements(std::string_view expected, std::size_t min, std::size_t max) const {
  if (!value_->is_array() || value_->size() < min) fail(expected);
  // a count over the limit names the limit, not only what was expected
  if (value_->size() > max) fail(std::string(expected) + " (at most " + std::to_string(max) + ")");
  std::vector<JsonValue> out;
  out.reserve(value_->size());
  for (std::size_t i = 0; i < value_->size(); ++i) out.emplace_back((*value_)[i], pointer_ + "/" + std::to_string(i), file());
  return out;
}

double JsonValue::number(std::string_view expected) const {
  if (!value_->is_number()) fail(expected);
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail(expected);  // 1e999 parses as infinity
  return v;
}

double JsonValue::number_in(double lo, double hi, std::string_view expected) const {
  const double v = number(expected);
  if (!(v >= lo && v <= hi)) fail(expected);
  return v;
}

double JsonValue::positive(std::string_view expected) const {
  const double v = number(expected);
  if (!(v > 0.0)) fail(expected);
  return v;
}

double JsonValue::non_negative(std::string_view expected) const {
  const double v = number(expected);
  if (!(v >= 0.0)) fail(expected);
  return v;
}

int JsonValue::integer_in(int lo, int hi, std::string_view expected) const {
  if (!value_->is_number_integer() && !value_->is_number_unsigned()) {
    // 3.0 is an integer to a user
    if (!value_->is_number_float() || std::floor(value_->get<double>()) != value_->get<double>()) fail(expected);
  }
  const double v = value_->get<double>();
  if (!(v >= lo && v <= hi)) fail(expected);
  return static_cast<int>(v);
}

bool JsonValue::boolean() const {
  if (!value_->is_boolean()) fail("true or false");
  return value_->get<bool>();
}

std::string JsonValue::string(std::string_view expected) const {
  if (!value_->is_string()) fail(expected);
  return value_->get<std::string>();
}

std::string JsonValue::choice(const std::vector<std::string_view>& choices) const {
  const std::string expected = "one of " + quoted_list(choices);
  const std::string s = string(expected);
  if (std::find(choices.begin(), choices.end(), s) != choices.end()) return s;
  const std::string near = nearest_word(s, choices);
  std::string message = "\"";
  message += shortened(s, 40);
  message += "\" is not ";
  message += expected;
  if (!near.empty()) message += " (did you mean \"" + near + "\"?)";
  fail_with(message);
}

glm::dvec3 JsonValue::vec3(std::string_view expected) const {
  if (!value_->is_array() || value_->size() != 3) fail(std::string(expected) + " (an array [x, y, z])");
  glm::dvec3 out;
  for (int i = 0; i < 3; ++i) {
    out[i] = JsonValue((*value_)[static_cast<std::size_t>(i)], pointer_ + "/" + std::to_string(i), file()).number("a finite number");
  }
  return out;
}

}  // namespace graspsim::scenes
