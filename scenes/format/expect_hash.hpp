#pragma once
// A scene's golden state hash, its top-level "expect_hash": the session's hash at the end of the
// run (summary.json's state_hash) written as 16 lower-case hex digits. `graspsim check` compares
// it with the run's, so that a change of compiler, flags or code that moves the bits is seen;
// `graspsim check --update-hashes` rewrites it in place with set_expect_hash.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace graspsim::scenes {

/// The hash `text` spells: exactly 16 lower-case hex digits, else nothing (no sign, no 0x, no
/// upper case: one spelling per hash, so that a file's text says whether it changed).
std::optional<std::uint64_t> parse_state_hash(std::string_view text);

/// The 16 lower-case hex digits of `hash`, as summary.json writes them.
std::string state_hash_text(std::uint64_t hash);

/// The scene file's `text` with its top-level "expect_hash" set to `hash`, every other byte kept:
/// the value's string replaced where the key is, else the key added after the last member, on a
/// line of its own indented as the first member is (or on the same line in a file written on
/// one). The result is parsed back and must differ from `text` in that key alone; throws
/// SceneError naming `file` otherwise, or when `text` is not a JSON object.
std::string set_expect_hash(std::string_view text, std::uint64_t hash, const std::string& file);

}  // namespace graspsim::scenes
