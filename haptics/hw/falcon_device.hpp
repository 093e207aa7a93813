#pragma once
// The Novint Falcon as a graspsim Device (issue 5 backend 4; docs/references.md section 5):
// firmware check/load and normal mode in open(), homing in home(), then one lock-step packet
// exchange per tick: read() takes the newest reply (encoders -> forward kinematics), write()
// maps the force through the Jacobian transpose to motor commands.
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "haptics/device.hpp"
#include "haptics/hw/falcon_codec.hpp"
#include "haptics/hw/falcon_kinematics.hpp"
#include "haptics/hw/transport.hpp"

namespace graspsim::haptics::hw {

struct FalconOptions {
  std::string firmware_path;             ///< Novint's firmware; empty = it must already be resident
  double homing_timeout_s = 30.0;        ///< the user moves the handle out and in meanwhile
  unsigned read_timeout_ms = 1;          ///< one IN transfer per tick
  unsigned write_timeout_ms = 2;
  int max_silent_reads = 200;            ///< ticks without a reply before io_error
  /// Failed IN transfers in a row ridden out with zero force before io_error: 3 ticks at 1 kHz,
  /// inside the loop's 5 ms watchdog bound (SafetyConfig::watchdog_timeout_s). A reply ends the run.
  int max_transient_errors = 3;
  int fk_iterations_per_tick = 8;        ///< Newton steps, warm-started
  double max_torque_n_m = kFalconMaxTorqueNewtonMetres;
  double velocity_filter = 0.2;          ///< weight of the newest finite difference
  FalconGeometry geometry{};
};

/// Opens the transport; called by open() (may throw DeviceError naming the fix).
using UsbTransportFactory = std::function<std::unique_ptr<UsbTransport>()>;

/// Limits used by CHAI3D for the Falcon (docs/references.md section 4).
DeviceLimits falcon_limits();

class FalconDevice final : public Device {
 public:
  FalconDevice(std::string name, UsbTransportFactory factory, FalconOptions options = {});
  ~FalconDevice() override;

  const std::string& name() const override { return name_; }
  DeviceLimits limits() const override { return falcon_limits(); }
  void open() override;
  void close() override;
  void home() override;
  DeviceStatus read(DeviceSample& out) override;
  DeviceStatus write(const DeviceCommand& command) override;

  /// Why the device faulted, naming the fix; empty while healthy. No allocation.
  std::string_view error_message() const { return error_; }
  /// error_message() without the name, for the loop's report (it names the device).
  std::string fault_message() const override;
  /// The motor commands of the newest packet written (for tests and the probe command).
  const FalconPacket& last_command() const { return last_command_; }
  bool firmware_was_loaded() const { return firmware_loaded_; }
  /// Failed IN transfers ridden out since open() (each tick of one sent zero force).
  std::uint64_t transient_errors() const { return transient_errors_; }

 private:
  IoStatus send(const FalconPacket& packet);
  bool receive(FalconPacket& newest, IoStatus& io);
  void update_kinematics(const FalconPacket& reply);
  void fault(DeviceStatus s, const char* what);

  std::string name_;
  UsbTransportFactory factory_;
  FalconOptions options_;
  std::unique_ptr<UsbTransport> transport_;
  FalconStreamParser parser_;
  std::array<std::uint8_t, kFtdiPacketBytes> rx_{};
  DeviceStatus status_ = DeviceStatus::not_open;
  bool homed_ = false;
  bool firmware_loaded_ = false;
  int silent_reads_ = 0;
  int errors_in_row_ = 0;  ///< failed IN transfers since the last reply: zero force while > 0
  std::uint64_t transient_errors_ = 0;
  DeviceSample sample_{};
  Mat3 position_jacobian_{};  ///< dx/dtheta1 at the newest position
  FalconPacket last_command_{};
  char error_[256] = {};
};

}  // namespace graspsim::haptics::hw
