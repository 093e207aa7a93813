// The backend registry: enumeration across backends and creation by stable name.
#include "haptics/registry.hpp"

#include <algorithm>
#include <charconv>
#include <numeric>
#include <stdexcept>

namespace graspsim::haptics {

DeviceName parse_device_name(std::string_view name) {
  const auto colon = name.find(':');
  const auto bad = [&] {
    return std::invalid_argument("device name '" + std::string(name) +
                                 "' is not of the form <backend>:<index>, e.g. falcon:0 "
                                 "(see `graspsim devices`)");
  };
  if (colon == std::string_view::npos || colon == 0 || colon + 1 == name.size()) throw bad();
  DeviceName out;
  out.backend = std::string(name.substr(0, colon));
  const std::string_view digits = name.substr(colon + 1);
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), out.index);
  if (ec != std::errc() || ptr != digits.data() + digits.size() || out.index < 0) throw bad();
  return out;
}

void Registry::add(Backend backend) {
  if (backend.name.empty() || backend.name.find(':') != std::string::npos)
    throw std::invalid_argument("backend name '" + backend.name +
                                "' must be non-empty and contain no ':'");
  if (find(backend.name) != nullptr)
    throw std::invalid_argument("backend '" + backend.name + "' is registered twice");
  for (std::size_t i = 0; i < backend.options.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (backend.options[i].key == backend.options[j].key)
        throw std::invalid_argument("backend '" + backend.name + "' declares option '" + backend.options[i].key +
                                    "' twice");
  if (!backend.enumerate || !backend.create)
    throw std::invalid_argument("backend '" + backend.name +
                                "' needs both an enumerate and a create function");
  backends_.push_back(std::move(backend));
}

const Backend* Registry::find(std::string_view backend_name) const {
  for (const Backend& b : backends_)
    if (b.name == backend_name) return &b;
  return nullptr;
}

std::vector<DeviceInfo> Registry::enumerate(const DeviceOptions& options,
                                            std::vector<std::string>* errors_out) const {
  std::vector<DeviceInfo> all;
  for (const Backend& b : backends_) {
    try {
      for (DeviceInfo& info : b.enumerate(options)) all.push_back(std::move(info));
    } catch (const std::exception& e) {
      if (errors_out != nullptr) errors_out->push_back(b.name + ": " + e.what());
    }
  }
  return all;
}

std::unique_ptr<Device> Registry::create(std::string_view name,
                                         const DeviceOptions& options) const {
  DeviceName parsed;
  try {
    parsed = parse_device_name(name);
  } catch (const std::invalid_argument& e) {
    throw DeviceError(e.what());
  }
  const Backend* backend = find(parsed.backend);
  if (backend == nullptr) {
    std::string known;
    for (const Backend& b : backends_) known += (known.empty() ? "" : ", ") + b.name;
    throw DeviceError("no backend '" + parsed.backend + "' for device '" + std::string(name) +
                      "'; registered backends: " + known);
  }
  // a key the backend would ignore is a typo more often than not: refused for every backend
  for (const UnknownOption& u : unknown_options(*backend, options))
    throw DeviceError(std::string(name) + ": " + describe_unknown_option(*backend, u));
  return backend->create(parsed.index, options);
}

Registry default_registry() {
  Registry registry;
  register_builtin_backends(registry);
  return registry;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // one row of the Wagner-Fischer table at a time
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::vector<UnknownOption> unknown_options(const Backend& backend, const DeviceOptions& options) {
  std::vector<UnknownOption> out;
  for (const auto& [key, value] : options) {
    const auto known = std::find_if(backend.options.begin(), backend.options.end(),
                                    [&key = key](const OptionInfo& o) { return o.key == key; });
    if (known != backend.options.end()) continue;
    UnknownOption u{key, "", 0};
    for (const OptionInfo& o : backend.options) {
      const std::size_t d = edit_distance(key, o.key);
      if (u.nearest.empty() || d < u.distance) {
        u.nearest = o.key;
        u.distance = d;
      }
    }
    out.push_back(std::move(u));
  }
  return out;
}

std::string describe_unknown_option(const Backend& backend, const UnknownOption& unknown) {
  std::string out = "unknown option '" + unknown.key + "' for backend " + backend.name;
  if (!unknown.nearest.empty() && unknown.distance <= std::max<std::size_t>(2, unknown.key.size() / 3))
    out += " (did you mean '" + unknown.nearest + "'?)";
  if (backend.options.empty()) return out + "; it takes no options";
  out += "; its options: ";
  for (std::size_t i = 0; i < backend.options.size(); ++i) out += (i ? ", " : "") + backend.options[i].key;
  return out;
}

}  // namespace graspsim::haptics
