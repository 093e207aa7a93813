#pragma once
// Enumeration across backends with stable names, and creation by name (issue 5). Each backend
// registers one Backend: a name that prefixes its devices' names ("falcon" -> "falcon:0"), the
// options it understands, a function listing what is connected, and a function opening device
// <index>. The core knows only its built-in backends; the program adds the hardware ones
// (graspsim::haptics::hw::register_backends in haptics/hw/register.hpp), so the core never
// links libusb or hidapi.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "haptics/device.hpp"

namespace graspsim::haptics {

/// Backend-specific settings given by the user, e.g. {"file": "session.gslog"} for replay,
/// {"firmware": "/path/to/falcon.bin"} for the Falcon. Registry::create refuses a key the
/// backend does not declare (unknown_options() finds them, with the nearest declared key).
using DeviceOptions = std::map<std::string, std::string, std::less<>>;

/// One option a backend understands.
struct OptionInfo {
  std::string key;          ///< e.g. "mass_kg"
  std::string description;  ///< one line, with the unit or the accepted values
};

/// One device a backend can open now.
struct DeviceInfo {
  std::string name;         ///< "<backend>:<index>", stable across runs for the same set-up
  std::string backend;      ///< "falcon"
  std::string description;  ///< e.g. "Novint Falcon, USB bus 1 address 4"
};

/// A kind of device, as registered.
struct Backend {
  std::string name;         ///< lowercase, no ':'; the prefix of its devices' names
  std::string description;  ///< one line for `graspsim devices`
  std::vector<OptionInfo> options;  ///< every key create() and enumerate() read
  /// What is connected now, index order stable (e.g. sorted by USB bus and address). Throws
  /// DeviceError when the backend cannot be used at all (library init fails), naming why.
  std::function<std::vector<DeviceInfo>(const DeviceOptions&)> enumerate;
  /// A closed device for index <index> of this backend; open() is the caller's. Throws
  /// DeviceError naming the device and the fix when there is no such device or an option
  /// is missing.
  std::function<std::unique_ptr<Device>(int index, const DeviceOptions&)> create;
};

/// A device name taken apart: "falcon:2" -> {"falcon", 2}.
struct DeviceName {
  std::string backend;
  int index = 0;
};
/// Throws std::invalid_argument naming the expected form <backend>:<index>.
DeviceName parse_device_name(std::string_view name);

/// A key given that the backend does not declare, with the declared key nearest to it.
struct UnknownOption {
  std::string key;
  std::string nearest;        ///< the declared key of least edit distance; empty if none declared
  std::size_t distance = 0;   ///< Levenshtein distance from key to nearest
};

/// Levenshtein distance (insertions, deletions, substitutions of one byte each).
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The keys of `options` that `backend` does not declare, in key order, each with its nearest
/// declared key. Empty when every key is known. For scene loaders (refuse) and the CLI (warn).
std::vector<UnknownOption> unknown_options(const Backend& backend, const DeviceOptions& options);

/// One line for an unknown key: "unknown option 'colour' for backend operator (did you mean
/// 'trajectory'?); its options: trajectory, mass_kg, ...". The suggestion is made when the
/// nearest key is within a third of the key's length (at least 2 edits).
std::string describe_unknown_option(const Backend& backend, const UnknownOption& unknown);

class Registry {
 public:
  /// Throws std::invalid_argument if the name is empty, has ':' or is already registered, or an
  /// option key is declared twice.
  void add(Backend backend);
  const std::vector<Backend>& backends() const { return backends_; }
  const Backend* find(std::string_view backend_name) const;

  /// Every backend's devices, in registration order. A backend whose enumerate throws is
  /// skipped and its message is appended to `errors_out` (when given) as "<backend>: <why>".
  std::vector<DeviceInfo> enumerate(const DeviceOptions& options = {},
                                    std::vector<std::string>* errors_out = nullptr) const;

  /// Creates the named device (closed). Throws DeviceError for an unknown backend, listing the
  /// registered ones, and for an option the backend does not declare, naming the nearest.
  std::unique_ptr<Device> create(std::string_view name, const DeviceOptions& options = {}) const;

 private:
  std::vector<Backend> backends_;
};

/// The built-in backends: scripted, operator, replay, tracked_hand. The program adds the hardware ones.
Registry default_registry();

/// Registers scripted, operator, replay and tracked_hand (builtin_backends.cpp).
void register_builtin_backends(Registry& registry);

}  // namespace graspsim::haptics
