#pragma once
// Reading a scene's JSON with errors a user can act on: every error names the file, the JSON
// pointer of the value (RFC 6901, "/objects/2/shape/radius_m"), what was expected and what was
// found, on one line. Unknown keys are errors with the nearest known key suggested.
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

namespace graspsim::scenes {

/// A scene or mesh that cannot be used; the message is the whole one-line error.
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The known word nearest to `word` by edit distance, if it is near enough to be a misspelling
/// ("materails" -> "materials"); empty otherwise.
std::string nearest_word(std::string_view word, const std::vector<std::string_view>& known);

/// Parses JSON text; a syntax error names the line and column.
nlohmann::json parse_json(std::string_view text, const std::string& file);

/// One value of a document being read, with where it is.
class JsonValue {
 public:
  JsonValue(const nlohmann::json& value, std::string pointer, const std::string& file)
      : value_(&value), pointer_(std::move(pointer)), file_(&file) {}

  const nlohmann::json& raw() const { return *value_; }
  const std::string& pointer() const { return pointer_; }
  const std::string& file() const { return *file_; }

  /// Requires an object whose keys are all in `known`.
  void expect_keys(std::initializer_list<std::string_view> known) const;
  void expect_keys(const std::vector<std::string_view>& known) const;
  bool has(std::string_view key) const;
  /// A required member.
  JsonValue at(std::string_view key, std::string_view expected) const;
  /// An optional member.
  std::optional<JsonValue> find(std::string_view key) const;

  bool is_object() const { return value_->is_object(); }
  bool is_array() const { return value_->is_array(); }
  bool is_string() const { return value_->is_string(); }
  bool is_number() const { return value_->is_number(); }

  /// An array's elements (requires an array of `min` to `max` elements).
  std::vector<JsonValue> elements(std::string_view expected, std::size_t min = 0,
                                  std::size_t max = static_cast<std::size_t>(-1)) const;

  double number(std::string_view expected) const;  ///< any finite number
  double number_in(double lo, double hi, std::string_view expected) const;
  double positive(std::string_view expected) const;
  double non_negative(std::string_view expected) const;
  int integer_in(int lo, int hi, std::string_view expected) const;
  bool boolean() const;
  std::string string(std::string_view expected) const;
  /// A string that must be one of `choices` (the nearest is suggested).
  std::string choice(const std::vector<std::string_view>& choices) const;
  glm::dvec3 vec3(std::string_view expected) const;

  /// Throws SceneError "file: pointer: expected <expected>, found <what is there>".
  [[noreturn]] void fail(std::string_view expected) const;
  /// Throws SceneError "file: pointer: <message>".
  [[noreturn]] void fail_with(std::string_view message) const;

 private:
  const nlohmann::json* value_;
  std::string pointer_;
  const std::string* file_;
};

/// How a JSON value reads to a user: "-0.02", "a string \"abc\"", "an array of 2 values", ...
std::string describe_json(const nlohmann::json& value);

}  // namespace graspsim::scenes
