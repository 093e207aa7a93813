#pragma once
// The one device interface every backend implements (issue 5). A device is a single contact
// point: it reports a position in its own frame and takes a force command in that frame.
// SI units: m, m/s, N, s. The 1 kHz loop calls read() and write() once per tick; neither may
// allocate, lock or block beyond the device's own transfer.
#include <glm/vec3.hpp>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace graspsim::haptics {

/// Why a device is not delivering: the first error wins and stays until close().
enum class DeviceStatus : std::uint8_t {
  ok = 0,
  not_open,
  not_homed,      ///< needs home() before forces are allowed
  disconnected,   ///< the device vanished (e.g. LIBUSB_ERROR_NO_DEVICE)
  io_error,       ///< a transfer failed or timed out
  protocol_error  ///< bytes that do not parse
};
/// "ok", "not_open", ...: the status's name, for messages and CSV.
std::string_view to_string(DeviceStatus s);

/// What a device can do, read once when the loop is built.
struct DeviceLimits {
  double peak_force_n = 0.0;          ///< largest force the device may be commanded, per axis norm
  double stiffness_n_per_m = 0.0;     ///< usable virtual stiffness at 1 kHz
  double damping_ns_per_m = 0.0;      ///< usable virtual damping
  double workspace_radius_m = 0.0;    ///< radius of the usable workspace about its centre
  glm::dvec3 workspace_center_m{0, 0, 0};   ///< centre of the workspace in the device frame
  bool has_force_output = true;       ///< false for input-only devices (SpaceMouse)
};

/// One reading of a device, in its own frame.
struct DeviceSample {
  glm::dvec3 position_m{0, 0, 0};
  glm::dvec3 velocity_m_per_s{0, 0, 0};
  glm::dvec3 rotation_rad{0, 0, 0};  ///< 6-DoF inputs only (rotation vector); zero otherwise
  std::uint32_t buttons = 0;   ///< bit i = button i
  double timestamp_s = 0.0;    ///< monotonic clock, when the sample was taken
  std::uint64_t sequence = 0;  ///< counts samples since open()
  DeviceStatus status = DeviceStatus::not_open;
};

/// One tick's command to a device, in its own frame.
struct DeviceCommand {
  glm::dvec3 force_n{0, 0, 0};
};

/// The one interface of every backend.
class Device {
 public:
  virtual ~Device() = default;

  /// Stable name across runs: "<backend>:<index>", e.g. "falcon:0", "spacemouse:0", "scripted:0".
  virtual const std::string& name() const = 0;
  virtual DeviceLimits limits() const = 0;

  /// open/close/home may block and allocate; they are never called from the 1 kHz tick.
  /// Errors are thrown as DeviceError with a message naming the device and the fix.
  virtual void open() = 0;
  virtual void close() = 0;  ///< sends zero force first where the device takes forces
  virtual void home() {}     // devices that need no homing return at once

  /// The tick: read the newest sample, then send a command. Return the status instead of
  /// throwing; after a fault, read() keeps returning the faulted status and write() sends zero.
  virtual DeviceStatus read(DeviceSample& out) = 0;
  virtual DeviceStatus write(const DeviceCommand& command) = 0;

  /// Why the device faulted and what to do, when it knows better than the loop's generic line
  /// ("check its connection"): e.g. a replayed log that is corrupt. Empty otherwise. Read after
  /// the run, never in the tick (it allocates).
  virtual std::string fault_message() const { return {}; }

  /// Offline devices (scripted, operator, replay) write all of their mutable state to `out`
  /// and return true, so that a session can save itself at a tick; hardware cannot, and
  /// returns false. Never called in the tick (it allocates).
  virtual bool save_state(std::vector<std::uint8_t>& out) const {
    out.clear();
    return false;
  }
  /// Puts back a state that save_state() wrote on a device of the same kind and set-up;
  /// returns false and changes nothing for bytes of another kind, a torn state, or hardware.
  virtual bool restore_state(std::span<const std::uint8_t> bytes) {
    (void)bytes;
    return false;
  }
};

/// Thrown by open(), home() and the backends' factories, naming the device and the fix.
struct DeviceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace graspsim::haptics
