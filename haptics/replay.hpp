#pragma once
// The replay backend (issue 5): one device of a recorded session, tick for tick. Sample k is
// the recorded sample of tick k, bit for bit; each write() is compared bit for bit with the
// command recorded at the same tick, so replaying a session through the same tick function
// proves the commands are reproduced exactly. The log's closing record (written after a stop,
// watchdog or fault, all zero force) is not replayed. A run that outlives the log faults
// (protocol_error when the log stops at a corrupt or torn record, disconnected at its end):
// no sample is made up, and fault_message() says where the log stops and how many ticks it drove.
#include <cstdint>
#include <memory>
#include <string>

#include "haptics/device.hpp"
#include "haptics/session_log.hpp"

namespace graspsim::haptics {

class ReplayDevice final : public Device {
 public:
  /// Throws std::invalid_argument when the log has no device `device` or no tick to replay.
  ReplayDevice(std::string name, std::shared_ptr<const SessionLog> log, std::size_t device);

  const std::string& name() const override { return name_; }
  DeviceLimits limits() const override;
  void open() override;
  void close() override;
  /// After the last recorded tick: the last sample with the fault status, finished() true.
  DeviceStatus read(DeviceSample& out) override;
  std::string fault_message() const override;
  DeviceStatus write(const DeviceCommand& command) override;
  bool save_state(std::vector<std::uint8_t>& out) const override;
  /// Also false for a state of a log with fewer replayable ticks than it points at.
  bool restore_state(std::span<const std::uint8_t> bytes) override;

  std::size_t ticks() const { return ticks_; }  // replayable ticks in the log
  bool finished() const { return next_ >= ticks_; }
  std::uint64_t compared_commands() const { return compared_; }
  std::uint64_t mismatched_commands() const { return mismatched_; }
  /// The first tick whose command differed, or -1.
  std::int64_t first_mismatch_tick() const { return first_mismatch_; }

 private:
  std::string name_;
  std::shared_ptr<const SessionLog> log_;
  std::size_t device_;
  std::size_t ticks_ = 0;
  bool open_ = false;
  std::size_t next_ = 0;     ///< the record the next read() returns
  std::size_t current_ = 0;  ///< the record the last read() returned
  bool has_current_ = false;
  bool overrun_ = false;     ///< read() was called past the last tick
  std::int64_t status_record_ = -1;  ///< the first record read with a status other than ok
  std::uint64_t compared_ = 0, mismatched_ = 0;
  std::int64_t first_mismatch_ = -1;
};

}  // namespace graspsim::haptics
