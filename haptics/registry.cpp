// The backend registry: enumeration across backends and creation by stable name.
#include "haptics/registry.hpp"

#include <charconv>
#include <stdexcept>

#ifdef GRASPSIM_HAVE_HW
#include "haptics/hw/register.hpp"
#endif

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
  return backend->create(parsed.index, options);
}

Registry default_registry() {
  Registry registry;
  register_builtin_backends(registry);
#ifdef GRASPSIM_HAVE_HW
  graspsim::haptics::hw::register_backends(registry);
#endif
  return registry;
}

}  // namespace graspsim::haptics
