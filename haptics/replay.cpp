// The replay backend: recorded samples out, bitwise comparison of commands in.
#include "haptics/replay.hpp"

#include <cstring>
#include <stdexcept>

namespace graspsim::haptics {

ReplayDevice::ReplayDevice(std::string name, std::shared_ptr<const SessionLog> log,
                           std::size_t device)
    : name_(std::move(name)), log_(std::move(log)), device_(device) {
  if (!log_ || device_ >= log_->devices())
    throw std::invalid_argument(name_ + ": the session log has " +
                                std::to_string(log_ ? log_->devices() : 0) +
                                " devices; there is no device " + std::to_string(device));
  // the closing record (after a stop, watchdog or fault) is the loop's, not a tick
  constexpr std::uint32_t closing = loop_stopped | loop_watchdog | loop_fault;
  ticks_ = log_->ticks();
  while (ticks_ > 0 && (log_->loop_flags[ticks_ - 1] & closing) != 0) --ticks_;
}

DeviceLimits ReplayDevice::limits() const { return log_->header.device_limits[device_]; }

void ReplayDevice::open() {
  open_ = true;
  next_ = 0;
  has_current_ = false;
  compared_ = mismatched_ = 0;
  first_mismatch_ = -1;
}

void ReplayDevice::close() { open_ = false; }

DeviceStatus ReplayDevice::read(DeviceSample& out) {
  if (!open_ || ticks_ == 0) {
    out.status = DeviceStatus::not_open;
    return out.status;
  }
  has_current_ = next_ < ticks_;
  current_ = has_current_ ? next_++ : ticks_ - 1;
  out = log_->sample(current_, device_);
  return out.status;
}

DeviceStatus ReplayDevice::write(const DeviceCommand& command) {
  if (!open_) return DeviceStatus::not_open;
  if (!has_current_) return DeviceStatus::ok;
  ++compared_;
  const DeviceCommand& recorded = log_->command(current_, device_);
  if (std::memcmp(recorded.force_n.data(), command.force_n.data(), sizeof(Vec3)) != 0) {
    ++mismatched_;
    if (first_mismatch_ < 0) first_mismatch_ = static_cast<std::int64_t>(log_->tick[current_]);
  }
  has_current_ = false;
  return DeviceStatus::ok;
}

}  // namespace graspsim::haptics
