#pragma once
// The scripted backend (issue 5): a device whose handle follows a keyframed trajectory and
// ignores the forces it is sent, for offline runs. Time is the device's own: sample k is the
// trajectory at k * dt_s, so the same script gives the same samples on every run.
#include <string>

#include "haptics/device.hpp"
#include "haptics/trajectory.hpp"

namespace graspsim::haptics {

/// Limits of the virtual devices: a Novint Falcon's (docs/references.md section 4, CHAI3D's numbers),
/// so scenes tuned offline keep working on the real device.
DeviceLimits virtual_device_limits();

class ScriptedDevice final : public Device {
 public:
  ScriptedDevice(std::string name, Trajectory trajectory,
                 DeviceLimits limits = virtual_device_limits(), double dt_s = 0.001);

  const std::string& name() const override { return name_; }
  DeviceLimits limits() const override { return limits_; }
  void open() override;
  void close() override;
  DeviceStatus read(DeviceSample& out) override;
  DeviceStatus write(const DeviceCommand& command) override;
  bool save_state(std::vector<std::uint8_t>& out) const override;
  bool restore_state(std::span<const std::uint8_t> bytes) override;

  /// The last force written (the scripted handle does not move under it).
  const DeviceCommand& last_command() const { return last_command_; }

 private:
  std::string name_;
  Trajectory trajectory_;
  DeviceLimits limits_;
  double dt_s_;
  bool open_ = false;
  std::uint64_t sequence_ = 0;
  DeviceCommand last_command_{};
};

}  // namespace graspsim::haptics
