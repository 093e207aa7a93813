#pragma once
// Internal: the line splitter, the strict key check and the suffix test of haptics' text readers
// (trajectories, tracked-hand recordings), so that every reader refuses the same way.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>

#include "haptics/registry.hpp"

namespace graspsim::haptics {

// The next line of `text` from `at` (without its '\n' or "\r\n"); false at the end.
inline bool next_line(std::string_view text, std::size_t& at, std::string_view& line) {
  if (at >= text.size()) return false;
  const std::size_t end = std::min(text.find('\n', at), text.size());
  line = text.substr(at, end - at);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  at = end + 1;
  return true;
}

// A key of `object` not among `allowed` is a typo more often than not: refused, with the
// nearest allowed key.
inline void expect_keys(const nlohmann::json& object, std::initializer_list<std::string_view> allowed, const std::string& at) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string_view nearest;
    std::size_t best = 0;
    std::string list;
    for (const std::string_view a : allowed) {
      const std::size_t d = edit_distance(key, a);
      if (nearest.empty() || d < best) nearest = a, best = d;
      list += (list.empty() ? "\"" : ", \"") + std::string(a) + "\"";
    }
    const bool near = best <= std::max<std::size_t>(2, key.size() / 3);
    throw std::invalid_argument(at + ": unknown key \"" + key + "\"" +
                                (near ? " (did you mean \"" + std::string(nearest) + "\"?)" : std::string()) +
                                "; the keys are " + list);
  }
}

inline bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace graspsim::haptics
