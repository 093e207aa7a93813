#pragma once
// Enumeration across backends with stable names, and creation by name (issue 5). Each backend
// registers one Backend: a name that prefixes its devices' names ("falcon" -> "falcon:0"), a
// function listing what is connected, and a function opening device <index>. The hardware
// backends (haptics/hw/) plug in through graspsim::haptics::hw::register_backends(Registry&),
// declared in haptics/hw/register.hpp; default_registry() calls it when the build has hw
// (compile definition GRASPSIM_HAVE_HW).
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "haptics/device.hpp"

namespace graspsim::haptics {

// Backend-specific settings given by the user, e.g. {"file": "session.gslog"} for replay,
// {"firmware": "/path/to/falcon.bin"} for the Falcon. Unknown keys are ignored.
using DeviceOptions = std::map<std::string, std::string, std::less<>>;

// One device a backend can open now.
struct DeviceInfo {
  std::string name;         // "<backend>:<index>", stable across runs for the same set-up
  std::string backend;      // "falcon"
  std::string description;  // e.g. "Novint Falcon, USB bus 1 address 4"
};

struct Backend {
  std::string name;         // lowercase, no ':'; the prefix of its devices' names
  std::string description;  // one line for `graspsim devices`
  // What is connected now, index order stable (e.g. sorted by USB bus and address). Throws
  // DeviceError when the backend cannot be used at all (library init fails), naming why.
  std::function<std::vector<DeviceInfo>(const DeviceOptions&)> enumerate;
  // A closed device for index <index> of this backend; open() is the caller's. Throws
  // DeviceError naming the device and the fix when there is no such device or an option
  // is missing.
  std::function<std::unique_ptr<Device>(int index, const DeviceOptions&)> create;
};

// "falcon:2" -> {"falcon", 2}; throws std::invalid_argument naming the expected form.
struct DeviceName {
  std::string backend;
  int index = 0;
};
DeviceName parse_device_name(std::string_view name);

class Registry {
 public:
  // Throws std::invalid_argument if the name is empty, has ':' or is already registered.
  void add(Backend backend);
  const std::vector<Backend>& backends() const { return backends_; }
  const Backend* find(std::string_view backend_name) const;

  // Every backend's devices, in registration order. A backend whose enumerate throws is
  // skipped and its message is appended to `errors_out` (when given) as "<backend>: <why>".
  std::vector<DeviceInfo> enumerate(const DeviceOptions& options = {},
                                    std::vector<std::string>* errors_out = nullptr) const;

  // Creates the named device (closed). Throws DeviceError for an unknown backend, listing the
  // registered ones.
  std::unique_ptr<Device> create(std::string_view name, const DeviceOptions& options = {}) const;

 private:
  std::vector<Backend> backends_;
};

// The built-in backends (scripted, operator, replay) and, when built, the hardware ones.
Registry default_registry();

// Registers scripted, operator and replay (builtin_backends.cpp).
void register_builtin_backends(Registry& registry);

}  // namespace graspsim::haptics
