#pragma once
// The force-feedback glove as graspsim Devices (issue 25; haptics/README.md "The glove"): one
// glove on one serial port is five devices, one per finger, sharing a GloveLink. Each finger's
// position is its fingertip, in the palm frame of the avatar's hand, in the posture the glove's
// curls give (avatar/glove_posture.hpp); each finger's force becomes its brake value, and once
// every finger of the glove has written, one command line goes out for all five.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include <glm/vec3.hpp>

#include "avatar/glove_posture.hpp"
#include "haptics/device.hpp"
#include "haptics/hw/glove_serial.hpp"
#include "haptics/hw/opengloves_protocol.hpp"

namespace graspsim::haptics::hw {

struct GloveOptions {
  std::string port;                 ///< the tty, e.g. /dev/ttyUSB0 or a /dev/serial/by-id name
  int baud = 115200;                ///< the firmware's; LucidGloves' default
  int max_value = 4095;             ///< the count of a closed finger (a 12-bit ADC's top)
  double full_brake_force_n = 4.0;  ///< the force at which a finger's brake is fully on
  /// The glove's own watchdog: no well-formed line for this long faults every finger
  /// (io_error), and the loop then sends zero force to every device and stops.
  double line_timeout_s = 0.1;
  /// The first line may come later: a board that resets when its port opens (an Arduino's
  /// bootloader) takes up to 2 s to start sending.
  double first_line_timeout_s = 3.0;
  avatar::Side side = avatar::Side::right;
  bool operator==(const GloveOptions&) const = default;
};

/// Lines counted since open().
struct GloveCounters {
  std::uint64_t lines = 0;      ///< well-formed samples
  std::uint64_t info = 0;       ///< info lines (ignored)
  std::uint64_t malformed = 0;  ///< dropped: every GloveLine but ok and info
  std::array<std::uint64_t, 8> by_status{};  ///< indexed by GloveLine
  std::uint64_t commands = 0;          ///< command lines written whole
  std::uint64_t commands_skipped = 0;  ///< not sent: the port's output was still full
};

/// The glove on one port, shared by its finger devices. Only the loop's thread touches it in
/// a run (the loop's watchdog takes the devices over only when the loop's thread has let go).
class GloveLink {
 public:
  explicit GloveLink(GloveOptions options);
  ~GloveLink();
  const GloveOptions& options() const { return options_; }
  const std::string& port() const { return options_.port; }

  /// Finger devices attach when made; the first open() opens the port, the last close() sends
  /// a zero command and closes it.
  void attach(int finger, const std::string& device_name);
  void open();
  void close();

  /// The tick: takes every pending byte, parses each complete line, keeps the newest
  /// well-formed one; then the watchdog. Never waits or allocates.
  void poll(double now_s);
  /// The tick: finger f's brake value; sends the command line once every attached finger
  /// has written since the last one.
  void set_brake(int finger, int brake);

  DeviceStatus status() const { return status_; }
  const char* error() const { return error_; }
  const GloveReading& reading() const { return reading_; }
  const GloveCounters& counters() const { return counters_; }
  /// The joint angles (rad) and fingertips (m, palm frame) of the newest reading.
  const avatar::JointVector& posture() const { return q_; }
  const glm::dvec3& fingertip(int finger) const { return tips_[static_cast<std::size_t>(finger)]; }
  std::uint64_t samples() const { return counters_.lines; }
  /// The command line sent last (for tests and probes).
  std::string_view last_command() const { return {command_.data(), command_size_}; }

 private:
  void take_line(std::string_view line, double now_s);
  void update_posture();
  void send_command();
  void fault(DeviceStatus s, const char* what);

  GloveOptions options_;
  avatar::Skeleton skeleton_;
  avatar::JointLimits limits_;
  GloveSerial serial_;
  GloveLineAssembler lines_;
  std::array<char, 256> chunk_{};
  GloveReading reading_{};
  GloveCounters counters_{};
  avatar::JointVector q_ = avatar::JointVector::Zero();
  std::array<glm::dvec3, kGloveFingers> tips_{};
  std::array<std::string, kGloveFingers> owners_{};  ///< the device name of each attached finger
  std::uint8_t attached_ = 0, written_ = 0;
  std::array<int, kGloveFingers> brakes_{};
  std::array<char, kGloveCommandMaxBytes> command_{};
  std::size_t command_size_ = 0, command_sent_ = 0;  ///< a line part-written waits for room
  int open_count_ = 0;
  double opened_s_ = 0.0, last_line_s_ = -1.0;
  DeviceStatus status_ = DeviceStatus::not_open;
  char error_[256] = {};
};

/// One finger of a glove.
class GloveFingerDevice final : public Device {
 public:
  GloveFingerDevice(std::string name, std::shared_ptr<GloveLink> link, int finger);
  ~GloveFingerDevice() override;
  const std::string& name() const override { return name_; }
  DeviceLimits limits() const override;
  void open() override;
  void close() override;
  DeviceStatus read(DeviceSample& out) override;
  DeviceStatus write(const DeviceCommand& command) override;
  std::string fault_message() const override;
  const GloveLink& link() const { return *link_; }
  int finger() const { return finger_; }

 private:
  std::string name_;
  std::shared_ptr<GloveLink> link_;
  int finger_;
  bool open_ = false;
  DeviceSample sample_{};
};

/// The link of a port, shared by every device made for it in this process (made on first use,
/// freed with its last device). Throws DeviceError when the port is already in use with other
/// options, naming the differing one.
std::shared_ptr<GloveLink> glove_link_for(const GloveOptions& options);

/// "thumb".."pinky" -> 0..4; -1 otherwise.
int glove_finger_index(std::string_view name);

}  // namespace graspsim::haptics::hw
