#pragma once
// The tracked_hand backend (issue 25): one joint of a recorded tracked hand (tracked_hand.hpp),
// usually a fingertip, as a device's position over time, so that recorded fingertips drive the
// haptic fingers' proxies. Time is the device's own, as the scripted backend's: sample k is the
// joint at k * dt_s, linearly interpolated between frames, held at the first frame before it and
// at the last after it. It renders no force (a tracked hand has no actuator): write() keeps the
// command and sends nothing.
#include <memory>
#include <string>

#include "haptics/device.hpp"
#include "haptics/tracked_hand.hpp"

namespace graspsim::haptics {

class TrackedHandDevice final : public Device {
 public:
  /// Throws std::invalid_argument when `joint` is not 0..25 or the recording has no frame.
  TrackedHandDevice(std::string name, std::shared_ptr<const TrackedHandRecording> recording, int joint,
                    double dt_s = 0.001);

  const std::string& name() const override { return name_; }
  DeviceLimits limits() const override { return limits_; }
  void open() override;
  void close() override;
  /// No allocation; O(log frames).
  DeviceStatus read(DeviceSample& out) override;
  DeviceStatus write(const DeviceCommand& command) override;
  bool save_state(std::vector<std::uint8_t>& out) const override;
  bool restore_state(std::span<const std::uint8_t> bytes) override;

  const DeviceCommand& last_command() const { return last_command_; }

 private:
  std::string name_;
  std::shared_ptr<const TrackedHandRecording> recording_;
  int joint_;
  double dt_s_;
  DeviceLimits limits_;
  bool open_ = false;
  std::uint64_t sequence_ = 0;
  DeviceCommand last_command_{};
};

}  // namespace graspsim::haptics
