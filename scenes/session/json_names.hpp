#pragma once
// Names that are not UTF-8 in the JSON a run writes (summary.json, `check --json`). A file or
// device name on Linux is any bytes; JSON text is UTF-8. Rather than lose a name (U+FFFD in place
// of the byte cannot be undone) every string is written by one reversible rule: a backslash is
// doubled, and each byte that is not part of a well-formed UTF-8 sequence (RFC 3629: no overlong
// forms, no surrogates, nothing past U+10FFFF) becomes the four characters \xHH (upper-case
// hex). Valid UTF-8 without a backslash, every ordinary name, is written as it is. To read a
// name back: "\\" is a backslash, "\x" and two hex digits is that byte.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace graspsim::scenes {

/// The length of the well-formed UTF-8 sequence starting at byte i of `text` (RFC 3629: no
/// overlong forms, no surrogates, nothing past U+10FFFF), or 0 if none starts there.
std::size_t utf8_length(std::string_view text, std::size_t i);

/// `text` under the rule above.
std::string escape_name(std::string_view text);

/// `doc` as JSON text indented by `indent`, its strings and keys written under the rule.
std::string dump_with_names_escaped(const nlohmann::ordered_json& doc, int indent = 2);

}  // namespace graspsim::scenes
