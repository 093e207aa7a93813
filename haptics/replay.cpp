// The replay backend: recorded samples out, bitwise comparison of commands in.
#include "haptics/replay.hpp"

#include <cstring>
#include <stdexcept>

#include "haptics/bytes.hpp"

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
  if (ticks_ == 0)
    throw std::invalid_argument(name_ + ": the session log has no tick to replay (the recorded run stopped "
                                "before its first tick); record a run of at least one tick");
}

DeviceLimits ReplayDevice::limits() const { return log_->header.device_limits[device_]; }

void ReplayDevice::open() {
  open_ = true;
  overrun_ = false;
  status_record_ = -1;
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
  if (!has_current_) {  // the run outlives the log
    overrun_ = true;
    out.status = log_->damage.empty() ? DeviceStatus::disconnected : DeviceStatus::protocol_error;
  } else if (out.status != DeviceStatus::ok && status_record_ < 0) {
    status_record_ = static_cast<std::int64_t>(current_);
  }
  return out.status;
}

std::string ReplayDevice::fault_message() const {
  const std::string log = "the session log '" + log_->source + "'";
  const std::string drove = "; the replay drove " + std::to_string(next_) + " ticks and the run wanted more";
  if (overrun_ && !log_->damage.empty())
    return log + " is corrupt: it stops at " + log_->damage + drove + ": record the session again, or run no longer";
  if (overrun_) return log + " ends after its " + std::to_string(ticks_) + " ticks" + drove + ": run no longer than the recorded session";
  if (status_record_ >= 0)
    return log + " records this status for device " + std::to_string(device_) + " at its tick " +
           std::to_string(log_->tick[static_cast<std::size_t>(status_record_)]) +
           ": the replay repeats the recorded session, fault included";
  return {};
}

DeviceStatus ReplayDevice::write(const DeviceCommand& command) {
  if (!open_) return DeviceStatus::not_open;
  if (!has_current_) return DeviceStatus::ok;
  ++compared_;
  const DeviceCommand& recorded = log_->command(current_, device_);
  if (std::memcmp(&recorded.force_n[0], &command.force_n[0], sizeof(glm::dvec3)) != 0) {
    ++mismatched_;
    if (first_mismatch_ < 0) first_mismatch_ = static_cast<std::int64_t>(log_->tick[current_]);
  }
  has_current_ = false;
  return DeviceStatus::ok;
}

namespace {
constexpr std::uint32_t kReplayState = 0x314c5052;  // "RPL1"
}

bool ReplayDevice::save_state(std::vector<std::uint8_t>& out) const {
  StateWriter w(out, kReplayState);
  w.put(static_cast<std::uint8_t>(open_));
  w.put(static_cast<std::uint8_t>(has_current_));
  w.put(static_cast<std::uint64_t>(next_));
  w.put(static_cast<std::uint64_t>(current_));
  w.put(compared_);
  w.put(mismatched_);
  w.put(first_mismatch_);
  return true;
}

bool ReplayDevice::restore_state(std::span<const std::uint8_t> bytes) {
  StateReader r(bytes, kReplayState);
  std::uint8_t open = 0, has_current = 0;
  std::uint64_t next = 0, current = 0, compared = 0, mismatched = 0;
  std::int64_t first_mismatch = -1;
  r.get(open);
  r.get(has_current);
  r.get(next);
  r.get(current);
  r.get(compared);
  r.get(mismatched);
  r.get(first_mismatch);
  if (!r.ok() || open > 1 || has_current > 1 || next > ticks_ || (current >= ticks_ && ticks_ > 0)) return false;
  open_ = open != 0;
  has_current_ = has_current != 0;
  next_ = static_cast<std::size_t>(next);
  current_ = static_cast<std::size_t>(current);
  compared_ = compared;
  mismatched_ = mismatched;
  first_mismatch_ = first_mismatch;
  return true;
}

}  // namespace graspsim::haptics
