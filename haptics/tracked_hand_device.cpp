// The tracked_hand backend: a recorded joint's position at the device's own tick times.
#include "haptics/tracked_hand_device.hpp"

#include <span>
#include <stdexcept>

#include "haptics/bytes.hpp"
#include "haptics/interpolation.hpp"
#include "haptics/scripted.hpp"

namespace graspsim::haptics {

TrackedHandDevice::TrackedHandDevice(std::string name, std::shared_ptr<const TrackedHandRecording> recording, int joint,
                                     double dt_s)
    : name_(std::move(name)), recording_(std::move(recording)), joint_(joint), dt_s_(dt_s), limits_(virtual_device_limits()) {
  if (!recording_ || recording_->frames.empty()) throw std::invalid_argument(name_ + ": the tracked-hand recording has no frame");
  if (joint_ < 0 || joint_ >= kTrackedHandJoints)
    throw std::invalid_argument(name_ + ": joint " + std::to_string(joint_) + " is not one of the 26 tracked joints");
  if (!(dt_s_ > 0.0)) throw std::invalid_argument(name_ + ": dt_s must be positive");
  limits_.has_force_output = false;  // nothing to render the force on
}

void TrackedHandDevice::open() {
  open_ = true;
  sequence_ = 0;
  last_command_ = {};
}

void TrackedHandDevice::close() {
  last_command_ = {};
  open_ = false;
}

DeviceStatus TrackedHandDevice::read(DeviceSample& out) {
  if (!open_) {
    out.status = DeviceStatus::not_open;
    return out.status;
  }
  const auto& frames = recording_->frames;
  const auto j = static_cast<std::size_t>(joint_);
  const double t = static_cast<double>(sequence_) * dt_s_;
  const KeyframeSpan at = locate(std::span<const TrackedHandFrame>(frames), t, false,
                                 [](const TrackedHandFrame& f) { return f.time_s; });
  if (at.segment == 0 || at.segment == frames.size()) {
    out.position_m = (at.segment == 0 ? frames.front() : frames.back()).joints[j].position_m;
    out.velocity_m_per_s = {0, 0, 0};
  } else {
    const glm::dvec3& p0 = frames[at.segment - 1].joints[j].position_m;
    const glm::dvec3& p1 = frames[at.segment].joints[j].position_m;
    const Blend b = blend(Interpolation::linear, at.fraction);
    out.position_m = p0 + (p1 - p0) * b.shape;
    out.velocity_m_per_s = (p1 - p0) * (b.slope / at.duration_s);
  }
  out.rotation_rad = {0, 0, 0};
  out.buttons = 0;
  out.timestamp_s = t;
  out.sequence = sequence_++;
  out.status = DeviceStatus::ok;
  return out.status;
}

DeviceStatus TrackedHandDevice::write(const DeviceCommand& command) {
  if (!open_) return DeviceStatus::not_open;
  last_command_ = command;
  return DeviceStatus::ok;
}

namespace {
constexpr std::uint32_t kTrackedState = 0x31484b54;  // "TKH1"
}

bool TrackedHandDevice::save_state(std::vector<std::uint8_t>& out) const {
  StateWriter w(out, kTrackedState);
  w.put(static_cast<std::uint8_t>(open_));
  w.put(sequence_);
  w.put(last_command_.force_n);
  return true;
}

bool TrackedHandDevice::restore_state(std::span<const std::uint8_t> bytes) {
  StateReader r(bytes, kTrackedState);
  std::uint8_t open = 0;
  std::uint64_t sequence = 0;
  glm::dvec3 force{0, 0, 0};
  r.get(open);
  r.get(sequence);
  r.get(force);
  if (!r.ok() || open > 1) return false;
  open_ = open != 0;
  sequence_ = sequence;
  last_command_.force_n = force;
  return true;
}

}  // namespace graspsim::haptics
